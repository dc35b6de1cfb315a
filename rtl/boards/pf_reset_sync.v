// Button to synchronous reset: an active-low, asynchronous, bouncing button
// becomes an active-high reset that starts and ends on clock edges and lasts
// at least 2^HOLD_W cycles; also asserted from configuration.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_reset_sync #(
    parameter HOLD_W = 16
) (
    input  wire clk,
    input  wire btn_n,              // asynchronous, active low
    output reg  rst                 // synchronous, active high
);

    (* ASYNC_REG = "TRUE" *) reg [1:0] sync;   // two-flop synchroniser (0 = pressed), kept in one slice
    reg [HOLD_W-1:0] hold;

    // The configuration loads these: the reset's own start state, before any reset exists.
    initial begin
        rst  = 1'b1;
        sync = 2'b00;
        hold = {HOLD_W{1'b0}};
    end

    always @(posedge clk) begin
        sync <= {sync[0], btn_n};
        if (!sync[1]) begin
            hold <= {HOLD_W{1'b0}};
            rst  <= 1'b1;
        end else if (hold != {HOLD_W{1'b1}}) begin
            hold <= hold + 1'b1;
            rst  <= 1'b1;
        end else begin
            rst  <= 1'b0;
        end
    end

endmodule

`resetall
