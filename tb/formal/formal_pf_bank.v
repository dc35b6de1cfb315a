// Formal harness (yosys-smtbmc): the bank's registered s_ready is the expression it stands for (idle,
// started, no result pending or held, no debug read in flight), whatever the inputs and the sub-filters
// do.  The property lives in rtl/pf_bank.v (`ifdef FORMAL); this file is its environment: the smallest
// bank (N = 8, K = 1), a reset first, then any inputs.  make formal checks it from reset and by induction.
`default_nettype none
module formal_pf_bank (
    input wire        clk,
    input wire        rst,
    input wire [15:0] cfg_w0, cfg_w1, cfg_noise, cfg_init,
    input wire [31:0] cfg_seed,
    input wire [7:0]  cfg_trust_on, cfg_trust_off,
    input wire [15:0] cfg_wn,
    input wire        start,
    input wire [15:0] start_x, start_y, start_h,
    input wire        s_valid,
    input wire [7:0]  s_z,
    input wire [15:0] s_x, s_y, s_h,
    input wire [11:0] s_heading,
    input wire        m_ready,
    input wire        dbg_valid,
    input wire [2:0]  dbg_addr
);
    wire        start_ready, started, s_ready, m_valid, dbg_ready, dbg_rvalid;
    wire [15:0] m_est_x, m_est_y, m_est_h, m_latency, m_period, dbg_x, dbg_y, dbg_h, dbg_w;
    wire [2:0]  m_max_sector;
    wire [127:0] m_counts;
    pf_bank #(.N(8), .K(1), .MERGE(1), .DIMS(2)) dut (
        .clk(clk), .rst(rst), .cfg_w0(cfg_w0), .cfg_w1(cfg_w1), .cfg_noise(cfg_noise), .cfg_init(cfg_init),
        .cfg_seed(cfg_seed), .cfg_trust_on(cfg_trust_on), .cfg_trust_off(cfg_trust_off), .cfg_wn(cfg_wn),
        .start(start), .start_x(start_x), .start_y(start_y), .start_h(start_h),
        .start_ready(start_ready), .started(started), .s_valid(s_valid), .s_ready(s_ready), .s_z(s_z),
        .s_x(s_x), .s_y(s_y), .s_h(s_h), .s_heading(s_heading), .m_valid(m_valid), .m_ready(m_ready),
        .m_est_x(m_est_x), .m_est_y(m_est_y), .m_est_h(m_est_h), .m_max_sector(m_max_sector),
        .m_counts(m_counts), .m_latency(m_latency), .m_period(m_period), .dbg_valid(dbg_valid),
        .dbg_ready(dbg_ready), .dbg_k(1'b0), .dbg_addr(dbg_addr), .dbg_rvalid(dbg_rvalid), .dbg_x(dbg_x),
        .dbg_y(dbg_y), .dbg_h(dbg_h), .dbg_w(dbg_w));
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
endmodule
