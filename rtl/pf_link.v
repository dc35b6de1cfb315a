// The device behind the byte stream: receive FIFO, frame decoder, command
// handler, filter bank, frame encoder (docs/protocol.md).  The byte-stream
// ports are the boundary where rtl/top.v attaches the UART and where
// testbenches can attach directly.  A byte offered while the FIFO is full is
// lost and counted as an overrun; the frame it belonged to is answered with
// NACK RX_OVERFLOW.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_link #(
    parameter N            = 256,
    parameter K            = 8,
    parameter MERGE        = 1,             // the resampler's merge steps a cycle (pf_bank)
    parameter WINDOW       = 4,
    parameter CLOCK_HZ     = 100000000,
    parameter CLKS_PER_BIT = 868,
    parameter BUILD_ID     = 0,
    parameter DIMS         = 2              // the bank's dimensions: 2, or 3 (docs/spec.md section 17)
) (
    input  wire       clk,
    input  wire       rst,
    input  wire       s_rx_valid,
    output wire       s_rx_ready,
    input  wire [7:0] s_rx_data,
    input  wire       s_rx_stop_err,        // the UART dropped a byte with a low stop bit (0 without a UART)
    output wire       m_tx_valid,
    input  wire       m_tx_ready,
    output wire [7:0] m_tx_data,
    output wire       started,
    output wire [2:0] max_sector            // the last step's max sector (in 3D its azimuth part)
);

    // The receive FIFO holds a full window of the longest request, every body byte stuffed (docs/protocol.md):
    // a host that keeps at most WINDOW requests in flight never loses a byte, however slow the answers.
