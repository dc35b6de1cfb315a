// Sector check block (docs/spec.md section 12): the particle population of
// each of the S sectors (8; 16 in 3D, spec 17) summed over the K sub-filters,
// and the sector with the largest count (the lowest index on a tie).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_sector_check #(
    parameter K  = 8,
    parameter CW = 6,                   // width of one sub-filter's count (log2(M) + 1)
    parameter S  = 8                    // sectors: 8 or 16
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              in_valid,
    input  wire [K*S*CW-1:0] in_counts,   // sub-filter k, sector j at ((k*S)+j)*CW
    output reg               out_valid,   // $clog2(K) + 3 cycles after in_valid
    output wire [S*16-1:0]   out_counts,  // sector j in out_counts[j*16 +: 16]; held until the next in_valid
    output reg  [SB-1:0]     out_max
);

    localparam SB = (S == 16) ? 4 : 3;  // sector index bits
    localparam P  = S / 2;              // pairs compared at the first level

    generate
        if (S != 8 && S != 16) begin : g_bad_s
            pf_sector_check_parameter_error_S_must_be_8_or_16 u_err ();
        end
    endgenerate

    wire [S-1:0]    t_valid;
    wire [S*16-1:0] tot;

    genvar j, k;
    generate
        for (j = 0; j < S; j = j + 1) begin : g_sector
            wire [K*CW-1:0] col;
            for (k = 0; k < K; k = k + 1) begin : g_col
                assign col[k*CW +: CW] = in_counts[(k*S + j)*CW +: CW];
            end
            pf_sum_tree #(.K(K), .IW(CW), .OW(16), .SIGNED(0)) u_sum (
                .clk(clk), .rst(rst), .in_valid(in_valid), .in_data(col),
                .out_valid(t_valid[j]), .out_sum(tot[j*16 +: 16]));
        end
    endgenerate

    // The trees hold their sums until the next in_valid: the counts need no copy.
    assign out_counts = tot;

    // Max: pairwise comparisons, registered after the first level, then a tree of the P winners
    // to the output register; a strict "greater than" keeps the lower (left) index on every tie.
    // Pair p's winner: its count at c1[16p +: 16], its sector at i1[SB*p +: SB] (vectors, not arrays:
    // registers, never a memory).
    reg [P*16-1:0] c1;
    reg [P*SB-1:0] i1;
    reg            v1;
    integer p;
    wire t_all = &t_valid;                      // the trees run in lockstep
    always @(posedge clk) begin
        if (t_all) begin
            for (p = 0; p < P; p = p + 1) begin
                if (tot[(2*p+1)*16 +: 16] > tot[(2*p)*16 +: 16]) begin
                    c1[16*p +: 16] <= tot[(2*p+1)*16 +: 16];
                    i1[SB*p +: SB] <= {p[SB-2:0], 1'b1};
                end else begin
                    c1[16*p +: 16] <= tot[(2*p)*16 +: 16];
                    i1[SB*p +: SB] <= {p[SB-2:0], 1'b0};
                end
            end
        end
        v1   <= rst ? 1'b0 : t_all;
    end

    // The tree over the P winners, combinational to the output register: each pass halves the field
    // in place, entry q the larger of entries 2q and 2q + 1 (the left one on a tie), until entry 0
    // holds the winner.
    // The rest of the tournament in one step: pair winner p wins it if it is above every winner before it
    // and not below any after it (ties go to the lower sector, as a tree of "right only if greater" does).
    // Every comparison is made at once from registers, and only their bits are combined (timing: no
    // comparison waits for another's select).
    reg [P-1:0]  win;
    reg [SB-1:0] li;
    integer w, q;
    always @* begin
        for (w = 0; w < P; w = w + 1) begin
            win[w] = 1'b1;
            for (q = 0; q < P; q = q + 1) begin
                if (q < w && !(c1[w*16 +: 16] > c1[q*16 +: 16])) begin
                    win[w] = 1'b0;
                end
                if (q > w && (c1[q*16 +: 16] > c1[w*16 +: 16])) begin
                    win[w] = 1'b0;
                end
            end
        end
        li = {SB{1'b0}};
        for (w = 0; w < P; w = w + 1) begin
            li = li | (i1[w*SB +: SB] & {SB{win[w]}});
        end
    end

    always @(posedge clk) begin
        out_valid  <= rst ? 1'b0 : v1;
        if (v1) begin
            out_max    <= li;
        end
    end

endmodule

`resetall
