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

    // Stage s holds the values after s steps (stage 0: after the quadrant step).
    wire [W-1:0]     x_w    [0:NIT];
    wire [W-1:0]     y_w    [0:NIT];
    wire [15:0]      z_w    [0:NIT];
    wire             v_w    [0:NIT];
    wire             zero_w [0:NIT];
    wire [TAG_W-1:0] tag_w  [0:NIT];

    wire signed [W-1:0] dx_w = {{(W-17-GUARD){in_dx[16]}}, in_dx, {GUARD{1'b0}}};
    wire signed [W-1:0] dy_w = {{(W-17-GUARD){in_dy[16]}}, in_dy, {GUARD{1'b0}}};
    wire                left = in_dx[16];

    // Stage 0: rotate the left half-plane by a half turn so that x >= 0.
    reg [W-1:0]     x0_q, y0_q;
    reg [15:0]      z0_q;
    reg             v0_q, zero0_q;
    reg [TAG_W-1:0] tag0_q;
    always @(posedge clk) begin
        if (in_valid) begin
            x0_q    <= left ? -dx_w : dx_w;
            y0_q    <= left ? -dy_w : dy_w;
            z0_q    <= left ? 16'h8000 : 16'h0000;
            zero0_q <= (in_dx == 17'd0) && (in_dy == 17'd0);
            tag0_q  <= in_tag;
        end
        v0_q    <= rst ? 1'b0 : in_valid;
    end
    assign x_w[0]    = x0_q;
    assign y_w[0]    = y0_q;
    assign z_w[0]    = z0_q;
    assign v_w[0]    = v0_q;
    assign zero_w[0] = zero0_q;
    assign tag_w[0]  = tag0_q;

    // Stages 1..NIT: drive y to zero; arithmetic shifts by the stage number.
    genvar s;
    generate
        for (s = 0; s < NIT; s = s + 1) begin : g_stage
            wire signed [W-1:0] xc = x_w[s];
            wire signed [W-1:0] yc = y_w[s];
            wire                up = ~yc[W-1];              // y >= 0: rotate clockwise
            wire signed [W-1:0] xs = xc >>> s;
            wire signed [W-1:0] ys = yc >>> s;
            wire [15:0]         a  = atan_bau(s);
            reg  [W-1:0]        x_q, y_q;
            reg  [15:0]         z_q;
            reg                 v_q, zero_q;
            reg  [TAG_W-1:0]    tag_q;
            always @(posedge clk) begin
                if (v_w[s]) begin               // data moves only with a valid sample
                    x_q    <= up ? xc + ys : xc - ys;
                    y_q    <= up ? yc - xs : yc + xs;
                    z_q    <= up ? z_w[s] + a : z_w[s] - a;
                    zero_q <= zero_w[s];
                    tag_q  <= tag_w[s];
                end
                v_q    <= rst ? 1'b0 : v_w[s];
            end
            assign x_w[s+1]    = x_q;
            assign y_w[s+1]    = y_q;
            assign z_w[s+1]    = z_q;
            assign v_w[s+1]    = v_q;
            assign zero_w[s+1] = zero_q;
            assign tag_w[s+1]  = tag_q;
        end
    endgenerate

    // Round to nearest 12-bit BAU: the 4 fraction bits are dropped on purpose.
    /* verilator lint_off UNUSEDSIGNAL */
    wire [15:0] z_round = z_w[NIT] + 16'd8;
    /* verilator lint_on UNUSEDSIGNAL */

    always @(posedge clk) begin
        if (rst) begin
            out_valid <= 1'b0;
        end else begin
            out_valid <= v_w[NIT];
        end
        out_theta <= zero_w[NIT] ? 12'd0 : z_round[15:4];
        out_tag   <= tag_w[NIT];
    end

endmodule

`resetall
