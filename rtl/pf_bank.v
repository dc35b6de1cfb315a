// The filter bank: K sub-filters of M = N/K particles in a ring, the parallel
// LFSR, the sector check, the mean estimation block and the controller
// (docs/spec.md, docs/architecture.md).
//
// Interface:
//   settings  cfg_*: held stable by the owner while the bank runs
//   start     pulse in IDLE: reload the LFSR from cfg_seed, arm initialisation at (start_x, start_y)
//   step in   s_valid/s_ready: photodiode byte, UGV X, Y (Q8.7), heading (12-bit BAU)
//   result    m_valid/m_ready: estimate, max sector, the 8 counts, the step's latency and the period
//             of the iteration before it; raised while the resampling runs on (docs/spec.md section 14)
//   debug     dbg_valid/dbg_ready while idle: particle X, Y and weight of sub-filter dbg_k at dbg_addr,
//             answered with a dbg_rvalid pulse
//
// DIMS = 3 is the 3D bank of docs/spec.md section 17, the same blocks with a third coordinate h (the
// spec's z, the height: start_h, s_h, m_est_h, dbg_h), a 16-bit sensor word s_z, 16 sectors (m_counts,
// a 4-bit m_max_sector) and two LFSR words a slot (the LFSR's wide draw), in the same cycles.  With
// DIMS = 2 the h ports are unused (outputs 0) and the bank is the paper's.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_bank #(
    parameter N     = 256,
    parameter K     = 8,
    parameter MERGE = 1,            // the resampler's merge steps a cycle: 1 (fewer LUTs) or 2 (M fewer cycles)
    parameter DIMS  = 2             // 2 (the paper's UGV) or 3 (spec 17)
) (
    input  wire            clk,
    input  wire            rst,
    // run-time settings
    input  wire [15:0]     cfg_w0,
    input  wire [15:0]     cfg_w1,
    input  wire [15:0]     cfg_noise,
    input  wire [15:0]     cfg_init,
    input  wire [31:0]     cfg_seed,
    input  wire [7:0]      cfg_trust_on,  // sensor trust (docs/spec.md section 18): 0, 0 is the paper's filter
    input  wire [7:0]      cfg_trust_off,
    input  wire [15:0]     cfg_wn,
    // start a run
    input  wire            start,
    input  wire [15:0]     start_x,
    input  wire [15:0]     start_y,
    input  wire [15:0]     start_h,       // DIMS = 3
    output wire            start_ready,
    output reg             started,
    // step
    input  wire            s_valid,
    output wire            s_ready,
    input  wire [8*(DIMS-1)-1:0] s_z,     // bit j = sensor j: 8 sensors, 16 in 3D
    input  wire [15:0]     s_x,
    input  wire [15:0]     s_y,
    input  wire [15:0]     s_h,           // DIMS = 3
    input  wire [11:0]     s_heading,
    // result
    output reg             m_valid,
    input  wire            m_ready,
    output wire [15:0]     m_est_x,       // held by the mean and sector blocks until the next step
    output wire [15:0]     m_est_y,
    output wire [15:0]     m_est_h,       // DIMS = 3 (0 otherwise)
    output wire [((DIMS == 3) ? 4 : 3)-1:0] m_max_sector,
    output wire [8*(DIMS-1)*16-1:0]         m_counts,   // sector j in m_counts[16j +: 16]
    output reg  [15:0]     m_latency,     // edges from the one that took the step to the one raising m_valid
    output reg  [15:0]     m_period,      // the iteration before: edges from its start to the first that could
                                          // take the next step (0 on the first step after a start)
    // debug read of the memories while idle
    input  wire            dbg_valid,
    output wire            dbg_ready,
    input  wire [((K > 1) ? $clog2(K) : 1)-1:0] dbg_k,
    input  wire [$clog2(N / K)-1:0]             dbg_addr,
    output wire            dbg_rvalid,    // a pulse: dbg_x, dbg_y, dbg_w hold the word asked for
    output wire [15:0]     dbg_x,
    output wire [15:0]     dbg_y,
    output wire [15:0]     dbg_h,         // DIMS = 3 (0 otherwise)
    output wire [15:0]     dbg_w
);

    localparam M  = N / K;                  // particles per sub-filter
    localparam AW = $clog2(M);              // particle address
    localparam CW = AW + 1;                 // one sub-filter's sector count, 0..M
    localparam TW = 16;                     // cycle counters
    localparam NS = 8 * (DIMS - 1);         // sectors (= sensors)
    localparam SB = (DIMS == 3) ? 4 : 3;    // sector index bits

    // ------------------------------------------------------------ checks
    generate
        if (N < 8 || (N & (N - 1)) != 0) begin : g_bad_n
            pf_bank_parameter_error_N_must_be_a_power_of_two u_err ();
        end
        if (K < 1 || K > 64 || (K & (K - 1)) != 0) begin : g_bad_k
            pf_bank_parameter_error_K_must_be_a_power_of_two_1_to_64 u_err ();
        end
        if (M < 8 || M > 256) begin : g_bad_m          // with N and K powers of two, also K <= N
            pf_bank_parameter_error_M_equal_to_N_over_K_must_be_8_to_256 u_err ();
        end
        if (DIMS != 2 && DIMS != 3) begin : g_bad_dims
            pf_bank_parameter_error_DIMS_must_be_2_or_3 u_err ();
        end
    endgenerate

    localparam [AW:0] M_SLOTS = M[AW:0];

    localparam [1:0] S_IDLE   = 2'd0,       // waiting for a step (the resampling of the last one is done)
                     S_ISSUE  = 2'd1,       // M slots to the sub-filters, then the U0 draw
                     S_WAIT_A = 2'd2,       // until every sub-filter wrote its last weight
                     S_RESAMP = 2'd3;       // the resampling; the result leaves as soon as the trees have it

    reg  [1:0]  state;
    reg  [AW:0] slot;                       // 0..M: M slots, then the U0 draw
    reg  [AW:0] slot_p1;                    // slot + 1: the next slot, whose IndR entry is read a cycle ahead
    reg         init_flag;
    reg  [15:0] init_x, init_y, init_h;
    reg  [NS-1:0] z_q;
    reg  [15:0] ugv_x_q, ugv_y_q, ugv_h_q;
    reg  [11:0] heading_q;
    reg  [TW-1:0] cycles;                   // edges since the step was taken
    reg         rs_start;
    reg         first;                      // the cycle after slot 0 is issued: the sums clear (four cycles before the
                                            // first particle adds in), from the state, not the handshake (timing)
    reg         res_due;                    // the step's result is not yet raised
    reg         have_mean, have_sect;       // the trees' results, caught whenever they pulse
    /* verilator lint_off UNUSEDSIGNAL */
    wire [3:0]  dbg_pipe;                   // debug reads in flight (pf_dbg_read); bit 3 read by the proof only
    /* verilator lint_on UNUSEDSIGNAL */
    wire [AW-1:0] dbg_addr_q;               // the debug read's address, registered

    wire        idle    = (state == S_IDLE);
    // The K sub-filters' done flags each ANDed once (`keep`: not folded by ABC into the state's enable
    // together with the step's handshake, a path from pf_cmd to the farthest sub-filter; timing).
    (* keep *) wire rs_all = &rs_done;
    wire        rs_fin  = (state == S_RESAMP) && rs_all && !rs_start;
    assign start_ready = idle;
    assign dbg_ready   = idle;
    // A step is taken when the bank is idle and started, no result is pending and no debug read is in
    // flight: idle && started && !m_valid && !res_due && dbg_pipe == 0, kept in a register of its own
    // (ready_q) set from those registers' next values, so that the step's handshake is one LUT before the
    // state's enable (timing).  Cycle for cycle the same as the expression.
    reg         ready_q;
    assign s_ready     = ready_q && !start && !dbg_valid;

    wire        issue   = (state == S_ISSUE) && (slot < M_SLOTS);
    wire        go      = s_valid && s_ready;   // a step taken (s_ready holds only in S_IDLE without start)
    // ready_q's next value.  A step taken now leaves idle and raises res_due, so the next is 0; otherwise the
    // state is idle next if it is now or the resampling ends, started stays or is set by start, m_valid and
    // res_due are both low next exactly when no result is pending now (res_due low) and none is held (m_valid
    // low or taken), and the debug pipeline is empty next if its first three stages are and no read is taken.
    wire        ready_next = !go && (idle || rs_fin) && (started || (idle && start)) && !res_due &&
                          !(m_valid && !m_ready) && (dbg_pipe[2:0] == 3'b000) && !(dbg_valid && idle);
    // The slot issued in the next cycle (0 while not issuing): the sub-filters read its IndR entry a cycle
    // ahead, so that the particle memory's read has a cycle more (pf_sampling).  It is (state == S_ISSUE) ?
    // slot_p1 : 0, in a register of its own from the state's next value: a flip-flop to the K IndR memories.
    reg  [AW-1:0] a_next;
    wire        draw    = (state == S_ISSUE);           // M noise draws, then the U0 draw

    // ------------------------------------------------------------ LFSR
    wire [16*K-1:0] words, words_hi;
    // Each draw is tagged: the M noise draws 0, the U0 draw after the last slot 1.  In 3D a noise draw
    // is two of the spec's draws (2i and 2i + 1: words and words_hi), the U0 draw one.
    wire        words_valid, words_u0;
    pf_lfsr #(.K(K), .WIDE(DIMS == 3 ? 1 : 0)) u_lfsr (
        .clk(clk), .rst(rst), .load(start && state == S_IDLE), .seed(cfg_seed),
        .draw(draw), .draw_tag(slot == M_SLOTS), .words(words), .words_hi(words_hi),
        .words_valid(words_valid), .words_tag(words_u0));

    // ------------------------------------------------------------ sensor trust
    // The step's word enters as its first slot issues (z_q holds it): the distrusted sensors' word is set two edges
    // after the step is taken, long before the first particle's weight (the CORDIC alone takes 16).
    wire [NS-1:0] distrust;
    pf_trust #(.NS(NS)) u_trust (
        .clk(clk), .rst(rst), .start(start && state == S_IDLE),
        .take(state == S_ISSUE && slot == {(AW+1){1'b0}}), .z(z_q),
        .cfg_on(cfg_trust_on), .cfg_off(cfg_trust_off), .distrust(distrust));

    // ------------------------------------------------------------ sub-filters
    wire [K*16-1:0]     route_x, route_y, route_h;
    wire [K*(AW+16)-1:0] sum_x, sum_y, sum_h;
    wire [K*NS*CW-1:0]  counts;
    wire [K-1:0]        imp_done, rs_done;
    wire [K*16-1:0]     dx, dy, dh, dw;         // the debug read's words (dh: DIMS = 3)

    genvar k;
    generate
        for (k = 0; k < K; k = k + 1) begin : g_sf
            localparam PREV = (k + K - 1) % K;
            subfilter #(.M(M), .MERGE(MERGE), .DIMS(DIMS)) u_sf (
                .clk(clk), .rst(rst),
                .a_valid(issue), .a_first(first), .a_slot(slot[AW-1:0]), .a_next(a_next),
                .a_last(slot == M_SLOTS - 1'b1),
                .init(init_flag), .init_x(init_x), .init_y(init_y), .init_h(init_h),
                .scale(init_flag ? cfg_init : cfg_noise),
                .word(words[16*k +: 16]), .word_hi(words_hi[16*k +: 16]), .word_valid(words_valid),
                .word_u0(words_u0), .rs_start(rs_start),
                .ugv_x(ugv_x_q), .ugv_y(ugv_y_q), .ugv_h(ugv_h_q), .heading(heading_q), .z(z_q),
                .w0(cfg_w0), .w1(cfg_w1), .distrust(distrust), .wn(cfg_wn),
                .route_out_x(route_x[16*k +: 16]), .route_out_y(route_y[16*k +: 16]),
                .route_out_h(route_h[16*k +: 16]),
                .route_in_x(route_x[16*PREV +: 16]), .route_in_y(route_y[16*PREV +: 16]),
                .route_in_h(route_h[16*PREV +: 16]),
                .sum_x(sum_x[(AW+16)*k +: AW+16]), .sum_y(sum_y[(AW+16)*k +: AW+16]),
                .sum_h(sum_h[(AW+16)*k +: AW+16]),
                .counts(counts[NS*CW*k +: NS*CW]),
                .imp_done(imp_done[k]), .rs_done(rs_done[k]),
                .dbg_sel(idle), .dbg_addr(dbg_addr_q),     // the debug address, only while idle
                .dbg_x(dx[16*k +: 16]), .dbg_y(dy[16*k +: 16]), .dbg_h(dh[16*k +: 16]), .dbg_w(dw[16*k +: 16])
            );
        end
    endgenerate

    // ------------------------------------------------------------ mean and sector check
    wire        mean_valid, sect_valid;
    wire [15:0] mean_x, mean_y, mean_h;
    wire [NS*16-1:0] sect_counts;
    wire [SB-1:0] sect_max;
    (* keep *) wire a_done = &imp_done;         // the sub-filters run in lockstep

    pf_mean #(.K(K), .M(M), .DIMS(DIMS)) u_mean (
        .clk(clk), .rst(rst), .in_valid(a_done), .in_sum_x(sum_x), .in_sum_y(sum_y), .in_sum_h(sum_h),
        .out_valid(mean_valid), .out_x(mean_x), .out_y(mean_y), .out_h(mean_h));

    pf_sector_check #(.K(K), .CW(CW), .S(NS)) u_sector (
        .clk(clk), .rst(rst), .in_valid(a_done), .in_counts(counts),
        .out_valid(sect_valid), .out_counts(sect_counts), .out_max(sect_max));

    assign m_est_x      = mean_x;
    assign m_est_y      = mean_y;
    assign m_est_h      = mean_h;
    assign m_counts     = sect_counts;
    assign m_max_sector = sect_max;

    // ------------------------------------------------------------ controller
    always @(posedge clk) begin
        rs_start <= 1'b0;
        first    <= 1'b0;
        if (rst) begin
            state     <= S_IDLE;
            started   <= 1'b0;
            init_flag <= 1'b0;
            m_valid   <= 1'b0;
            res_due   <= 1'b0;
            have_mean <= 1'b0;
            have_sect <= 1'b0;
            m_period  <= {TW{1'b0}};
            slot      <= {(AW+1){1'b0}};
            slot_p1   <= {{AW{1'b0}}, 1'b1};
        end else begin
            if (state != S_IDLE || res_due) begin
                cycles <= cycles + 1'b1;
            end
            // the result: raised as the later of the two trees answers for this step, whatever the phase
            if (mean_valid) have_mean <= 1'b1;
            if (sect_valid) have_sect <= 1'b1;
            if (res_due && (have_mean || mean_valid) && (have_sect || sect_valid)) begin
                m_valid   <= 1'b1;
                m_latency <= cycles;
                res_due   <= 1'b0;
            end else if (m_valid && m_ready) begin
                m_valid <= 1'b0;
            end
            case (state)
                S_IDLE: begin
                    if (start) begin
                        started   <= 1'b1;
                        init_flag <= 1'b1;
                        init_x    <= start_x;
                        init_y    <= start_y;
                        init_h    <= start_h;
                        m_period  <= {TW{1'b0}};
                    end else if (go) begin
                        cycles    <= {{(TW-1){1'b0}}, 1'b1};
                        res_due   <= 1'b1;
                        have_mean <= 1'b0;
                        have_sect <= 1'b0;
                        state     <= S_ISSUE;
                    end
                end
                S_ISSUE: begin
                    // slot runs 0..M_SLOTS and is 0 again for the next step (not set by the step's
                    // handshake, whose logic would then reach the K sub-filters it drives: timing)
                    first <= (slot == {(AW+1){1'b0}});
                    if (slot == M_SLOTS) begin
                        slot    <= {(AW+1){1'b0}};
                        slot_p1 <= {{AW{1'b0}}, 1'b1};
                        state   <= S_WAIT_A;
                    end else begin
                        slot    <= slot + 1'b1;
                        slot_p1 <= slot_p1 + 1'b1;
                    end
                end
                S_WAIT_A: begin
                    if (a_done) begin
                        rs_start  <= 1'b1;
                        init_flag <= 1'b0;          // sampling is over; the next step moves the particles
                        state     <= S_RESAMP;
                    end
                end
                default: begin                       // S_RESAMP
                    if (rs_fin) begin
                        m_period <= cycles + 1'b1;   // the next step can be taken at the following edge
                        state    <= S_IDLE;
                    end
                end
            endcase
        end
    end

    // a_next's register: slot_p1 of the next cycle while the bank issues in it, else 0.  slot_p1 is 1 outside
    // S_ISSUE, so the first slot's successor is 1; the last slot's (M_SLOTS, truncated to AW bits) is read by no one.
    always @(posedge clk) begin
        if (rst) begin
            a_next <= {AW{1'b0}};
        end else if (state == S_ISSUE && slot != M_SLOTS) begin
            a_next <= slot_p1[AW-1:0] + 1'b1;
        end else begin
            a_next <= {{(AW-1){1'b0}}, go};
        end
    end

    // The step's measurement follows the step input while idle, so it holds the one taken when the bank
    // leaves idle (s_* hold while s_valid waits): its enable is the state, not the handshake, whose logic
    // would then reach every register it loads across the chip (timing).  Read only while a step runs.
    always @(posedge clk) begin
        if (idle) begin
            z_q       <= s_z;
            ugv_x_q   <= s_x;
            ugv_y_q   <= s_y;
            ugv_h_q   <= s_h;
            heading_q <= s_heading;
        end
    end

    // ------------------------------------------------------------ debug read
    pf_dbg_read #(.K(K), .M(M), .DIMS(DIMS)) u_dbg (
        .clk(clk), .rst(rst), .take(dbg_valid && dbg_ready), .k(dbg_k), .addr(dbg_addr), .addr_q(dbg_addr_q),
        .dx(dx), .dy(dy), .dh(dh), .dw(dw), .pend(dbg_pipe), .rvalid(dbg_rvalid), .x(dbg_x), .y(dbg_y),
        .h(dbg_h), .w(dbg_w));
    always @(posedge clk) ready_q <= !rst && ready_next;

`ifdef FORMAL
    // ------------------------------------------------------------------ formal property
    // Checked by tb/formal/formal_pf_bank.v (make formal), whatever the inputs and the sub-filters do:
    // ready_q is the expression it stands for, so s_ready is cycle for cycle the same as without the
    // register.  (It is its own induction invariant: it holds after any run.)
    reg fv_init = 1'b1;
    always @(posedge clk) fv_init <= 1'b0;
    always @* if (!fv_init) assert(ready_q == (idle && started && !m_valid && !res_due && (dbg_pipe == 4'b0000)));
`endif

endmodule

`resetall
