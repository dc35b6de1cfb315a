// Sampling and routing unit of one sub-filter (docs/spec.md sections 5, 9, 10, 11).
//
// The particle RAM (X and Y, depth 2M) holds two iterations: slot i of an iteration reads slot IndR[i]
// of the last one from the half `cur`, takes the first Q = M/2 particles from the previous sub-filter in
// the ring (Sel Route) or the start pose on the first iteration (Sel Int), adds the process noise,
// saturates and writes the result at slot i of the other half; the halves swap with the last write.  The
// particles stay in the order they were resampled, as in the float modified SIR (spec 9: the paper's
// single memory written in place cost accuracy).  It also accumulates the positions for the mean.
//
// DIMS = 3 (spec 17) adds the third coordinate h (the spec's z, the height): the RAM word is 48 bits, h
// takes its noise from the low byte of the slot's second LFSR word (word_hi) and goes the way of X and Y
// through every stage.  With DIMS = 2 the h ports are unused (outputs 0) and the unit is the 2D one.
//
// Pipeline, one slot per clock (A0 = the cycle a_valid is high):
//   A-1 IndR RAM read at the slot (a_next: the bank's next slot)
//   A0  particle RAM read at IndR[i] in the half `cur`
//   A1  its word into flip-flops beside the memory (a block RAM's read leaves no time for more)
//   A2  routing and initialisation muxes; the noise products (operands taken at A1)
//   A3  the products into flip-flops beside A4's adder
//   A4  sum and saturation
//   A5  particle written at slot i of the other half, out_valid, position sums
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_sampling #(
    parameter M    = 32,
    parameter DIMS = 2
) (
    input  wire              clk,
    input  wire              rst,
    // slot issue (A0)
    input  wire              a_valid,
    input  wire              a_first,       // a pulse after slot 0's issue, before its particle is out: the sums start again
    input  wire [$clog2(M)-1:0] a_slot,
    input  wire [$clog2(M)-1:0] a_next,     // the slot issued in the next cycle, 0 while none is: IndR's
                                            // read address, a cycle ahead
    input  wire              a_last,
    input  wire              init,          // Sel Int: this iteration starts from the pose
    input  wire [15:0]       init_x,
    input  wire [15:0]       init_y,
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [15:0]       init_h,        // DIMS = 3 only
    /* verilator lint_on UNUSEDSIGNAL */
    input  wire [15:0]       scale,         // noise scale of this iteration
    input  wire [15:0]       word,          // this sub-filter's LFSR word, drawn at A0
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [15:0]       word_hi,       // DIMS = 3: the slot's second word (its low byte is PRN_h)
    /* verilator lint_on UNUSEDSIGNAL */
    input  wire              word_valid,    // a slot's noise word is out (at A1, where it is taken)
    // IndR memory of the resampling unit
    output wire [$clog2(M)-1:0] ir_raddr,
    input  wire [$clog2(M)-1:0] ir_rdata,
    // ring routing: this sub-filter's source particle out, the previous one's in (A2)
    output wire [15:0]       route_out_x,
    output wire [15:0]       route_out_y,
    input  wire [15:0]       route_in_x,
    input  wire [15:0]       route_in_y,
    output wire [15:0]       route_out_h,   // DIMS = 3 (0 otherwise)
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [15:0]       route_in_h,
    /* verilator lint_on UNUSEDSIGNAL */
    // sampled particle (A5)
    output reg               out_valid,
    output reg               out_last,
    output reg  [15:0]       out_x,
    output reg  [15:0]       out_y,
    output wire [15:0]       out_h,         // DIMS = 3 (0 otherwise)
    output reg  [$clog2(M)-1:0] out_waddr,   // the slot: the weight memory's address too
    output reg  [15:0]       imp_x,         // out_x and out_y again, for the importance unit (placed beside it)
    output reg  [15:0]       imp_y,
    // position sums of this iteration, cleared at slot 0
    output reg  [$clog2(M)+15:0] sum_x,
    output reg  [$clog2(M)+15:0] sum_y,
    output wire [$clog2(M)+15:0] sum_h,     // DIMS = 3 (0 otherwise)
    // debug read of the particle memory while the bank is idle
    input  wire              dbg_sel,
    input  wire [$clog2(M)-1:0] dbg_addr,
    output wire [15:0]       dbg_x,
    output wire [15:0]       dbg_y,
    output wire [15:0]       dbg_h          // DIMS = 3 (0 otherwise)
);

    localparam AW = $clog2(M);
    localparam PW = 16 * DIMS;              // the particle RAM's word: X, Y (and h) from the top down

    generate
        if (M < 8 || M > 256 || (M & (M - 1)) != 0) begin : g_bad_m
            pf_sampling_parameter_error_M_must_be_a_power_of_two_8_to_256 u_err ();
        end
        if (DIMS != 2 && DIMS != 3) begin : g_bad_dims
            pf_sampling_parameter_error_DIMS_must_be_2_or_3 u_err ();
        end
    endgenerate

    // ------------------------------------------------------------- A0 -> A1
    assign ir_raddr = a_next;                   // IndR[slot] is out at A0

    reg          v1, last1;
    reg [AW-1:0] slot1;
    always @(posedge clk) begin
        if (rst) begin
            v1 <= 1'b0;
        end else begin
            v1 <= a_valid;
        end
        slot1 <= a_slot;                        // read only with v1: no enable (a_valid reaches every
        last1 <= a_last;                        // sub-filter; timing)
    end

    // ------------------------------------------------------------- A1 -> A2
    reg          v2, last2;
    reg [AW-1:0] slot2;
    reg          neg2_x, neg2_y;            // the noise words' signs (the words go to the multipliers)
    /* verilator lint_off UNUSEDSIGNAL */
    reg          neg2_h;                    // DIMS = 3 only
    /* verilator lint_on UNUSEDSIGNAL */
    always @(posedge clk) begin
        if (rst) begin
            v2 <= 1'b0;
        end else begin
            v2 <= v1;
        end
        if (v1) begin
            last2 <= last1;
            slot2 <= slot1;
        end
        if (word_valid) begin                   // the noise word, taken by its own valid
            neg2_x <= word[7];
            neg2_y <= word[15];
            neg2_h <= word_hi[7];
        end
    end

    // Particle RAM: X in the top 16 bits of a word, then Y (then h); address {half, slot}.  `cur` is the
    // half the last iteration wrote: read now (and by the debug port), the other one written.  Its word is
    // taken into pram_q, flip-flops beside it, and used from there (A2).
    reg           cur;
    wire [PW-1:0] pram_rdata;
    reg  [PW-1:0] pram_q;
    wire          pram_we;
    wire [AW:0]   pram_waddr;
    wire [PW-1:0] pram_wdata;
    pf_ram_dp #(.W(PW), .D(2 * M), .BLOCK(1)) u_pram (
        .clk   (clk),
        .we    (pram_we),
        .waddr (pram_waddr),
        .wdata (pram_wdata),
        .re    (1'b1),
        .raddr ({cur, dbg_sel ? dbg_addr : ir_rdata}),
        .rdata (pram_rdata)
    );
    always @(posedge clk) begin
        pram_q <= pram_rdata;
    end

    assign dbg_x = pram_q[PW-1 -: 16];
    assign dbg_y = pram_q[PW-17 -: 16];

    // ------------------------------------------------------------- A2 -> A3
    wire [31:0]   src = pram_q[PW-1 -: 32];
    wire          routed = ~slot2[AW-1];         // slot < Q = M/2
    assign route_out_x = src[31:16];
    assign route_out_y = src[15:0];

    reg          v3, last3;
    reg [AW-1:0] wa3;
    reg [15:0]   in3_x, in3_y;
    reg          neg3_x, neg3_y;          // PRN < 0: the rounding's tie goes toward zero
    always @(posedge clk) begin
        if (rst) begin
            v3 <= 1'b0;
        end else begin
            v3 <= v2;
        end
        if (v2) begin
            last3 <= last2;
            wa3   <= slot2;
            neg3_x <= neg2_x;
            neg3_y <= neg2_y;
            if (init) begin
                in3_x <= init_x;
                in3_y <= init_y;
            end else if (routed) begin
                in3_x <= route_in_x;
                in3_y <= route_in_y;
            end else begin
                in3_x <= src[31:16];
                in3_y <= src[15:0];
            end
        end
    end

    // ------------------------------------------------------------- A1 -> A2 -> A3: the noise products
    // n = (2 PRN + 1) * scale / 512, rounded to nearest, ties toward zero (spec 5): symmetric about 0.
    // The multiplier takes 2 PRN + 1 and the scale with the slot's word (A1 -> A2) and gives its product a
    // stage ahead (A2 -> A3; pf_mul: the DSP's registers on the ECP5): A4's adder starts from flip-flops.
    // |(2 PRN + 1) * scale| <= 255 * 65535 < 2^24: 26 bits hold the product.
    // (The bank holds the scale for a whole iteration; it changes with init only between iterations.)
    wire [16:0] scl = {1'b0, scale};
    wire signed [25:0] prod_x, prod_y;
    pf_mul #(.AW(10), .BW(17), .PW(26), .SIGNED(1)) u_mul_x (
        .clk(clk), .a_ce(word_valid), .p_ce(v2), .a({word[7], word[7:0], 1'b1}), .b(scl), .p(prod_x));
    pf_mul #(.AW(10), .BW(17), .PW(26), .SIGNED(1)) u_mul_y (
        .clk(clk), .a_ce(word_valid), .p_ce(v2), .a({word[15], word[15:8], 1'b1}), .b(scl), .p(prod_y));

    // ------------------------------------------------------------- A3 -> A4
    reg               v4, last4;
    reg [AW-1:0]      wa4;
    reg signed [15:0] in4_x, in4_y;
    reg signed [25:0] p4_x, p4_y;
    reg               neg4_x, neg4_y;
    always @(posedge clk) begin
        if (rst) begin
            v4 <= 1'b0;
        end else begin
            v4 <= v3;
        end
        if (v3) begin
            last4  <= last3;
            wa4    <= wa3;
            in4_x  <= in3_x;
            in4_y  <= in3_y;
            p4_x   <= prod_x;
            p4_y   <= prod_y;
            neg4_x <= neg3_x;
            neg4_y <= neg3_y;
        end
    end

    // ------------------------------------------------------------- A4 -> A5
    // A4: in + n, saturated (pf_noise_add: one adder for the rounding and the tie).
    wire [15:0] new4_x, new4_y;
    pf_noise_add u_add_x (.in(in4_x), .prod(p4_x), .neg(neg4_x), .out(new4_x));
    pf_noise_add u_add_y (.in(in4_y), .prod(p4_y), .neg(neg4_y), .out(new4_y));

    always @(posedge clk) begin
        if (rst) begin
            out_valid <= 1'b0;
        end else begin
            out_valid <= v4;
        end
        if (v4) begin
            out_last  <= last4;
            out_waddr <= wa4;
            out_x     <= new4_x;
            out_y     <= new4_y;
        end
    end

    // A copy of X and Y for the importance unit's subtractors, kept apart from out_x and out_y (which the
    // memory's write port and the sums take) so that each sits beside its users (timing).
    (* keep *) always @(posedge clk) begin
        if (v4) begin
            imp_x <= new4_x;
            imp_y <= new4_y;
        end
    end

    assign pram_we    = out_valid;
    assign pram_waddr = {~cur, out_waddr};
    generate
        if (DIMS == 3) begin : g_wdata3
            assign pram_wdata = {out_x, out_y, out_h};
        end else begin : g_wdata2
            assign pram_wdata = {out_x, out_y};
        end
    endgenerate

    // The halves swap with the iteration's last write (an iteration cut short leaves them as they were).
    always @(posedge clk) begin
        if (rst) begin
            cur <= 1'b0;
        end else if (out_valid && out_last) begin
            cur <= ~cur;
        end
    end

    // Position sums for the mean: cleared by a_first, between slot 0's issue and its out_valid.
    always @(posedge clk) begin
        if (a_first) begin
            sum_x <= {(AW+16){1'b0}};
            sum_y <= {(AW+16){1'b0}};
        end else if (out_valid) begin
            sum_x <= sum_x + {{AW{out_x[15]}}, out_x};
            sum_y <= sum_y + {{AW{out_y[15]}}, out_y};
        end
    end

    // ------------------------------------------------------------- h (DIMS = 3), stage by stage as X, Y
    generate
        if (DIMS == 3) begin : g_h
            wire [15:0] src_h = pram_q[15:0];
            reg  [15:0] in3_h;
            reg         neg3_h;                                        // PRN_h < 0
            always @(posedge clk) begin
                if (v2) begin
                    neg3_h <= neg2_h;
                    if (init) begin
                        in3_h <= init_h;
                    end else if (routed) begin
                        in3_h <= route_in_h;
                    end else begin
                        in3_h <= src_h;
                    end
                end
            end
            wire signed [25:0] prod_h;                                  // (2 PRN_h + 1) * scale
            pf_mul #(.AW(10), .BW(17), .PW(26), .SIGNED(1)) u_mul_h (
                .clk(clk), .a_ce(word_valid), .p_ce(v2), .a({word_hi[7], word_hi[7:0], 1'b1}), .b(scl),
                .p(prod_h));
            reg signed [15:0] in4_h;
            reg signed [25:0] p4_h;
            reg               neg4_h;
            always @(posedge clk) begin
                if (v3) begin
                    in4_h  <= in3_h;
                    p4_h   <= prod_h;
                    neg4_h <= neg3_h;
                end
            end
            wire [15:0] new4_h;
            pf_noise_add u_add_h (.in(in4_h), .prod(p4_h), .neg(neg4_h), .out(new4_h));
            reg [15:0] out_h_q;
            reg [AW+15:0] sum_h_q;
            always @(posedge clk) begin
                if (v4) begin
                    out_h_q <= new4_h;
                end
                if (a_first) begin
                    sum_h_q <= {(AW+16){1'b0}};
                end else if (out_valid) begin
                    sum_h_q <= sum_h_q + {{AW{out_h_q[15]}}, out_h_q};
                end
            end
            assign out_h       = out_h_q;
            assign sum_h       = sum_h_q;
            assign route_out_h = src_h;
            assign dbg_h       = pram_q[15:0];
        end else begin : g_no_h
            assign out_h       = 16'd0;
            assign sum_h       = {(AW+16){1'b0}};
            assign route_out_h = 16'd0;
            assign dbg_h       = 16'd0;
        end
    endgenerate

endmodule

`resetall
