// Test model: the host's UART receiver.  Samples rxd in the middle of each bit
// of an 8N1 frame at CLKS_PER_BIT cycles per bit and presents each byte for
// one clock (m_valid); a frame whose stop bit is 0 sets framing_error, which
// stays set until reset.  Written independently of rtl/uart_rx.v.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_uart_rx #(
    parameter CLKS_PER_BIT = 4
) (
    input  wire       clk,
    input  wire       rst,
    input  wire       rxd,
    output reg  [7:0] m_data,
    output reg        m_valid,
    output reg        framing_error
);

    localparam integer HALF_I = CLKS_PER_BIT / 2 - 1;
    localparam integer FULL_I = CLKS_PER_BIT - 1;
    localparam [15:0]  HALF = HALF_I[15:0];
    localparam [15:0]  FULL = FULL_I[15:0];

    reg        busy;
    reg [3:0]  bitn;                       // 0: start, 1..8: data, 9: stop
    reg [15:0] cnt;
    reg [7:0]  sh;

    always @(posedge clk) begin
        m_valid <= 1'b0;
        if (rst) begin
            busy          <= 1'b0;
            framing_error <= 1'b0;
            bitn          <= 4'd0;
            cnt           <= 16'd0;
        end else if (!busy) begin
            if (!rxd) begin                  // the falling edge of a start bit
                busy <= 1'b1;
                bitn <= 4'd0;
                cnt  <= 16'd1;
            end
        end else if (cnt == (bitn == 4'd0 ? HALF : FULL)) begin
            cnt <= 16'd0;
            if (bitn == 4'd0) begin
                if (rxd) busy <= 1'b0;       // a glitch, not a start bit
                else     bitn <= 4'd1;
            end else if (bitn == 4'd9) begin
                busy <= 1'b0;
                if (rxd) begin
                    m_data  <= sh;
                    m_valid <= 1'b1;
                end else begin
                    framing_error <= 1'b1;
                end
            end else begin
                sh   <= {rxd, sh[7:1]};
                bitn <= bitn + 1'b1;
            end
        end else begin
            cnt <= cnt + 1'b1;
        end
    end

endmodule

`resetall
