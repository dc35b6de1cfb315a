// Mean estimation block (docs/spec.md section 12): the sum of all N particle
// positions (the K sub-filters' sums through an adder tree), arithmetic shift
// right by log2(N).  DIMS = 3 (spec 17) adds a third tree for h; with DIMS = 2
// in_sum_h is unused and out_h is 0.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_mean #(
    parameter K  = 8,
    parameter M    = 32,
    parameter DIMS = 2
) (
    input  wire               clk,
    input  wire               rst,
    input  wire               in_valid,
    input  wire [K*($clog2(M)+16)-1:0] in_sum_x,   // sub-filter k's sum in [k*(AW+16) +: AW+16]
    input  wire [K*($clog2(M)+16)-1:0] in_sum_y,
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [K*($clog2(M)+16)-1:0] in_sum_h,   // DIMS = 3 only
    /* verilator lint_on UNUSEDSIGNAL */
    output wire               out_valid,    // $clog2(K) + 1 cycles after in_valid
    output wire [15:0]        out_x,
    output wire [15:0]        out_y,
    output wire [15:0]        out_h
);

    localparam AW = $clog2(M);

    localparam LK = $clog2(K);
    localparam SW = AW + 16 + LK;          // 16 + log2(N)

    wire          vx, vy;
    // The low log2(N) bits of the sums are the remainder that the shift drops.
    /* verilator lint_off UNUSEDSIGNAL */
    wire [SW-1:0] tx, ty;
    /* verilator lint_on UNUSEDSIGNAL */
    pf_sum_tree #(.K(K), .IW(AW + 16), .OW(SW), .SIGNED(1)) u_x (
        .clk(clk), .rst(rst), .in_valid(in_valid), .in_data(in_sum_x), .out_valid(vx), .out_sum(tx));
    pf_sum_tree #(.K(K), .IW(AW + 16), .OW(SW), .SIGNED(1)) u_y (
        .clk(clk), .rst(rst), .in_valid(in_valid), .in_data(in_sum_y), .out_valid(vy), .out_sum(ty));

    // floor(sum / N): the top 16 bits of the two's complement sum.
    assign out_x     = tx[SW-1 -: 16];
    assign out_y     = ty[SW-1 -: 16];
    generate
        if (DIMS == 3) begin : g_h
            wire          vh;
            /* verilator lint_off UNUSEDSIGNAL */
            wire [SW-1:0] th;
            /* verilator lint_on UNUSEDSIGNAL */
            pf_sum_tree #(.K(K), .IW(AW + 16), .OW(SW), .SIGNED(1)) u_h (
                .clk(clk), .rst(rst), .in_valid(in_valid), .in_data(in_sum_h), .out_valid(vh), .out_sum(th));
            assign out_h     = th[SW-1 -: 16];
            assign out_valid = vx & vy & vh;
        end else begin : g_flat
            assign out_h     = 16'd0;
            assign out_valid = vx & vy;
        end
    endgenerate

endmodule

`resetall
