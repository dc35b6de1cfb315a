// Test wrapper: pf_resample with its weight memory, which the test fills.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_pf_resample #(
    parameter M  = 32,
    parameter AW = $clog2(M)
) (
    input  wire           clk,
    input  wire           rst,
    input  wire           w_we,
    input  wire [AW-1:0]  w_waddr,
    input  wire [15:0]    w_wdata,
    input  wire           start,
    input  wire [AW+15:0] sum_w,
    input  wire [15:0]    u0,
    input  wire [AW-1:0]  ir_raddr,
    output wire [AW-1:0]  ir_rdata,
    input  wire [AW-1:0]  id_raddr,
    output wire [AW-1:0]  id_rdata,
    output wire           done
);
    wire [AW-1:0] w_raddr;
    wire [15:0]   w_rdata;
    pf_ram_dp #(.W(16), .D(M), .AW(AW)) u_wram (
        .clk(clk), .we(w_we), .waddr(w_waddr), .wdata(w_wdata), .re(1'b1), .raddr(w_raddr), .rdata(w_rdata));
    pf_resample #(.M(M), .AW(AW)) u_dut (
        .clk(clk), .rst(rst), .start(start), .sum_w(sum_w), .u0(u0), .w_raddr(w_raddr), .w_rdata(w_rdata),
        .ir_raddr(ir_raddr), .ir_rdata(ir_rdata), .id_raddr(id_raddr), .id_rdata(id_rdata), .done(done));
endmodule

`resetall
