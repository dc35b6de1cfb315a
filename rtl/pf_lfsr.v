// Parallel multiple-output LFSR (docs/spec.md section 4).
//
// One 32-bit Fibonacci LFSR, p(x) = x^32 + x^22 + x^2 + x + 1, advanced by
// S = 16*K bits per draw: the XOR network below is the shift register
// unrolled S times as a constant matrix, so every output bit is an XOR of state bits.  Draw d
// gives sub-filter k the word words[16k +: 16], first sequence bit in the LSB.
// The register advances only when `draw` is high.  The words leave tagged: words_valid says a draw's
// words are out (for one cycle), words_tag repeats the tag the draw was asked with, so a consumer takes
// the word meant for it by its tag, not by counting cycles after the draw.
// With WIDE = 1 (the 3D bank, spec 17) a draw tagged 0 takes two draws at once, 32*K bits: words the
// first, words_hi the second; a draw tagged 1 (U0) takes one.  WIDE = 0 is the 2D bank's LFSR, unchanged.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_lfsr #(
    parameter K    = 8,                   // sub-filters: 16-bit words per draw
    parameter WIDE = 0                    // 1: a draw tagged 0 takes two draws (words, words_hi)
) (
    input  wire            clk,
    input  wire            rst,
    input  wire            load,          // load the seed (spec 4.3)
    input  wire [31:0]     seed,
    input  wire            draw,          // advance by 16*K bits
    input  wire            draw_tag,      // carried to words_tag with the draw's words
    output reg  [16*K-1:0] words,         // the last draw's words (held until the next draw)
    output wire [16*K-1:0] words_hi,      // WIDE: the second draw's words of a draw tagged 0; else 0
    output reg             words_valid,   // a pulse: `words` are a new draw's
    output reg             words_tag
);

    localparam S  = 16 * K;
    localparam SN = WIDE ? 2 * S : S;     // bits the network computes: the widest draw
    localparam [31:0] SEED_XOR = 32'h9E3779B9;

    generate
        if (K < 1 || K > 64) begin : g_bad_k
            pf_lfsr_parameter_error_K_must_be_1_to_64 u_err ();
        end
        if (WIDE != 0 && WIDE != 1) begin : g_bad_wide
            pf_lfsr_parameter_error_WIDE_must_be_0_or_1 u_err ();
        end
    endgenerate

    // The XOR network: the shift register unrolled as a constant matrix.  seq[0..31] is the state window
    // (bit 0 the oldest), seq[32 + m] the m-th new bit; b[n] = b[n-32] ^ b[n-31] ^ b[n-30] ^ b[n-10].
    // Every sequence bit is a fixed XOR of state bits: MASKS[32p +: 32] says which for seq[p], computed at
    // elaboration by running the recurrence on masks instead of bits.  Each bit is then one XOR of at
    // most 32 state bits (three LUT4 levels), not a chain through the bits before it (timing).
    localparam SEQ_W = SN + 32;

    function [32*SEQ_W-1:0] lfsr_masks;
        input integer n_bits;             // SEQ_W
        integer p;
        begin
            for (p = 0; p < n_bits; p = p + 1) begin
                if (p < 32) begin
                    lfsr_masks[32*p +: 32] = 32'd1 << p;
                end else begin
                    lfsr_masks[32*p +: 32] = lfsr_masks[32*(p-32) +: 32] ^ lfsr_masks[32*(p-31) +: 32]
                                           ^ lfsr_masks[32*(p-30) +: 32] ^ lfsr_masks[32*(p-10) +: 32];
                end
            end
        end
    endfunction

    localparam [32*SEQ_W-1:0] MASKS = lfsr_masks(SEQ_W);

    reg  [31:0]      state;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [SEQ_W-1:0] seq;                          // the state bits a draw does not reach are unused
    /* verilator lint_on UNUSEDSIGNAL */
    wire [S-1:0]     bits = seq[32 +: S];
    wire [31:0]      win  = seq[S +: 32];          // the window after a draw of S bits
    wire [31:0]      win_wide = seq[SN +: 32];     // ... and after one of SN bits (= win when not WIDE)
    wire [31:0]      seeded = seed ^ SEED_XOR;

    genvar gp;
    generate
        for (gp = 0; gp < SEQ_W; gp = gp + 1) begin : g_seq
            assign seq[gp] = ^(state & MASKS[32*gp +: 32]);
        end
    endgenerate

    always @(posedge clk) begin
        words_valid <= !rst && !load && draw;
        if (draw) begin
            words_tag <= draw_tag;
        end
        if (rst) begin
            state <= 32'd1;
            words <= {S{1'b0}};
        end else if (load) begin
            state <= (seeded == 32'd0) ? 32'd1 : seeded;
        end else if (draw) begin
            state <= (WIDE != 0 && !draw_tag) ? win_wide : win;
            words <= bits;
        end
    end

    generate
        if (WIDE != 0) begin : g_wide
            reg [S-1:0] hi;
            always @(posedge clk) begin
                if (rst) begin
                    hi <= {S{1'b0}};
                end else if (draw && !load) begin
                    hi <= seq[32 + S +: S];
                end
            end
            assign words_hi = hi;
        end else begin : g_narrow
            assign words_hi = {S{1'b0}};
        end
    endgenerate

endmodule

`resetall
