// Pipelined CORDIC atan2 in vectoring mode (docs/spec.md section 6).
//
// theta = atan2(dy, dx) in 12-bit binary angle units, one result per clock,
// latency 16 cycles: a quadrant stage, 14 micro-rotations, a rounding stage.
// Inputs are shifted left by 8 guard bits into a 27-bit datapath; the angle
// accumulates in 16-bit BAU and is rounded to 12 bits.  (0, 0) gives 0.
// A side-band tag travels with each sample.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_cordic #(
    parameter TAG_W = 1
) (
    input  wire             clk,
    input  wire             rst,
    input  wire             in_valid,
    input  wire [16:0]      in_dx,        // signed, -65535..65535
    input  wire [16:0]      in_dy,
    input  wire [TAG_W-1:0] in_tag,
    output reg              out_valid,
    output reg  [11:0]      out_theta,
    output reg  [TAG_W-1:0] out_tag
);

    localparam NIT   = 14;
    localparam GUARD = 8;
    localparam W     = 17 + GUARD + 2;    // 27

    // atan(2^-i) in 16-bit BAU, rounded to nearest.
    function [15:0] atan_bau;
        input integer i;
        begin
            case (i)
                0:  atan_bau = 16'd8192;
                1:  atan_bau = 16'd4836;
                2:  atan_bau = 16'd2555;
                3:  atan_bau = 16'd1297;
                4:  atan_bau = 16'd651;
                5:  atan_bau = 16'd326;
                6:  atan_bau = 16'd163;
                7:  atan_bau = 16'd81;
                8:  atan_bau = 16'd41;
                9:  atan_bau = 16'd20;
                10: atan_bau = 16'd10;
                11: atan_bau = 16'd5;
                12: atan_bau = 16'd3;
                13: atan_bau = 16'd1;
                default: atan_bau = 16'd0;
            endcase
        end
    endfunction

    // Stage s holds the values after s steps (stage 0: after the quadrant step),
    // packed into one vector per quantity: slice s is x_p[s*W +: W].
    reg [W*(NIT+1)-1:0]     x_p;
    reg [W*(NIT+1)-1:0]     y_p;
    reg [16*(NIT+1)-1:0]    z_p;
    reg [NIT:0]             v_p;
    reg [NIT:0]             zero_p;
    reg [TAG_W*(NIT+1)-1:0] tag_p;

    wire signed [W-1:0] dx_w = {{(W-17-GUARD){in_dx[16]}}, in_dx, {GUARD{1'b0}}};
    wire signed [W-1:0] dy_w = {{(W-17-GUARD){in_dy[16]}}, in_dy, {GUARD{1'b0}}};
    wire                left = in_dx[16];

    // Next-stage values, combinational.
    reg [W*(NIT+1)-1:0]     x_n;
    reg [W*(NIT+1)-1:0]     y_n;
    reg [16*(NIT+1)-1:0]    z_n;
    reg signed [W-1:0]      xc;
    reg signed [W-1:0]      yc;
    reg signed [W-1:0]      xs;
    reg signed [W-1:0]      ys;
    reg                     up;
    integer                 s;

    always @* begin
        // Stage 0: rotate the left half-plane by a half turn so that x >= 0.
        x_n = {W*(NIT+1){1'b0}};
        y_n = {W*(NIT+1){1'b0}};
        z_n = {16*(NIT+1){1'b0}};
        xc  = {W{1'b0}};
        yc  = {W{1'b0}};
        xs  = {W{1'b0}};
        ys  = {W{1'b0}};
        up  = 1'b0;
        x_n[0 +: W]  = left ? -dx_w : dx_w;
        y_n[0 +: W]  = left ? -dy_w : dy_w;
        z_n[0 +: 16] = left ? 16'h8000 : 16'h0000;
        // Stages 1..NIT: drive y to zero, arithmetic shifts.
        for (s = 0; s < NIT; s = s + 1) begin
            xc = x_p[s*W +: W];
            yc = y_p[s*W +: W];
            up = ~yc[W-1];                                  // y >= 0: rotate clockwise
            xs = xc >>> s;
            ys = yc >>> s;
            x_n[(s+1)*W +: W]   = up ? xc + ys : xc - ys;
            y_n[(s+1)*W +: W]   = up ? yc - xs : yc + xs;
            z_n[(s+1)*16 +: 16] = up ? z_p[s*16 +: 16] + atan_bau(s) : z_p[s*16 +: 16] - atan_bau(s);
        end
    end

    always @(posedge clk) begin
        x_p    <= x_n;
        y_p    <= y_n;
        z_p    <= z_n;
        zero_p <= {zero_p[NIT-1:0], (in_dx == 17'd0) && (in_dy == 17'd0)};
        tag_p  <= {tag_p[TAG_W*NIT-1:0], in_tag};
        if (rst) begin
            v_p <= {(NIT+1){1'b0}};
        end else begin
            v_p <= {v_p[NIT-1:0], in_valid};
        end
    end

    // Round to nearest 12-bit BAU: the 4 fraction bits are dropped on purpose.
    /* verilator lint_off UNUSEDSIGNAL */
    wire [15:0] z_round = z_p[NIT*16 +: 16] + 16'd8;
    /* verilator lint_on UNUSEDSIGNAL */

    always @(posedge clk) begin
        if (rst) begin
            out_valid <= 1'b0;
        end else begin
            out_valid <= v_p[NIT];
        end
        out_theta <= zero_p[NIT] ? 12'd0 : z_round[15:4];
        out_tag   <= tag_p[NIT*TAG_W +: TAG_W];
    end

endmodule

`resetall
