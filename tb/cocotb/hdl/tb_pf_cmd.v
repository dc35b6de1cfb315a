// Test wrapper: pf_cmd with the bank's port (pf_bank_port), so that test_pf_cmd's stub of the bank meets
// the bank's own handshakes, as pf_link connects them.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_pf_cmd #(
    parameter N            = 64,
    parameter K            = 2,
    parameter MERGE        = 1,
    parameter WINDOW       = 4,
    parameter CLOCK_HZ     = 100000000,
    parameter CLKS_PER_BIT = 868,
    parameter DIMS         = 2,
    parameter MAXP         = 16
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              rq_valid,
    output wire              rq_ready,
    input  wire [1:0]        rq_kind,
    input  wire [7:0]        rq_type,
    input  wire [7:0]        rq_seq,
    input  wire [7:0]        rq_len,
    input  wire [7:0]        rq_nbytes,
    input  wire [8*MAXP-1:0] rq_payload,
    input  wire              overrun,
    input  wire              stop_err,
    output wire              t_valid,
    input  wire              t_ready,
    output wire [7:0]        t_data,
    output wire              t_last,
    output wire              bank_rst,
    output wire [15:0]       cfg_w0,
    output wire [15:0]       cfg_w1,
    output wire [15:0]       cfg_noise,
    output wire [15:0]       cfg_init,
    output wire [31:0]       cfg_seed,
    output wire [7:0]        cfg_trust_on,
    output wire [7:0]        cfg_trust_off,
    output wire [15:0]       cfg_wn,
    output wire              b_start,
    input  wire              b_start_ready,
    output wire [15:0]       b_start_x,
    output wire [15:0]       b_start_y,
    output wire [15:0]       b_start_h,
    output wire              b_s_valid,
    input  wire              b_s_ready,
    output wire [8*(DIMS-1)-1:0] b_s_z,
    output wire [15:0]       b_s_x,
    output wire [15:0]       b_s_y,
    output wire [15:0]       b_s_h,
    output wire [11:0]       b_s_heading,
    input  wire              b_m_valid,
    output wire              b_m_ready,
    input  wire [15:0]       b_m_est_x,
    input  wire [15:0]       b_m_est_y,
    input  wire [15:0]       b_m_est_h,
    input  wire [((DIMS == 3) ? 4 : 3)-1:0] b_m_max_sector,
    input  wire [8*(DIMS-1)*16-1:0]         b_m_counts,
    input  wire [15:0]       b_m_latency,
    input  wire [15:0]       b_m_period,
    output wire              dbg_valid,
    input  wire              dbg_ready,
    output wire [((K > 1) ? $clog2(K) : 1)-1:0] dbg_k,
    output wire [$clog2(N / K)-1:0]             dbg_addr,
    input  wire              dbg_rvalid,
    input  wire [15:0]       dbg_x,
    input  wire [15:0]       dbg_y,
    input  wire [15:0]       dbg_h,
    input  wire [15:0]       dbg_w,
    output wire              started,
    output wire [2:0]        last_max_sector
);
    wire                 op_valid, op_ready, res_valid, res_ready;
    wire [7:0]           op_type;
    wire [8*MAXP-1:0]    op_payload;
    wire [8*(2*DIMS+16*(DIMS-1)+6)-1:0] res_step;
    wire [64*(2*DIMS+2)-1:0]            res_particles;
    pf_cmd #(.N(N), .K(K), .MERGE(MERGE), .WINDOW(WINDOW), .CLOCK_HZ(CLOCK_HZ), .CLKS_PER_BIT(CLKS_PER_BIT),
             .MAXP(MAXP), .DIMS(DIMS)) u_cmd (
        .clk(clk), .rst(rst), .rq_valid(rq_valid), .rq_ready(rq_ready), .rq_kind(rq_kind), .rq_type(rq_type),
        .rq_seq(rq_seq), .rq_len(rq_len), .rq_nbytes(rq_nbytes), .rq_payload(rq_payload), .overrun(overrun),
        .stop_err(stop_err),
        .t_valid(t_valid), .t_ready(t_ready), .t_data(t_data), .t_last(t_last), .bank_rst(bank_rst),
        .op_valid(op_valid), .op_ready(op_ready), .op_type(op_type), .op_payload(op_payload),
        .res_valid(res_valid), .res_ready(res_ready), .res_step(res_step), .res_particles(res_particles),
        .started(started));
    pf_bank_port #(.N(N), .K(K), .DIMS(DIMS), .MAXP(MAXP)) u_port (
        .clk(clk), .rst(bank_rst), .s_valid(op_valid), .s_ready(op_ready), .s_type(op_type),
        .s_payload(op_payload), .m_valid(res_valid), .m_ready(res_ready), .m_step(res_step),
        .m_particles(res_particles), .cfg_w0(cfg_w0), .cfg_w1(cfg_w1), .cfg_noise(cfg_noise),
        .cfg_init(cfg_init), .cfg_seed(cfg_seed), .cfg_trust_on(cfg_trust_on), .cfg_trust_off(cfg_trust_off),
        .cfg_wn(cfg_wn), .b_start(b_start), .b_start_ready(b_start_ready),
        .b_start_x(b_start_x), .b_start_y(b_start_y), .b_start_h(b_start_h), .b_s_valid(b_s_valid),
        .b_s_ready(b_s_ready), .b_s_z(b_s_z), .b_s_x(b_s_x), .b_s_y(b_s_y), .b_s_h(b_s_h),
        .b_s_heading(b_s_heading), .b_m_valid(b_m_valid), .b_m_ready(b_m_ready), .b_m_est_x(b_m_est_x),
        .b_m_est_y(b_m_est_y), .b_m_est_h(b_m_est_h), .b_m_max_sector(b_m_max_sector), .b_m_counts(b_m_counts),
        .b_m_latency(b_m_latency), .b_m_period(b_m_period), .dbg_valid(dbg_valid), .dbg_ready(dbg_ready),
        .dbg_k(dbg_k), .dbg_addr(dbg_addr), .dbg_rvalid(dbg_rvalid), .dbg_x(dbg_x), .dbg_y(dbg_y),
        .dbg_h(dbg_h), .dbg_w(dbg_w), .last_max_sector(last_max_sector));
endmodule

`resetall
