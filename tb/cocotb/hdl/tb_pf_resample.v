// Test wrapper: pf_resample with its weight memory (pf_wram, MERGE read ports), which the test fills.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_pf_resample #(
    parameter M     = 32,
    parameter MERGE = 1
) (
    input  wire                  clk,
    input  wire                  rst,
    input  wire                  w_we,
    input  wire [$clog2(M)-1:0]  w_waddr,
    input  wire [15:0]           w_wdata,
    input  wire                  start,
    input  wire [$clog2(M)+15:0] sum_w,
    input  wire [15:0]           u0,
    input  wire [$clog2(M)-1:0]  ir_raddr,
    output wire [$clog2(M)-1:0]  ir_rdata,
    output wire                  done
);
    localparam AW = $clog2(M);
    wire [MERGE*AW-1:0] w_raddr;
    wire [MERGE*16-1:0] w_rdata;
    pf_wram #(.M(M), .NB(MERGE)) u_wram (
        .clk(clk), .we(w_we), .waddr(w_waddr), .wdata(w_wdata), .raddr(w_raddr), .rdata(w_rdata));
    pf_resample #(.M(M), .MERGE(MERGE)) u_dut (
        .clk(clk), .rst(rst), .start(start), .sum_w(sum_w), .u0(u0), .w_raddr(w_raddr), .w_rdata(w_rdata),
        .ir_raddr(ir_raddr), .ir_rdata(ir_rdata), .done(done));
endmodule

`resetall