`include "pf_protocol.vh"
    localparam MAXP         = MAX_REQUEST_PAYLOAD;
    localparam FIFO_NEED    = WINDOW * MAX_STUFFED_REQUEST;
    localparam FIFO_DEPTH   = 1 << $clog2(FIFO_NEED);
    localparam M  = N / K;
    localparam AW = $clog2(M);
    localparam KW = (K > 1) ? $clog2(K) : 1;
    localparam NS = 8 * (DIMS - 1);
    localparam SB = (DIMS == 3) ? 4 : 3;

    // -------------------------------------------------------- receive FIFO
    reg        lost;                       // bytes were lost since the last stored byte
    wire       fifo_room;
    wire       overrun = s_rx_valid && !fifo_room;
    always @(posedge clk) begin
        if (rst) begin
            lost <= 1'b0;
        end else if (overrun) begin
            lost <= 1'b1;
        end else if (s_rx_valid) begin
            lost <= 1'b0;
        end
    end
    assign s_rx_ready = fifo_room;

    wire       fifo_valid, fifo_ready;
    wire [8:0] fifo_data;
    pf_fifo #(.W(9), .D(FIFO_DEPTH)) u_fifo (
        .clk(clk), .rst(rst), .s_valid(s_rx_valid), .s_ready(fifo_room), .s_data({lost, s_rx_data}),
        .m_valid(fifo_valid), .m_ready(fifo_ready), .m_data(fifo_data));

    // -------------------------------------------------------- frames in
    wire         rq_valid, rq_ready;
    wire [1:0]   rq_kind;
    wire [7:0]   rq_type, rq_seq, rq_len, rq_nbytes;
    wire [8*MAXP-1:0] rq_payload;
    pf_frame_rx #(.MAXP(MAXP)) u_rx (
        .clk(clk), .rst(rst), .s_valid(fifo_valid), .s_ready(fifo_ready), .s_data(fifo_data[7:0]), .s_poison(fifo_data[8]),
        .rq_valid(rq_valid), .rq_ready(rq_ready), .rq_kind(rq_kind), .rq_type(rq_type), .rq_seq(rq_seq), .rq_len(rq_len),
        .rq_nbytes(rq_nbytes), .rq_payload(rq_payload));

    // -------------------------------------------------------- handler, the bank's port, the bank
    wire        t_valid, t_ready, t_last;
    wire [7:0]  t_data;
    wire        bank_rst;                  // the reset or pf_cmd's RESET: the bank's port and the bank
    // The bank's reset, registered: its own flip-flop drives the K sub-filters, apart from the link's
    // logic (timing).  A cycle later than pf_cmd's own: pf_cmd neither starts nor reads the bank in the
    // cycle after its reset.
    reg         bank_rst_q;
    always @(posedge clk) begin
        bank_rst_q <= bank_rst;
    end
    wire [15:0] cfg_w0, cfg_w1, cfg_noise, cfg_init;
    wire [31:0] cfg_seed;
    wire [7:0]  cfg_trust_on, cfg_trust_off;
    wire [15:0] cfg_wn;
    wire        b_start, b_s_valid, b_s_ready, b_m_valid, b_m_ready, b_start_ready, b_started;
    wire [15:0] b_start_x, b_start_y, b_start_h, b_s_x, b_s_y, b_s_h, b_m_est_x, b_m_est_y, b_m_est_h;
    wire [15:0] b_m_latency, b_m_period;
    wire [NS-1:0] b_s_z;
    wire [11:0] b_s_heading;
    wire [SB-1:0] b_m_max_sector;
    wire [NS*16-1:0] b_m_counts;
    wire [KW-1:0] dbg_k;
    wire [AW-1:0] dbg_addr;
    wire [15:0] dbg_x, dbg_y, dbg_h, dbg_w;
    wire        dbg_valid, dbg_ready, dbg_rvalid;

    wire                 op_valid, op_ready, res_valid, res_ready;
    wire [7:0]           op_type;
    wire [8*MAXP-1:0]    op_payload;
    wire [8*(2*DIMS+16*(DIMS-1)+6)-1:0] res_step;
    wire [64*(2*DIMS+2)-1:0]            res_particles;
    pf_cmd #(.N(N), .K(K), .MERGE(MERGE), .WINDOW(WINDOW), .CLOCK_HZ(CLOCK_HZ), .CLKS_PER_BIT(CLKS_PER_BIT),
             .BUILD_ID(BUILD_ID), .MAXP(MAXP), .DIMS(DIMS)) u_cmd (
        .clk(clk), .rst(rst),
        .rq_valid(rq_valid), .rq_ready(rq_ready), .rq_kind(rq_kind), .rq_type(rq_type), .rq_seq(rq_seq), .rq_len(rq_len),
        .rq_nbytes(rq_nbytes), .rq_payload(rq_payload), .overrun(overrun), .stop_err(s_rx_stop_err),
        .t_valid(t_valid), .t_ready(t_ready), .t_data(t_data), .t_last(t_last), .bank_rst(bank_rst),
        .op_valid(op_valid), .op_ready(op_ready), .op_type(op_type), .op_payload(op_payload),
        .res_valid(res_valid), .res_ready(res_ready), .res_step(res_step), .res_particles(res_particles),
        .started(started));

    pf_bank_port #(.N(N), .K(K), .DIMS(DIMS), .MAXP(MAXP)) u_port (
        .clk(clk), .rst(bank_rst),
        .s_valid(op_valid), .s_ready(op_ready), .s_type(op_type), .s_payload(op_payload),
        .m_valid(res_valid), .m_ready(res_ready), .m_step(res_step), .m_particles(res_particles),
        .cfg_w0(cfg_w0), .cfg_w1(cfg_w1), .cfg_noise(cfg_noise), .cfg_init(cfg_init),
        .cfg_seed(cfg_seed), .cfg_trust_on(cfg_trust_on), .cfg_trust_off(cfg_trust_off), .cfg_wn(cfg_wn),
        .b_start(b_start), .b_start_ready(b_start_ready),
        .b_start_x(b_start_x), .b_start_y(b_start_y), .b_start_h(b_start_h),
        .b_s_valid(b_s_valid), .b_s_ready(b_s_ready), .b_s_z(b_s_z), .b_s_x(b_s_x), .b_s_y(b_s_y), .b_s_h(b_s_h),
        .b_s_heading(b_s_heading), .b_m_valid(b_m_valid), .b_m_ready(b_m_ready), .b_m_est_x(b_m_est_x),
        .b_m_est_y(b_m_est_y), .b_m_est_h(b_m_est_h), .b_m_max_sector(b_m_max_sector), .b_m_counts(b_m_counts),
        .b_m_latency(b_m_latency), .b_m_period(b_m_period),
        .dbg_valid(dbg_valid), .dbg_ready(dbg_ready), .dbg_k(dbg_k), .dbg_addr(dbg_addr),
        .dbg_rvalid(dbg_rvalid), .dbg_x(dbg_x), .dbg_y(dbg_y), .dbg_h(dbg_h), .dbg_w(dbg_w),
        .last_max_sector(max_sector));

    pf_bank #(.N(N), .K(K), .MERGE(MERGE), .DIMS(DIMS)) u_bank (
        .clk(clk), .rst(bank_rst_q),
        .cfg_w0(cfg_w0), .cfg_w1(cfg_w1), .cfg_noise(cfg_noise), .cfg_init(cfg_init), .cfg_seed(cfg_seed),
        .cfg_trust_on(cfg_trust_on), .cfg_trust_off(cfg_trust_off), .cfg_wn(cfg_wn),
        .start(b_start), .start_x(b_start_x), .start_y(b_start_y), .start_h(b_start_h), .start_ready(b_start_ready),
        .started(b_started),
        .s_valid(b_s_valid), .s_ready(b_s_ready), .s_z(b_s_z), .s_x(b_s_x), .s_y(b_s_y), .s_h(b_s_h),
        .s_heading(b_s_heading),
        .m_valid(b_m_valid), .m_ready(b_m_ready), .m_est_x(b_m_est_x), .m_est_y(b_m_est_y), .m_est_h(b_m_est_h),
        .m_max_sector(b_m_max_sector), .m_counts(b_m_counts),
        .m_latency(b_m_latency), .m_period(b_m_period),
        .dbg_valid(dbg_valid), .dbg_ready(dbg_ready), .dbg_k(dbg_k), .dbg_addr(dbg_addr),
        .dbg_rvalid(dbg_rvalid), .dbg_x(dbg_x), .dbg_y(dbg_y), .dbg_h(dbg_h), .dbg_w(dbg_w));

    // -------------------------------------------------------- frames out
    pf_frame_tx u_tx (
        .clk(clk), .rst(rst), .s_valid(t_valid), .s_ready(t_ready), .s_data(t_data), .s_last(t_last),
        .m_valid(m_tx_valid), .m_ready(m_tx_ready), .m_data(m_tx_data));

    // The handler tracks the run itself; this one is for waveforms only.
    wire unused_ok = &{1'b0, b_started};

endmodule

`resetall
