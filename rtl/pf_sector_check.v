// Sector check block (docs/spec.md section 12): the particle population of
// each of the 8 sectors summed over the K sub-filters, and the sector with
// the largest count (the lowest index on a tie).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_sector_check #(
    parameter K  = 8,
    parameter CW = 6                    // width of one sub-filter's count (log2(M) + 1)
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              in_valid,
    input  wire [K*8*CW-1:0] in_counts,   // sub-filter k, sector j at ((k*8)+j)*CW
    output reg               out_valid,   // $clog2(K) + 3 cycles after in_valid
    output wire [8*16-1:0]   out_counts,  // sector j in out_counts[j*16 +: 16]; held until the next in_valid
    output reg  [2:0]        out_max
);

    wire [7:0]    t_valid;
    wire [8*16-1:0] tot;

    genvar j, k;
    generate
        for (j = 0; j < 8; j = j + 1) begin : g_sector
            wire [K*CW-1:0] col;
            for (k = 0; k < K; k = k + 1) begin : g_col
                assign col[k*CW +: CW] = in_counts[(k*8 + j)*CW +: CW];
            end
            pf_sum_tree #(.K(K), .IW(CW), .OW(16), .SIGNED(0)) u_sum (
                .clk(clk), .rst(rst), .in_valid(in_valid), .in_data(col),
                .out_valid(t_valid[j]), .out_sum(tot[j*16 +: 16]));
        end
    endgenerate

    // The trees hold their sums until the next in_valid: the counts need no copy.
    assign out_counts = tot;

    // Max: pairwise comparisons, registered after the first level; a strict
    // "greater than" keeps the lower (left) index on every tie.
    // Pair p's winner: its count at c1[16p +: 16], its sector at i1[3p +: 3] (vectors, not arrays:
    // registers, never a memory).
    reg [63:0] c1;
    reg [11:0] i1;
    reg        v1;
    integer p;
    wire t_all = &t_valid;                      // the 8 trees run in lockstep
    always @(posedge clk) begin
        if (t_all) begin
            for (p = 0; p < 4; p = p + 1) begin
                if (tot[(2*p+1)*16 +: 16] > tot[(2*p)*16 +: 16]) begin
                    c1[16*p +: 16] <= tot[(2*p+1)*16 +: 16];
                    i1[3*p +: 3]   <= {p[1:0], 1'b1};
                end else begin
                    c1[16*p +: 16] <= tot[(2*p)*16 +: 16];
                    i1[3*p +: 3]   <= {p[1:0], 1'b0};
                end
            end
        end
        v1   <= rst ? 1'b0 : t_all;
    end

    wire        b01 = c1[16 +: 16] > c1[0 +: 16];
    wire        b23 = c1[48 +: 16] > c1[32 +: 16];
    wire [15:0] c2a = b01 ? c1[16 +: 16] : c1[0 +: 16];
    wire [2:0]  i2a = b01 ? i1[3 +: 3] : i1[0 +: 3];
    wire [15:0] c2b = b23 ? c1[48 +: 16] : c1[32 +: 16];
    wire [2:0]  i2b = b23 ? i1[9 +: 3] : i1[6 +: 3];

    always @(posedge clk) begin
        out_valid  <= rst ? 1'b0 : v1;
        if (v1) begin
            out_max    <= (c2b > c2a) ? i2b : i2a;
        end
    end

endmodule

`resetall
