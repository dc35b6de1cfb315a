// Test model: the host's UART transmitter.  Bytes written into a FIFO (one per
// clock while s_ready) leave on txd as 8N1 frames of CLKS_PER_BIT cycles per
// bit, back to back.  The testbench writes a whole request in as many clocks as
// it has bytes and never waits on a bit; `idle` says everything has gone out.
// A byte written with s_bad_stop goes out with its stop bit low, then one bit
// time of idle line before the next start bit.
// Written independently of rtl/uart_tx.v, so that the two cannot share a mistake.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_uart_tx #(
    parameter CLKS_PER_BIT = 4,
    parameter DEPTH_W      = 12            // FIFO of 2^DEPTH_W bytes
) (
    input  wire       clk,
    input  wire       rst,
    input  wire [7:0] s_data,
    input  wire       s_bad_stop,          // this byte's stop bit low
    input  wire       s_valid,
    output wire       s_ready,
    output reg        txd,
    output wire       idle
);

    localparam integer     FULL_I = CLKS_PER_BIT - 1;
    localparam [15:0]      FULL   = FULL_I[15:0];
    localparam [DEPTH_W:0] SIZE   = 1 << DEPTH_W;

    reg [8:0]         fifo [0:(1 << DEPTH_W) - 1];      // {bad stop, byte}
    reg [DEPTH_W:0]   wr, rd;
    reg               busy;
    reg [10:0]        frame;               // idle, stop, 8 data bits LSB first, start
    reg [3:0]         bitn;
    reg [3:0]         last;                // the frame's last bit: 9, or 10 for the idle bit after a bad stop
    reg [15:0]        cnt;

    wire [8:0] head = fifo[rd[DEPTH_W-1:0]];
    wire empty = (wr == rd);
    assign s_ready = (wr - rd) != SIZE;
    assign idle    = empty && !busy;

    always @(posedge clk) begin
        if (rst) begin
            wr   <= {(DEPTH_W + 1){1'b0}};
            rd   <= {(DEPTH_W + 1){1'b0}};
            busy <= 1'b0;
            txd  <= 1'b1;
            bitn <= 4'd0;
            cnt  <= 16'd0;
        end else begin
            if (s_valid && s_ready) begin
                fifo[wr[DEPTH_W-1:0]] <= {s_bad_stop, s_data};
                wr <= wr + 1'b1;
            end
            if (!busy) begin
                if (!empty) begin
                    frame <= {1'b1, !head[8], head[7:0], 1'b0};
                    last  <= head[8] ? 4'd10 : 4'd9;
                    rd    <= rd + 1'b1;
                    busy  <= 1'b1;
                    bitn  <= 4'd0;
                    cnt   <= 16'd0;
                    txd   <= 1'b0;           // the start bit
                end
            end else if (cnt == FULL) begin
                cnt <= 16'd0;
                if (bitn == last) begin
                    busy <= 1'b0;            // the stop bit has lasted its full bit time
                    txd  <= 1'b1;
                end else begin
                    bitn <= bitn + 1'b1;
                    txd  <= frame[bitn + 1'b1];
                end
            end else begin
                cnt <= cnt + 1'b1;
            end
        end
    end

endmodule

`resetall
