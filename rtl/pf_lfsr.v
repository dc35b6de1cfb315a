// Parallel multiple-output LFSR (docs/spec.md section 4).
//
// One 32-bit Fibonacci LFSR, p(x) = x^32 + x^22 + x^2 + x + 1, advanced by
// S = 16*K bits per draw: the XOR network below is the shift register
// unrolled S times, so every output bit is an XOR of state bits.  Draw d
// gives sub-filter k the word words[16k +: 16], first sequence bit in the LSB.
// The register advances only when `draw` is high.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_lfsr #(
    parameter K = 8                       // sub-filters: 16-bit words per draw
) (
    input  wire            clk,
    input  wire            rst,
    input  wire            load,          // load the seed (spec 4.3)
    input  wire [31:0]     seed,
    input  wire            draw,          // advance by 16*K bits
    output reg  [16*K-1:0] words          // the last draw's words, valid the cycle after `draw`
);

    localparam S = 16 * K;
    localparam [31:0] SEED_XOR = 32'h9E3779B9;

    generate
        if (K < 1 || K > 64) begin : g_bad_k
            pf_lfsr_parameter_error_K_must_be_1_to_64 u_err ();
        end
    endgenerate

    reg  [31:0]    state;
    reg  [31:0]    win;      // window b[n-32..n-1], bit 0 the oldest
    reg  [S-1:0]   bits;
    reg            fb;
    wire [31:0]    seeded = seed ^ SEED_XOR;
    integer        i;

    always @* begin
        win  = state;
        bits = {S{1'b0}};
        fb   = 1'b0;
        for (i = 0; i < S; i = i + 1) begin
            // b[n] = b[n-32] ^ b[n-31] ^ b[n-30] ^ b[n-10]
            fb      = win[0] ^ win[1] ^ win[2] ^ win[22];
            bits[i] = fb;
            win     = {fb, win[31:1]};
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            state <= 32'd1;
            words <= {S{1'b0}};
        end else if (load) begin
            state <= (seeded == 32'd0) ? 32'd1 : seeded;
        end else if (draw) begin
            state <= win;
            words <= bits;
        end
    end

endmodule

`resetall
