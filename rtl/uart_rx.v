// UART receiver, 8N1, CLKS_PER_BIT clock cycles per bit.  The RX pin passes
// a two-flop synchroniser first.  A byte with a bad stop bit is dropped.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module uart_rx #(
    parameter CLKS_PER_BIT = 868           // 100 MHz / 115200 baud
) (
    input  wire       clk,
    input  wire       rst,
    input  wire       rxd,                 // the pin, asynchronous
    output reg        m_valid,             // one-cycle pulse with m_data
    output reg  [7:0] m_data
);

    generate
        if (CLKS_PER_BIT < 4) begin : g_bad
            uart_rx_parameter_error_CLKS_PER_BIT_must_be_at_least_4 u_err ();
        end
    endgenerate

    localparam CW = $clog2(CLKS_PER_BIT + 1);
    localparam integer  FULL_I = CLKS_PER_BIT - 1;
    localparam [CW-1:0] FULL = FULL_I[CW-1:0];
    localparam integer  HALF_I = CLKS_PER_BIT / 2 - 1;
    localparam [CW-1:0] HALF = HALF_I[CW-1:0];

    // The two-flop synchroniser: one always block drives both flops (a second driver is a
    // multiple-driver error in synthesis), and ASYNC_REG keeps them together in one slice, unretimed.
    (* ASYNC_REG = "TRUE" *) reg sync1;
    (* ASYNC_REG = "TRUE" *) reg sync2;
    reg  [1:0]  state;
    reg  [CW-1:0] cnt;
    reg  [2:0]  bitn;
    reg  [7:0]  sh;

    localparam [1:0] S_IDLE = 2'd0, S_START = 2'd1, S_DATA = 2'd2, S_STOP = 2'd3;

    always @(posedge clk) begin
        if (rst) begin
            sync1 <= 1'b1;                  // the line's idle level: no start bit out of reset
            sync2 <= 1'b1;
        end else begin
            sync1 <= rxd;
            sync2 <= sync1;
        end
    end

    always @(posedge clk) begin
        m_valid <= 1'b0;
        if (rst) begin
            state <= S_IDLE;
        end else begin
            case (state)
                S_IDLE: begin
                    if (!sync2) begin               // falling edge of the start bit
                        cnt   <= HALF;
                        state <= S_START;
                    end
                end
                S_START: begin
                    if (cnt != {CW{1'b0}}) begin
                        cnt <= cnt - 1'b1;
                    end else if (!sync2) begin      // still low at mid-bit: a genuine start bit
                        cnt   <= FULL;
                        bitn  <= 3'd0;
                        state <= S_DATA;
                    end else begin
                        state <= S_IDLE;
                    end
                end
                S_DATA: begin
                    if (cnt != {CW{1'b0}}) begin
                        cnt <= cnt - 1'b1;
                    end else begin
                        sh  <= {sync2, sh[7:1]};    // LSB first
                        cnt <= FULL;
                        bitn <= bitn + 1'b1;
                        if (bitn == 3'd7) begin
                            state <= S_STOP;
                        end
                    end
                end
                default: begin                      // S_STOP
                    if (cnt != {CW{1'b0}}) begin
                        cnt <= cnt - 1'b1;
                    end else begin
                        if (sync2) begin
                            m_valid <= 1'b1;
                            m_data  <= sh;
                        end
                        state <= S_IDLE;
                    end
                end
            endcase
        end
    end

endmodule

`resetall
