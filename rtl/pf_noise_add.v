// One coordinate's noise added and saturated (docs/spec.md section 5), combinational: pf_sampling's A4
// for X, Y and h.  in + n with n = (2 PRN + 1) * scale / 512 rounded to nearest, ties toward zero: the
// product (from pf_mul) added to the input shifted up by 9 bits, the rounding's 255 in the free low bits
// and the tie's 1 (PRN < 0) as the carry in, one adder; (in * 512 + 255 + prod + neg) >> 9 = in + n, and
// |in + n| < 2^17, so 19 bits of the 28 hold it.  The saturation to 16 bits reads the sum's top four
// bits (all equal: it fits; else its sign says which bound), the same as comparing with 32767 and
// -32768 without a second carry chain behind the adder (timing).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_noise_add (
    input  wire signed [15:0] in,
    input  wire signed [25:0] prod,         // (2 PRN + 1) * scale
    input  wire               neg,          // PRN < 0
    output reg         [15:0] out
);

    /* verilator lint_off UNUSEDSIGNAL */
    wire signed [27:0] acc = {{3{in[15]}}, in, 9'h0FF} + {{2{prod[25]}}, prod} + {27'd0, neg};
    /* verilator lint_on UNUSEDSIGNAL */
    wire signed [18:0] sum = acc[27:9];     // the low 9 bits are the fraction the shift drops

    always @* begin
        if (sum[18:15] == 4'b0000 || sum[18:15] == 4'b1111) begin
            out = sum[15:0];
        end else if (sum[18]) begin
            out = 16'h8000;
        end else begin
            out = 16'h7FFF;
        end
    end

endmodule

`resetall
