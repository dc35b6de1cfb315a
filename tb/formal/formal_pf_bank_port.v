// Formal harness (yosys-smtbmc): pf_bank_port gives each request one result and one handshake of its kind
// with the bank.  The properties and the invariants that make them inductive live in rtl/pf_bank_port.v
// (`ifdef FORMAL, from its ports alone); this file is their environment: N = 16, K = 2, a reset first,
// then any requests of the four types it takes (as pf_cmd sends it only those) and any bank.  make formal
// checks it to depth 16 from reset and by induction.
`default_nettype none
module formal_pf_bank_port (
    input wire         clk,
    input wire         rst,
    input wire         s_valid,
    input wire [7:0]   s_type,
    input wire [127:0] s_payload,
    input wire         m_ready,
    input wire         b_start_ready,
    input wire         b_s_ready,
    input wire         b_m_valid,
    input wire [15:0]  b_m_est_x,
    input wire [15:0]  b_m_est_y,
    input wire [2:0]   b_m_max_sector,
    input wire [127:0] b_m_counts,
    input wire [15:0]  b_m_latency,
    input wire [15:0]  b_m_period,
    input wire         dbg_ready,
    input wire         dbg_rvalid,
    input wire [15:0]  dbg_x,
    input wire [15:0]  dbg_y,
    input wire [15:0]  dbg_w
);
`include "pf_protocol.vh"
    wire         s_ready, m_valid, b_start, b_s_valid, b_m_ready, dbg_valid;
    wire [207:0] m_step;
    wire [383:0] m_particles;
    wire [15:0]  cfg_w0, cfg_w1, cfg_noise, cfg_init, b_start_x, b_start_y, b_start_h, b_s_x, b_s_y, b_s_h;
    wire [31:0]  cfg_seed;
    wire [7:0]   cfg_trust_on, cfg_trust_off;
    wire [15:0]  cfg_wn;
    wire [7:0]   b_s_z;
    wire [11:0]  b_s_heading;
    wire [0:0]   dbg_k;
    wire [2:0]   dbg_addr, last_max_sector;
    pf_bank_port #(.N(16), .K(2), .DIMS(2), .MAXP(16)) dut (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_ready(s_ready), .s_type(s_type), .s_payload(s_payload),
        .m_valid(m_valid), .m_ready(m_ready), .m_step(m_step), .m_particles(m_particles),
        .cfg_w0(cfg_w0), .cfg_w1(cfg_w1), .cfg_noise(cfg_noise), .cfg_init(cfg_init), .cfg_seed(cfg_seed),
        .cfg_trust_on(cfg_trust_on), .cfg_trust_off(cfg_trust_off), .cfg_wn(cfg_wn), .b_start(b_start), .b_start_ready(b_start_ready), .b_start_x(b_start_x), .b_start_y(b_start_y),
        .b_start_h(b_start_h), .b_s_valid(b_s_valid), .b_s_ready(b_s_ready), .b_s_z(b_s_z), .b_s_x(b_s_x),
        .b_s_y(b_s_y), .b_s_h(b_s_h), .b_s_heading(b_s_heading), .b_m_valid(b_m_valid), .b_m_ready(b_m_ready),
        .b_m_est_x(b_m_est_x), .b_m_est_y(b_m_est_y), .b_m_est_h(16'd0), .b_m_max_sector(b_m_max_sector),
        .b_m_counts(b_m_counts), .b_m_latency(b_m_latency), .b_m_period(b_m_period), .dbg_valid(dbg_valid),
        .dbg_ready(dbg_ready), .dbg_k(dbg_k), .dbg_addr(dbg_addr), .dbg_rvalid(dbg_rvalid), .dbg_x(dbg_x),
        .dbg_y(dbg_y), .dbg_h(16'd0), .dbg_w(dbg_w), .last_max_sector(last_max_sector));
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
    always @* if (s_valid) assume(s_type == T_CONFIGURE || s_type == T_START || s_type == T_STEP || s_type == T_READ);
endmodule
