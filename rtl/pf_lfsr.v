// Parallel multiple-output LFSR (docs/spec.md section 4).
//
// One 32-bit Fibonacci LFSR, p(x) = x^32 + x^22 + x^2 + x + 1, advanced by
// S = 16*K bits per draw: the XOR network below is the shift register
// unrolled S times, so every output bit is an XOR of state bits.  Draw d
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

    // The XOR network: the shift register unrolled S times.  seq[0..31] is the
    // state window (bit 0 the oldest), seq[32 + m] the m-th new bit.  The
    // nearest tap is 10 bits back, so 10 new bits depend only on bits already
    // known and are computed together (fewer, wider steps for the simulator;
    // the same XOR network for synthesis).
    localparam SEQ_W = SN + 32 + 10;

    reg  [31:0]      state;
    reg  [SEQ_W-1:0] seq;
    wire [S-1:0]     bits = seq[32 +: S];
    wire [31:0]      win  = seq[S +: 32];          // the window after a draw of S bits
    wire [31:0]      win_wide = seq[SN +: 32];     // ... and after one of SN bits (= win when not WIDE)
    wire [31:0]      seeded = seed ^ SEED_XOR;
    integer          n;

    always @* begin
        seq = {SEQ_W{1'b0}};
        seq[31:0] = state;
        for (n = 0; n < SN; n = n + 10) begin
            // b[n] = b[n-32] ^ b[n-31] ^ b[n-30] ^ b[n-10], ten at a time
            seq[32 + n +: 10] = seq[n +: 10] ^ seq[n + 1 +: 10] ^ seq[n + 2 +: 10] ^ seq[n + 22 +: 10];
        end
    end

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
