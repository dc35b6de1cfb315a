// Test wrapper: pf_sampling with an IndR memory the test fills, and
// its ring routing looped back to itself (a ring of one sub-filter, K = 1).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_pf_sampling #(
    parameter M    = 32,
    parameter DIMS = 2,
    parameter AW   = $clog2(M)
) (
    input  wire           clk,
    input  wire           rst,
    input  wire           ir_we,
    input  wire [AW-1:0]  ind_waddr,
    input  wire [AW-1:0]  ind_wdata,
    input  wire           a_valid,
    input  wire           a_first,
    input  wire [AW-1:0]  a_slot,
    input  wire [AW-1:0]  a_next,
    input  wire           a_last,
    input  wire           init,
    input  wire [15:0]    init_x,
    input  wire [15:0]    init_y,
    input  wire [15:0]    init_h,
    input  wire [15:0]    scale,
    input  wire [15:0]    word,
    input  wire [15:0]    word_hi,
    input  wire           word_valid,
    output wire           out_valid,
    output wire           out_last,
    output wire [15:0]    out_x,
    output wire [15:0]    out_y,
    output wire [15:0]    out_h,
    output wire [AW-1:0]  out_waddr,
    output wire [15:0]    imp_x,
    output wire [15:0]    imp_y,
    output wire [AW+15:0] sum_x,
    output wire [AW+15:0] sum_y,
    output wire [AW+15:0] sum_h
);
    wire [AW-1:0] ir_raddr, ir_rdata;
    wire [15:0]   rx, ry, rh, dbg_x, dbg_y, dbg_h;
    pf_ram_dp #(.W(AW), .D(M)) u_indr (
        .clk(clk), .we(ir_we), .waddr(ind_waddr), .wdata(ind_wdata), .re(1'b1), .raddr(ir_raddr), .rdata(ir_rdata));
    pf_sampling #(.M(M), .DIMS(DIMS)) u_dut (
        .clk(clk), .rst(rst), .a_valid(a_valid), .a_first(a_first), .a_slot(a_slot), .a_next(a_next), .a_last(a_last),
        .init(init), .init_x(init_x), .init_y(init_y), .init_h(init_h), .scale(scale), .word(word),
        .word_hi(word_hi), .word_valid(word_valid),
        .ir_raddr(ir_raddr), .ir_rdata(ir_rdata),
        .route_out_x(rx), .route_out_y(ry), .route_out_h(rh), .route_in_x(rx), .route_in_y(ry), .route_in_h(rh),
        .out_valid(out_valid), .out_last(out_last), .out_x(out_x), .out_y(out_y), .out_h(out_h),
        .out_waddr(out_waddr), .imp_x(imp_x), .imp_y(imp_y), .sum_x(sum_x), .sum_y(sum_y), .sum_h(sum_h),
        .dbg_sel(1'b0), .dbg_addr({AW{1'b0}}), .dbg_x(dbg_x), .dbg_y(dbg_y), .dbg_h(dbg_h));
endmodule

`resetall
