// Formal harness: the step-window logic of pf_cmd (N = 16, K = 2, W = 4), with the frames, the bank's
// answers and the response sink all free for the solver.  The properties and the invariants that make
// them inductive live in rtl/pf_cmd.v (`ifdef FORMAL, from its ports alone); this file is their
// environment: a reset first, then frames held until taken as pf_frame_rx holds them.
//  - The bank is only ever started for the run's next step number: a STEP whose number was run before
//    (cached or stale), or one ahead of the next, never starts it; so no step runs twice or out of order.
//  - Every frame taken gets exactly one response, but a framing error (none) and a STEP aborted by a
//    RESET before its answer began (the RESET's answer only); no frame is taken while an answer is due,
//    but such a RESET.
// make formal checks it to depth 24 from reset and by induction (any run length, cached and replayed
// STEPs included).  It found three defects: a hard reset could send a RESET answer (soft_rst powered up
// set), the bank saw a step handshake in the cycle a RESET's abort reset it, and a second RESET taken
// in that cycle was never answered.
`default_nettype none
module formal_pf_cmd (
    input wire         clk,
    input wire         rst,
    input wire         rq_valid,
    input wire [1:0]   rq_kind,
    input wire [7:0]   rq_type,
    input wire [7:0]   rq_seq,
    input wire [7:0]   rq_len,
    input wire [7:0]   rq_nbytes,
    input wire [127:0] rq_payload,
    input wire         overrun,
    input wire         t_ready,
    input wire         b_s_ready,
    input wire         b_start_ready,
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
    wire        rq_ready, t_valid, t_last, bank_rst, b_start, b_s_valid, b_m_ready, started, dbg_valid;
    wire [7:0]  t_data, b_s_z;
    wire [15:0] cfg_w0, cfg_w1, cfg_noise, cfg_init, b_start_x, b_start_y, b_s_x, b_s_y;
    wire [31:0] cfg_seed;
    wire [11:0] b_s_heading;
    wire [0:0]  dbg_k;
    wire [2:0]  dbg_addr, last_max_sector;
    pf_cmd #(.N(16), .K(2), .WINDOW(4), .CLOCK_HZ(100000000), .CLKS_PER_BIT(4), .MAXP(16)) dut (
        .clk(clk), .rst(rst), .rq_valid(rq_valid), .rq_ready(rq_ready), .rq_kind(rq_kind), .rq_type(rq_type),
        .rq_seq(rq_seq), .rq_len(rq_len), .rq_nbytes(rq_nbytes), .rq_payload(rq_payload), .overrun(overrun),
        .t_valid(t_valid), .t_ready(t_ready), .t_data(t_data), .t_last(t_last), .bank_rst(bank_rst),
        .cfg_w0(cfg_w0), .cfg_w1(cfg_w1), .cfg_noise(cfg_noise), .cfg_init(cfg_init), .cfg_seed(cfg_seed),
        .b_start(b_start), .b_start_ready(b_start_ready), .b_start_x(b_start_x), .b_start_y(b_start_y),
        .b_s_valid(b_s_valid),
        .b_s_ready(b_s_ready), .b_s_z(b_s_z), .b_s_x(b_s_x), .b_s_y(b_s_y), .b_s_heading(b_s_heading),
        .b_m_valid(b_m_valid), .b_m_ready(b_m_ready), .b_m_est_x(b_m_est_x), .b_m_est_y(b_m_est_y),
        .b_m_max_sector(b_m_max_sector), .b_m_counts(b_m_counts), .b_m_latency(b_m_latency),
        .b_m_period(b_m_period), .dbg_valid(dbg_valid), .dbg_ready(dbg_ready), .dbg_k(dbg_k),
        .dbg_addr(dbg_addr), .dbg_rvalid(dbg_rvalid), .dbg_x(dbg_x), .dbg_y(dbg_y), .dbg_w(dbg_w), .started(started),
        .last_max_sector(last_max_sector));

    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
    always @* if (!init) assume(!rst);
    // the frame decoder holds a frame until it is taken, as pf_frame_rx does
    reg        pv;
    reg [1:0]  pk;
    reg [7:0]  pt, pl, pn;
    always @(posedge clk) begin
        pv <= !rst && rq_valid && !rq_ready;
        pk <= rq_kind;
        pt <= rq_type;
        pl <= rq_len;
        pn <= rq_nbytes;
    end
    always @* if (pv) assume(rq_valid && rq_kind == pk && rq_type == pt && rq_len == pl && rq_nbytes == pn);

endmodule
