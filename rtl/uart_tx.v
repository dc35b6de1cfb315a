// UART transmitter, 8N1, CLKS_PER_BIT clock cycles per bit, valid/ready input.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module uart_tx #(
    parameter CLKS_PER_BIT = 868
) (
    input  wire       clk,
    input  wire       rst,
    input  wire       s_valid,
    output wire       s_ready,
    input  wire [7:0] s_data,
    output reg        txd
);

    generate
        if (CLKS_PER_BIT < 4) begin : g_bad
            uart_tx_parameter_error_CLKS_PER_BIT_must_be_at_least_4 u_err ();
        end
    endgenerate

    localparam CW = $clog2(CLKS_PER_BIT + 1);
    localparam integer  FULL_I = CLKS_PER_BIT - 1;
    localparam [CW-1:0] FULL = FULL_I[CW-1:0];

    reg         busy;
    reg  [CW-1:0] cnt;
    reg  [3:0]  bitn;                      // 0: start, 1..8: data, 9: stop
    reg  [8:0]  sh;

    assign s_ready = !busy;

    always @(posedge clk) begin
        if (rst) begin
            busy <= 1'b0;
            txd  <= 1'b1;
        end else if (!busy) begin
            if (s_valid) begin
                busy <= 1'b1;
                sh   <= {1'b1, s_data};
                txd  <= 1'b0;              // start bit
                cnt  <= FULL;
                bitn <= 4'd0;
            end
        end else if (cnt != {CW{1'b0}}) begin
            cnt <= cnt - 1'b1;
        end else if (bitn == 4'd9) begin
            busy <= 1'b0;                  // the stop bit has lasted a full bit
        end else begin
            txd  <= sh[0];
            sh   <= {1'b1, sh[8:1]};
            cnt  <= FULL;
            bitn <= bitn + 1'b1;
        end
    end

endmodule

`resetall
