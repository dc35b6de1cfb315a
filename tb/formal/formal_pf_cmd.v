// Formal harness: the step-window logic of pf_cmd (N = 16, K = 2, W = 4), with the frames, the bank's
// answers and the response sink all free for the solver.
//  - The bank is only ever started for the run's next step number: a STEP whose number was run before
//    (cached or stale), or one ahead of the next, never starts it; so no step runs twice or out of order.
//  - Every frame taken gets exactly one response, but a framing error (none) and a STEP aborted by a
//    RESET (the RESET's answer only); no frame is taken while an answer is due, but such a RESET.
// make formal checks it to depth 24 (START, a first STEP, refusals, an abort; 3 min with Yices).  A
// replayed STEP needs a whole 31-byte answer first, about 50 cycles: at that depth the solver did not
// finish in half an hour, so the cached path is tested (tb/cocotb/test_pf_cmd.py, pfhost fuzz), not proved.
// It found two defects: a hard reset could send a RESET answer (soft_rst powered up set), and the bank
// saw a step handshake in the cycle a RESET's abort reset it.
`default_nettype none
module formal_pf_cmd (
    input wire         clk,
    input wire         rst,
    input wire         f_valid,
    input wire [1:0]   f_kind,
    input wire [7:0]   f_type,
    input wire [7:0]   f_seq,
    input wire [7:0]   f_len,
    input wire [7:0]   f_nbytes,
    input wire [127:0] f_payload,
    input wire         overrun,
    input wire         t_ready,
    input wire         b_s_ready,
    input wire         b_m_valid,
    input wire [15:0]  b_m_est_x,
    input wire [15:0]  b_m_est_y,
    input wire [2:0]   b_m_max_sector,
    input wire [127:0] b_m_counts,
    input wire [15:0]  b_m_cycles,
    input wire [15:0]  dbg_x,
    input wire [15:0]  dbg_y,
    input wire [15:0]  dbg_w
);
    wire        f_ready, t_valid, t_last, bank_rst, b_start, b_s_valid, b_m_ready, started;
    wire [7:0]  t_data, b_s_z;
    wire [15:0] cfg_w0, cfg_w1, cfg_noise, cfg_init, b_start_x, b_start_y, b_s_x, b_s_y;
    wire [31:0] cfg_seed;
    wire [11:0] b_s_heading;
    wire [0:0]  dbg_k;
    wire [2:0]  dbg_addr, last_max_sector;
    pf_cmd #(.N(16), .K(2), .WINDOW(4), .CLOCK_HZ(100000000), .CLKS_PER_BIT(4), .MAXP(16)) dut (
        .clk(clk), .rst(rst), .f_valid(f_valid), .f_ready(f_ready), .f_kind(f_kind), .f_type(f_type),
        .f_seq(f_seq), .f_len(f_len), .f_nbytes(f_nbytes), .f_payload(f_payload), .overrun(overrun),
        .t_valid(t_valid), .t_ready(t_ready), .t_data(t_data), .t_last(t_last), .bank_rst(bank_rst),
        .cfg_w0(cfg_w0), .cfg_w1(cfg_w1), .cfg_noise(cfg_noise), .cfg_init(cfg_init), .cfg_seed(cfg_seed),
        .b_start(b_start), .b_start_x(b_start_x), .b_start_y(b_start_y), .b_s_valid(b_s_valid),
        .b_s_ready(b_s_ready), .b_s_z(b_s_z), .b_s_x(b_s_x), .b_s_y(b_s_y), .b_s_heading(b_s_heading),
        .b_m_valid(b_m_valid), .b_m_ready(b_m_ready), .b_m_est_x(b_m_est_x), .b_m_est_y(b_m_est_y),
        .b_m_max_sector(b_m_max_sector), .b_m_counts(b_m_counts), .b_m_cycles(b_m_cycles), .dbg_k(dbg_k),
        .dbg_addr(dbg_addr), .dbg_x(dbg_x), .dbg_y(dbg_y), .dbg_w(dbg_w), .started(started),
        .last_max_sector(last_max_sector));

    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
    always @* if (!init) assume(!rst);
    // the frame decoder holds a frame until it is taken, as pf_frame_rx does
    reg        pv;
    reg [1:0]  pk;
    reg [7:0]  pt, pl;
    always @(posedge clk) begin
        pv <= !rst && f_valid && !f_ready;
        pk <= f_kind;
        pt <= f_type;
        pl <= f_len;
    end
    always @* if (pv) assume(f_valid && f_kind == pk && f_type == pt && f_len == pl);

    wire take = f_valid && f_ready;
    wire good = (f_kind == 2'd0) && (f_nbytes == f_len + 8'd5) && (f_nbytes <= 8'd21);
    wire is_start = take && good && f_type == 8'h03 && f_len == 8'd8;
    wire is_reset = take && good && f_type == 8'h07 && f_len == 8'd0;
    wire [31:0] pay_num = {f_payload[7:0], f_payload[15:8], f_payload[23:16], f_payload[31:24]};
    wire [31:0] start_first = {f_payload[39:32], f_payload[47:40], f_payload[55:48], f_payload[63:56]};

    reg        run;                        // a START was taken since the last RESET
    reg [31:0] hnext;                      // the run's next step number, from the harness's own count
    reg [31:0] cur_num;                    // the step number of the frame being handled
    reg [7:0]  owed;                       // answers due for frames taken
    wire       done = t_valid && t_ready && t_last;
    always @(posedge clk) begin
        if (rst) begin
            run   <= 1'b0;
            owed  <= 8'd0;
        end else begin
            if (take) cur_num <= pay_num;
            if (is_start) begin
                run   <= 1'b1;
                hnext <= start_first;
            end
            if (is_reset) run <= 1'b0;
            if (b_m_valid && b_m_ready) hnext <= hnext + 1'b1;
            // a framing error is owed nothing; a RESET taken while an answer is due aborts that one
            owed <= owed + ((take && f_kind != 2'd2 && !(is_reset && owed != 8'd0)) ? 8'd1 : 8'd0)
                         - (done ? 8'd1 : 8'd0);
        end
    end
    always @* begin
        if (!init && !rst) begin
            if (b_s_valid && b_s_ready) begin
                assert(run && cur_num == hnext);      // the bank runs the next step only
            end
            assert(owed <= 8'd1);                      // one answer at a time, exactly one per frame
            if (take && owed != 8'd0) begin
                assert(is_reset);                      // nothing is taken while an answer is due, but RESET
            end
            if (done) begin
                assert(owed == 8'd1);                  // no answer that nobody asked for
            end
        end
    end
endmodule
