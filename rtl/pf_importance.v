// Importance unit of one sub-filter (docs/spec.md sections 6, 7).
//
// Index generator: the particle's bearing from the UGV by the CORDIC, its
// angle relative to the heading and its sector.  Weight computation: W1 if
// the sector's photodiode reads 1, else W0, and WN whatever it reads if the photodiode is distrusted
// (section 18; 0 becomes 1 in each case).  The weight is
// written to the weight memory at the particle's address; an accumulator
// sums the weights and the population block counts the particles per sector.
//
// Latency: in_valid in cycle A5 -> the weight is written at the end of A22.
//
// DIMS = 3 (spec 17): 16 sectors, the azimuth sector plus 8 when the particle
// is not below the vehicle (h - ugv_h >= 0); that bit rides the CORDIC's tag.
// z is then the 16-bit sensor word and counts holds 16 sectors.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_importance #(
    parameter M    = 32,
    parameter DIMS = 2
) (
    input  wire               clk,
    input  wire               rst,
    input  wire               clear,        // start of an iteration: counts and sum to 0
    // sampled particle
    input  wire               in_valid,
    input  wire               in_last,
    input  wire [15:0]        in_x,
    input  wire [15:0]        in_y,
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [15:0]        in_h,         // DIMS = 3 only
    input  wire [15:0]        ugv_h,
    /* verilator lint_on UNUSEDSIGNAL */
    input  wire [$clog2(M)-1:0] in_waddr,
    // the step's measurement and the weight values
    input  wire [15:0]        ugv_x,
    input  wire [15:0]        ugv_y,
    input  wire [11:0]        heading,
    input  wire [8*(DIMS-1)-1:0] z,         // bit j = sensor j (8 or 16 sensors)
    input  wire [15:0]        w0,
    input  wire [15:0]        w1,
    input  wire [8*(DIMS-1)-1:0] distrust,  // bit j: sensor j is distrusted (pf_trust)
    input  wire [15:0]        wn,
    // weight memory write port
    output reg                w_we,
    output reg  [$clog2(M)-1:0] w_waddr,
    output reg  [15:0]        w_wdata,
    // results of the iteration
    output reg  [$clog2(M)+15:0] sum_w,
    output reg  [8*(DIMS-1)*($clog2(M)+1)-1:0] counts,  // sector j in counts[j*(AW+1) +: AW+1]
    output reg                done          // one-cycle pulse after the last particle
);

    localparam AW = $clog2(M);

    localparam CW = AW + 1;
    localparam NS = 8 * (DIMS - 1);         // sectors
    localparam SB = (DIMS == 3) ? 4 : 3;    // sector bits
    localparam UW = DIMS - 2;               // the elevation bit on the CORDIC's tag: 0 or 1 bits
    localparam TW = AW + 1 + UW;

    generate
        if (DIMS != 2 && DIMS != 3) begin : g_bad_dims
            pf_importance_parameter_error_DIMS_must_be_2_or_3 u_err ();
        end
    endgenerate

    // Index generator: bearing of the particle from the UGV.
    wire [16:0] dx = {in_x[15], in_x} - {ugv_x[15], ugv_x};
    wire [16:0] dy = {in_y[15], in_y} - {ugv_y[15], ugv_y};

    wire          c_valid;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [11:0]   c_theta;                  // only the top 3 bits select the sector
    /* verilator lint_on UNUSEDSIGNAL */
    wire [TW-1:0] c_tag;
    wire [TW-1:0] in_tag;
    generate
        if (DIMS == 3) begin : g_up
            /* verilator lint_off UNUSEDSIGNAL */
            wire [16:0] dh = {in_h[15], in_h} - {ugv_h[15], ugv_h};    // only its sign is the sector's
            /* verilator lint_on UNUSEDSIGNAL */
            assign in_tag = {~dh[16], in_last, in_waddr};          // dh >= 0: the upper sensors
        end else begin : g_flat
            assign in_tag = {in_last, in_waddr};
        end
    endgenerate
    wire [1:0] c_bits;                      // z and distrust at the particle's sector, from the CORDIC's tables
    pf_cordic #(.TAG_W(TW), .TAB_W(NS), .TABS(2)) u_cordic (
        .clk       (clk),
        .rst       (rst),
        .in_valid  (in_valid),
        .in_dx     (dx),
        .in_dy     (dy),
        .in_tag    (in_tag),
        .in_ref    (heading),               // the result is relative to the heading
        .in_tab    ({distrust, z}),         // 3D: the tag's top bit picks the upper sensors
        .out_valid (c_valid),
        .out_theta (c_theta),
        .out_bit   (c_bits),
        .out_tag   (c_tag)
    );

    // Sector relative to the heading, counter-clockwise: the top 3 bits of the CORDIC's result,
    // which is the bearing minus the heading already (the CORDIC takes the heading as in_ref; timing).
    wire [SB-1:0] sector;
    generate
        if (DIMS == 3) begin : g_sector3
            assign sector = {c_tag[TW-1], c_theta[11:9]};
        end else begin : g_sector2
            assign sector = c_theta[11:9];
        end
    endgenerate

    // W0, W1 and WN with 0 made 1, registered: they hold for the whole iteration (set before the first
    // particle enters the CORDIC, 16 cycles ahead of its first use), so the particle's path from the
    // CORDIC is a 3-way select by the photodiode's bits, which the CORDIC looked up (timing).
    // One copy in every sub-filter (`keep`: yosys would merge the K copies into one far from most).
    reg  [15:0] w0_nz, w1_nz, wn_nz;
    (* keep *) always @(posedge clk) begin
        w0_nz <= (w0 == 16'd0) ? 16'd1 : w0;
        w1_nz <= (w1 == 16'd0) ? 16'd1 : w1;
        wn_nz <= (wn == 16'd0) ? 16'd1 : wn;
    end
    wire        hit = c_bits[0];
    wire        dis = c_bits[1];
    wire [15:0] w   = dis ? wn_nz : (hit ? w1_nz : w0_nz);
    // The weight sum's three candidates, from registers only: the particle's bits then choose one, so
    // no carry chain follows the CORDIC's result in its cycle (timing).
    wire [AW+15:0] sum_w0 = sum_w + {{AW{1'b0}}, w0_nz};
    wire [AW+15:0] sum_w1 = sum_w + {{AW{1'b0}}, w1_nz};
    wire [AW+15:0] sum_wn = sum_w + {{AW{1'b0}}, wn_nz};

    integer j;
    always @(posedge clk) begin
        if (rst) begin
            w_we <= 1'b0;
            done <= 1'b0;
        end else begin
            w_we <= c_valid;
            done <= c_valid && c_tag[AW];
        end
        if (c_valid) begin
            w_waddr <= c_tag[AW-1:0];
            w_wdata <= w;
        end
        if (clear) begin                      // no reset: cleared before every iteration's first particle
            sum_w  <= {(AW+16){1'b0}};
            counts <= {(NS*CW){1'b0}};
        end else if (c_valid) begin
            sum_w <= dis ? sum_wn : (hit ? sum_w1 : sum_w0);
            for (j = 0; j < NS; j = j + 1) begin
                if (sector == j[SB-1:0]) begin
                    counts[j*CW +: CW] <= counts[j*CW +: CW] + 1'b1;
                end
            end
        end
    end

endmodule

`resetall
