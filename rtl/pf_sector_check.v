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

    // Max, the lowest sector on a tie, in two stages of the same depth: the winner of each of 4 groups of
    // G = S / 4 sectors, registered (its count at c1[16g +: 16], its sector at i1[SB*g +: SB]: vectors,
    // not arrays, so registers, never a memory), then the winner of the 4.  In each, candidate w wins if it
    // is above every candidate before it and not below any after it: every comparison is made at once from
    // registers and only their bits are combined (timing: no comparison waits for another's select).
    localparam G = S / 4;
    reg [4*16-1:0] c1;
    reg [4*SB-1:0] i1;
    reg            v1;
    reg [G-1:0]    gwin;
    reg [4*16-1:0] c1_d;
    reg [4*SB-1:0] i1_d;
    integer g, w, q, sec;
    always @* begin
        c1_d = {(4*16){1'b0}};
        i1_d = {(4*SB){1'b0}};
        for (g = 0; g < 4; g = g + 1) begin
            for (w = 0; w < G; w = w + 1) begin
                gwin[w] = 1'b1;
                for (q = 0; q < G; q = q + 1) begin
                    if (q < w && !(tot[(G*g+w)*16 +: 16] > tot[(G*g+q)*16 +: 16])) begin
                        gwin[w] = 1'b0;
                    end
                    if (q > w && (tot[(G*g+q)*16 +: 16] > tot[(G*g+w)*16 +: 16])) begin
                        gwin[w] = 1'b0;
                    end
                end
            end
            for (w = 0; w < G; w = w + 1) begin
                sec = G * g + w;
                c1_d[16*g +: 16] = c1_d[16*g +: 16] | (tot[sec*16 +: 16] & {16{gwin[w]}});
                i1_d[SB*g +: SB] = i1_d[SB*g +: SB] | (sec[SB-1:0] & {SB{gwin[w]}});
            end
        end
    end
    wire t_all = &t_valid;                      // the trees run in lockstep
    always @(posedge clk) begin
        if (t_all) begin
            c1 <= c1_d;
            i1 <= i1_d;
        end
        v1   <= rst ? 1'b0 : t_all;
    end

    reg [3:0]    win;
    reg [SB-1:0] li;
    integer w2, q2;
    always @* begin
        for (w2 = 0; w2 < 4; w2 = w2 + 1) begin
            win[w2] = 1'b1;
            for (q2 = 0; q2 < 4; q2 = q2 + 1) begin
                if (q2 < w2 && !(c1[w2*16 +: 16] > c1[q2*16 +: 16])) begin
                    win[w2] = 1'b0;
                end
                if (q2 > w2 && (c1[q2*16 +: 16] > c1[w2*16 +: 16])) begin
                    win[w2] = 1'b0;
                end
            end
        end
        li = {SB{1'b0}};
        for (w2 = 0; w2 < 4; w2 = w2 + 1) begin
            li = li | (i1[w2*SB +: SB] & {SB{win[w2]}});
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
