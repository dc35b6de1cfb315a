// Command handler (docs/protocol.md): executes one request frame at a time
// against the filter bank and produces the response body for pf_frame_tx.
// It owns the run-time settings, the exactly-once cache of the last WINDOW
// steps (step number, request, response), the step counter that orders them,
// and the link statistics.  A good RESET frame is taken even while the bank is
// busy: it aborts the iteration (docs/protocol.md, version 2).  With DIMS = 3
// (the 3D bank, docs/spec.md section 17) START, STEP and READ carry the third
// coordinate and STEP the 16-bit sensor word and 16 counts (protocol version 4).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_cmd #(
    parameter N            = 256,
    parameter K            = 8,
    parameter MERGE        = 1,             // the bank's merge steps a cycle, reported by IDENTIFY
    parameter WINDOW       = 4,
    parameter CLOCK_HZ     = 100000000,
    parameter CLKS_PER_BIT = 868,
    parameter BUILD_ID     = 0,
    parameter MAXP         = 16,
    parameter DIMS         = 2              // the bank's dimensions, reported by IDENTIFY
) (
    input  wire              clk,
    input  wire              rst,
    // frames from pf_frame_rx
    input  wire              rq_valid,
    output wire              rq_ready,
    input  wire [1:0]        rq_kind,
    input  wire [7:0]        rq_type,
    input  wire [7:0]        rq_seq,
    input  wire [7:0]        rq_len,
    input  wire [7:0]        rq_nbytes,
    input  wire [8*MAXP-1:0] rq_payload,
    input  wire              overrun,        // a received byte was lost (FIFO full)
    // response body to pf_frame_tx
    output wire              t_valid,
    input  wire              t_ready,
    output reg  [7:0]        t_data,
    output wire              t_last,
    // the filter bank
    output wire              bank_rst,
    output reg  [15:0]       cfg_w0,
    output reg  [15:0]       cfg_w1,
    output reg  [15:0]       cfg_noise,
    output reg  [15:0]       cfg_init,
    output reg  [31:0]       cfg_seed,
    output wire              b_start,        // valid/ready with b_start_ready: START's settings for the bank
    input  wire              b_start_ready,
    output wire [15:0]       b_start_x,
    output wire [15:0]       b_start_y,
    output wire [15:0]       b_start_h,      // DIMS = 3 (0 otherwise)
    output wire              b_s_valid,
    input  wire              b_s_ready,
    output wire [8*(DIMS-1)-1:0] b_s_z,      // the sensor word: 8 bits, 16 in 3D
    output wire [15:0]       b_s_x,
    output wire [15:0]       b_s_y,
    output wire [15:0]       b_s_h,          // DIMS = 3 (0 otherwise)
    output wire [11:0]       b_s_heading,
    input  wire              b_m_valid,
    output wire              b_m_ready,
    input  wire [15:0]       b_m_est_x,
    input  wire [15:0]       b_m_est_y,
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [15:0]       b_m_est_h,      // DIMS = 3 only
    /* verilator lint_on UNUSEDSIGNAL */
    input  wire [((DIMS == 3) ? 4 : 3)-1:0] b_m_max_sector,
    input  wire [8*(DIMS-1)*16-1:0]         b_m_counts,
    input  wire [15:0]       b_m_latency,
    input  wire [15:0]       b_m_period,
    output wire              dbg_valid,      // valid/ready: read sub-filter dbg_k at dbg_addr
    input  wire              dbg_ready,
    output reg  [((K > 1) ? $clog2(K) : 1)-1:0] dbg_k,
    output reg  [$clog2(N / K)-1:0]             dbg_addr,
    input  wire              dbg_rvalid,     // the answer: dbg_x, dbg_y (dbg_h), dbg_w
    input  wire [15:0]       dbg_x,
    input  wire [15:0]       dbg_y,
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [15:0]       dbg_h,          // DIMS = 3 only
    /* verilator lint_on UNUSEDSIGNAL */
    input  wire [15:0]       dbg_w,
    // status for LEDs
    output reg               started,
    output reg  [2:0]        last_max_sector  // in 3D its azimuth part (the max sector mod 8)
);

    generate
        if (WINDOW < 4 || WINDOW > 16) begin : g_bad_w
            pf_cmd_parameter_error_WINDOW_must_be_4_to_16 u_err ();
        end
        if (DIMS != 2 && DIMS != 3) begin : g_bad_dims
            pf_cmd_parameter_error_DIMS_must_be_2_or_3 u_err ();
        end
    endgenerate

    // ----------------------------------------------------------- constants
    localparam M  = N / K;
    localparam AW = $clog2(M);
    localparam KW = (K > 1) ? $clog2(K) : 1;
`include "pf_protocol.vh"
    localparam D3  = (DIMS == 3);
    localparam NS  = 8 * (DIMS - 1);        // sensors, sectors
    localparam [7:0] L_START = D3 ? L_START_3D : L_START_2D;      // request payloads
    localparam [7:0] L_STEP  = D3 ? L_STEP_3D : L_STEP_2D;
    localparam [7:0] L_STEP_RSP = D3 ? L_STEP_RSP_3D : L_STEP_RSP_2D;  // STEP's response payload
    localparam SNW = 32;                    // step number width: the u32 that starts STEP and its answer
    localparam RQW = 8 * (L_STEP - 4);      // a STEP's request after its number: z, X, Y (, Z), heading
    localparam RSW = 8 * (L_STEP_RSP - 4);  // a STEP's response after its number
    localparam PB  = 2 * DIMS + 2;          // READ bytes per particle: X, Y (, Z), weight
    localparam [31:0] RDH32 = {24'd0, L_READ_RSP_HEAD};
    localparam [31:0] RDM32 = {24'd0, READ_MAX};
    localparam PLW = 8 * (RDH32 + PB * RDM32);  // longest response payload: a full READ
    localparam SO  = L_START - 4;           // START: the byte of the first step number (its last four)
    localparam HO  = L_STEP - 2;            // STEP: the byte of the heading (its last two)
    localparam [7:0] MAXBODY = FRAME_OVERHEAD + MAXP;
    localparam [31:0] N32   = N;
    localparam [31:0] K32   = K;
    localparam [31:0] W32   = WINDOW;
    localparam [31:0] CLK32 = CLOCK_HZ;
    localparam [31:0] CPB32 = CLKS_PER_BIT;
    localparam [31:0] BID32 = BUILD_ID;
    localparam [31:0] M32   = M;
    localparam [31:0] MG32  = MERGE;
    localparam [31:0] DIM32 = DIMS;
    localparam [7:0]  DIMS8 = DIM32[7:0];
    // IDENTIFY payload, 22 bytes (protocol.Identity)
    wire [15:0]  id_n   = N32[15:0];
    wire [7:0]   id_k   = K32[7:0];
    wire [7:0]   id_w   = W32[7:0];
    wire [31:0]  id_clk = CLK32;
    wire [15:0]  id_cpb = CPB32[15:0];
    wire [31:0]  id_bid = BID32;
    wire [7:0]   id_mg  = MG32[7:0];
    wire [8*L_IDENTIFY_RSP-1:0] IDENT = {PROTOCOL_VERSION, SPEC_VERSION, id_n, id_k, ID_POS_W, ID_POS_FRAC,
                                         ID_ANGLE_W, ID_WEIGHT_W, id_w, id_mg, id_clk, id_cpb, id_bid, DIMS8};
    wire [9:0]   m10    = M32[9:0];
    wire [8:0]   k9     = K32[8:0];

    localparam [3:0] S_IDLE = 4'd0, S_DECIDE = 4'd1, S_STEP_RUN = 4'd2, S_STEP_WAIT = 4'd3,
                     S_READ = 4'd4, S_READ_DONE = 4'd5, S_SEND = 4'd6, S_CHECK = 4'd7, S_START = 4'd8;

    reg  [3:0]        st;
    reg  [1:0]        kind;
    reg  [7:0]        typ, seq, len, nbytes;
    reg  [8*MAXP-1:0] pl;

    function [7:0] pbyte;                   // request payload byte i
        input [8*MAXP-1:0] p;
        input integer      i;
        begin
            pbyte = p[8*i +: 8];
        end
    endfunction

    // ----------------------------------------------------------- response
    reg  [7:0]     r_type, r_seq, r_len;
    reg  [PLW-1:0] r_pl;                    // payload, first byte in the top 8 bits
    reg  [7:0]     j;                       // body byte being sent
    // What j says, kept in flip-flops beside it (timing: no compare on j before the payload's enables):
    reg            j0_q;                    // j == 0
    reg            body_q;                  // j >= 3: a payload byte
    reg  [7:0]     left;                    // body bytes after byte j
    reg            last_q;                  // left == 0: byte j is the last

    // ----------------------------------------------------------- state
    reg                first_step, stepped;
    reg  [SNW-1:0]     next_num;            // the number the next new step must carry
    reg  [SNW*WINDOW-1:0] c_num;
    reg  [RQW*WINDOW-1:0] c_req;
    reg  [WINDOW-1:0]  c_val;
    reg  [RSW*WINDOW-1:0] c_pay;
    localparam WPW = (WINDOW > 1) ? $clog2(WINDOW) : 1;
    localparam [WPW-1:0] WLAST = W32[WPW-1:0] - 1'b1;
    reg  [WPW-1:0]     c_wp;
    reg  [31:0]        n_good, n_crc, n_framing, n_overrun, n_nack, n_steps, n_replay;
    reg                soft_rst;
    reg  [3:0]         rd_i;
    reg                rd_pend;             // a debug read taken, its answer not yet back
    reg  [64*PB-1:0]   rd_acc;

    // A good RESET waiting while the bank is busy aborts the iteration.
    wire busy     = (st == S_STEP_RUN) || (st == S_STEP_WAIT);
    // The frame offered is a good RESET: its fields' compares registered, a cycle after the frame is first
    // offered (pf_frame_rx holds a frame until it is taken), so that the abort's enables start at a
    // flip-flop (timing).  Cleared as a frame is taken: the next frame's fields are compared anew.
    reg  rq_reset_q;
    always @(posedge clk) begin
        rq_reset_q <= !rst && rq_valid && !rq_ready && (rq_kind == K_GOOD) && (rq_type == T_RESET) && (rq_len == L_RESET)
                     && (rq_nbytes == FRAME_OVERHEAD);
    end
    wire rq_reset  = rq_valid && rq_reset_q;
    assign bank_rst = rst | soft_rst;
    // Nothing is taken in the cycle a RESET's abort clears the state: a second RESET arriving then
    // waits for the first one's answer and gets its own (found by the formal harness's induction).
    assign rq_ready  = !soft_rst && ((st == S_IDLE) || (busy && rq_reset));

    // The STEP being decided: its number and its request.
    wire [SNW-1:0] s_num = {pbyte(pl, 0), pbyte(pl, 1), pbyte(pl, 2), pbyte(pl, 3)};
    wire [RQW-1:0] s_req = pl[8*4 +: RQW];

    // Cache lookup by step number: the entry that holds it (one-hot; the last in entry order should two
    // hold it), whether its request is this one.  Each entry's compares are made as the frame is taken,
    // from the frame decoder's registers (the cache does not change between S_IDLE and S_DECIDE), and
    // registered; S_CHECK combines their bits and registers the result, and the payload is chosen by the
    // registered one-hot when the response is loaded (timing).
    wire [SNW-1:0]   rq_num = {pbyte(rq_payload, 0), pbyte(rq_payload, 1), pbyte(rq_payload, 2), pbyte(rq_payload, 3)};
    wire [RQW-1:0]   rq_req = rq_payload[8*4 +: RQW];
    reg [WINDOW-1:0] m_num, m_req;          // entry c holds the frame's step number, its request
    integer          mc;
    always @(posedge clk) begin
        if (st == S_IDLE) begin
            for (mc = 0; mc < WINDOW; mc = mc + 1) begin
                m_num[mc] <= c_val[mc] && (c_num[SNW*mc +: SNW] == rq_num);
                m_req[mc] <= (c_req[RQW*mc +: RQW] == rq_req);
            end
        end
    end
    reg              hit, hit_same;
    reg [WINDOW-1:0] hit_sel;
    integer          c;
    integer          e;                     // the cache entry written (sequential block)
    always @* begin
        hit      = 1'b0;
        hit_same = 1'b0;
        hit_sel  = {WINDOW{1'b0}};
        for (c = 0; c < WINDOW; c = c + 1) begin
            if (m_num[c]) begin
                hit      = 1'b1;
                hit_same = m_req[c];
                hit_sel  = {WINDOW{1'b0}};
                hit_sel[c] = 1'b1;
            end
        end
    end

    wire [SNW-1:0] ahead  = s_num - next_num;
    wire        known   = (typ >= T_IDENTIFY) && (typ <= T_RESET);
    reg  [7:0]  need_len;
    always @* begin
        case (typ)
            T_CONFIGURE: need_len = L_CONFIGURE;
            T_START:     need_len = L_START;
            T_STEP:      need_len = L_STEP;
            T_READ:      need_len = L_READ;
            default:     need_len = L_IDENTIFY;     // IDENTIFY, STATS, RESET: no payload
        endcase
    end
    wire [7:0]  rd_k     = pbyte(pl, 0);
    wire [7:0]  rd_addr  = pbyte(pl, 1);
    wire [7:0]  rd_count = pbyte(pl, 2);
    wire        rd_bad   = ({1'b0, rd_k} >= k9) || (rd_count == 8'd0) || (rd_count > READ_MAX) ||
                           ({2'b00, rd_addr} + {2'b00, rd_count} > m10);

    // The request's checks, registered in S_CHECK for S_DECIDE: the compares, the cache lookup and the
    // sequence window settle in a cycle of their own, and S_DECIDE acts on flip-flops (timing: the
    // decision drives the enables of the whole response register).
    reg         len_bad_q, known_q, len_ok_q, hit_q, same_q, run_q, ahead_q, rd_bad_q, cfg_bad_q;
    reg         req_bad_q;                  // any of the three length and type checks: a NACK
    // The request's type decoded (one-hot; none set for an unknown type): S_DECIDE branches on flip-flops,
    // not on compares of the type byte (timing: the decision drives r_src and the response's header).
    reg         ident_q, cfg_q, start_q, step_q, read_q, stats_q;
    reg [7:0]   rd_len_q;                   // a READ's response payload: its head and PB per particle
    reg [WINDOW-1:0] pay_sel;               // the cache entry a STEP's answer sends: the hit, or the new one
    always @(posedge clk) begin
        if (st == S_CHECK) begin
            len_bad_q <= (nbytes > MAXBODY) || (len != nbytes - FRAME_OVERHEAD);
            known_q   <= known;
            len_ok_q  <= (len == need_len);
            req_bad_q <= (nbytes > MAXBODY) || (len != nbytes - FRAME_OVERHEAD) || !known || (len != need_len);
            ident_q   <= (typ == T_IDENTIFY);
            cfg_q     <= (typ == T_CONFIGURE);
            start_q   <= (typ == T_START);
            step_q    <= (typ == T_STEP);
            read_q    <= (typ == T_READ);
            stats_q   <= (typ == T_STATS);
            hit_q     <= hit;
            same_q    <= hit_same;
            run_q     <= (ahead == {SNW{1'b0}});
            ahead_q   <= !ahead[SNW-1];
            rd_bad_q  <= rd_bad;
            // the head + PB * count in shifts, PB = 4 + 2^(DIMS - 1) (yosys maps a `*` by a constant to a DSP)
            rd_len_q  <= L_READ_RSP_HEAD + (rd_count << 2) + (rd_count << (DIMS - 1));
            // docs/spec.md section 7: 1 <= W0 <= W1
            cfg_bad_q <= ({pbyte(pl, 0), pbyte(pl, 1)} == 16'd0) ||
                         ({pbyte(pl, 0), pbyte(pl, 1)} > {pbyte(pl, 2), pbyte(pl, 3)});
        end
    end

    // Bank handshakes
    // START waits in S_START until the bank takes it (it takes a start only while idle)
    assign b_start     = (st == S_START);
    assign b_start_x   = {pbyte(pl, 0), pbyte(pl, 1)};
    assign b_start_y   = {pbyte(pl, 2), pbyte(pl, 3)};
    // Not while a RESET's abort is under way: no handshake with a bank in reset (the formal harness)
    assign b_s_valid   = (st == S_STEP_RUN) && !soft_rst;
    assign b_s_heading = {pl[8*HO +: 4], pl[8*(HO+1) +: 8]};  // the low 12 bits of the big-endian u16
    assign b_m_ready   = (st == S_STEP_WAIT) && !soft_rst;
    assign dbg_valid   = (st == S_READ) && !rd_pend;

    // The counts in the response's order, sector 0 first (the bank has sector j at 16j).
    reg [NS*16-1:0] counts_be;
    integer cj;
    always @* begin
        for (cj = 0; cj < NS; cj = cj + 1) begin
            counts_be[16*(NS-1-cj) +: 16] = b_m_counts[16*cj +: 16];
        end
    end

    // The step response payload from the bank's result (26 bytes after the step number; 44 in 3D), and
    // one particle of a READ.
    wire [RSW-1:0] step_pay;
    wire [8*PB-1:0] rd_word;
    generate
        if (D3) begin : g_pay3
            assign b_start_h = {pbyte(pl, 4), pbyte(pl, 5)};
            assign b_s_z     = {pbyte(pl, 4), pbyte(pl, 5)};
            assign b_s_x     = {pbyte(pl, 6), pbyte(pl, 7)};
            assign b_s_y     = {pbyte(pl, 8), pbyte(pl, 9)};
            assign b_s_h     = {pbyte(pl, 10), pbyte(pl, 11)};
            assign step_pay  = {b_m_est_x, b_m_est_y, b_m_est_h, 4'd0, b_m_max_sector, counts_be,
                                b_m_latency, b_m_period, 7'd0, first_step};
            assign rd_word   = {dbg_x, dbg_y, dbg_h, dbg_w};
        end else begin : g_pay2
            assign b_start_h = 16'd0;
            assign b_s_z     = pbyte(pl, 4);
            assign b_s_x     = {pbyte(pl, 5), pbyte(pl, 6)};
            assign b_s_y     = {pbyte(pl, 7), pbyte(pl, 8)};
            assign b_s_h     = 16'd0;
            assign step_pay  = {b_m_est_x, b_m_est_y, 5'd0, b_m_max_sector, counts_be,
                                b_m_latency, b_m_period, 7'd0, first_step};
            assign rd_word   = {dbg_x, dbg_y, dbg_w};
        end
    endgenerate

    // Body byte j: type, seq, len, then the payload from the top of r_pl.
    assign t_valid = (st == S_SEND);
    assign t_last  = last_q;
    always @* begin
        if (body_q) begin
            t_data = r_pl[PLW-1 -: 8];
        end else begin
            case (j[1:0])
                2'd0:    t_data = r_type;
                2'd1:    t_data = r_seq;
                default: t_data = r_len;
            endcase
        end
    end

    // A response: its header, and where its payload comes from (r_src).  The payload register r_pl is
    // loaded from there in S_SEND's first cycle, while the header goes out (timing: one load enable, not one
    // per decision).  Its sources hold still until then: the request, the cache (a STEP's answer is its new
    // entry), the READ's particles, the counters.
    localparam [2:0] SRC_ZERO = 3'd0, SRC_IDENT = 3'd1, SRC_NACK = 3'd2, SRC_CACHE = 3'd3, SRC_STATS = 3'd4,
                     SRC_READ = 3'd5;
    reg  [2:0]     r_src;
    reg  [7:0]     r_code;                  // a NACK's error code
    task respond;
        input [7:0] rtype;
        input [7:0] rlen;
        input [2:0] src;
        begin
            r_type <= rtype;
            r_seq  <= seq;
            r_len  <= rlen;
            r_src  <= src;
            j      <= 8'd0;
            j0_q   <= 1'b1;
            body_q <= 1'b0;
            left   <= rlen + HEAD_BYTES - 8'd1;   // bytes after the first: the head's others, payload
            last_q <= 1'b0;
            st     <= S_SEND;
        end
    endtask

    task nack;
        /* verilator lint_off UNUSEDSIGNAL */
        input [7:0] code;                        // documents the decision; r_code takes nack_code
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            respond(T_NACK, L_NACK_RSP, SRC_NACK);   // (code: nack_code gives r_code the same, below)
            n_nack <= n_nack + 1'b1;
        end
    endtask

    // The code of the NACK that S_DECIDE sends, if it sends one, flat: the same choices as its decisions
    // below (test_pf_cmd checks every code), taken into r_code in every S_DECIDE (it is read only for a NACK),
    // so that r_code's enable is the state alone, not the end of S_DECIDE's decisions (timing).
    reg [7:0] nack_code;
    always @* begin
        if (kind == K_OVERFLOW) begin
            nack_code = E_RX_OVERFLOW;
        end else if (kind == K_CRC) begin
            nack_code = E_BAD_CRC;
        end else if (len_bad_q || (known_q && !len_ok_q)) begin
            nack_code = E_BAD_LENGTH;
        end else if (!known_q) begin
            nack_code = E_UNKNOWN_TYPE;
        end else if ((step_q && !started) || (read_q && !stepped)) begin
            nack_code = E_NOT_STARTED;
        end else if (step_q) begin
            nack_code = hit_q ? E_STEP_MISMATCH : ahead_q ? E_OUT_OF_ORDER : E_STALE_STEP;
        end else begin
            nack_code = E_BAD_ARGUMENT;                // CONFIGURE's and READ's arguments
        end
    end
    always @(posedge clk) begin
        if (st == S_DECIDE) begin
            r_code <= nack_code;
        end
    end

    // The cache entry a STEP's answer sends (one-hot): the hit found in S_CHECK, or the entry its result
    // is written to.
    // (Loop variables of their own: one driven from two processes is two drivers.)
    wire    step_done = (st == S_STEP_WAIT) && b_m_valid && !rq_reset && !soft_rst;
    integer ps, sp;
    always @(posedge clk) begin
        if (st == S_CHECK) begin
            pay_sel <= hit_sel;
        end else if (step_done) begin
            for (ps = 0; ps < WINDOW; ps = ps + 1) begin
                pay_sel[ps] <= (c_wp == ps[WPW-1:0]);
            end
        end
    end
    reg [RSW-1:0] sel_pay;
    always @* begin
        sel_pay = {RSW{1'b0}};
        for (sp = 0; sp < WINDOW; sp = sp + 1) begin
            sel_pay = sel_pay | (c_pay[RSW*sp +: RSW] & {RSW{pay_sel[sp]}});
        end
    end

    // The payload register: loaded in S_SEND's first cycle, shifted as its bytes go out.
    always @(posedge clk) begin
        if (st == S_SEND && j0_q) begin
            case (r_src)
                SRC_IDENT: r_pl <= {IDENT, {(PLW-176){1'b0}}};
                SRC_NACK:  r_pl <= {r_code, typ, {(PLW-16){1'b0}}};
                SRC_CACHE: r_pl <= {s_num, sel_pay, {(PLW-SNW-RSW){1'b0}}};
                SRC_STATS: r_pl <= {n_good, n_crc, n_framing, n_overrun, n_nack, n_steps, n_replay,
                                    {(PLW-8*L_STATS_RSP){1'b0}}};
                SRC_READ:  r_pl <= {rd_k, rd_addr, rd_count, rd_acc};
                default:   r_pl <= {PLW{1'b0}};
            endcase
        end else if (st == S_SEND && t_ready && body_q) begin
            r_pl <= {r_pl[PLW-9:0], 8'h00};
        end
    end

    // The READ's particles: one at a time through the bank's debug handshake (the bank takes it once its
    // resampling is done).  They shift in from the bottom, eight in all (zeros past the count), so that the
    // first read ends at the top, where the response sends it first; eight shifts fill it, so it needs no
    // clearing.
    always @(posedge clk) begin
        if (st == S_READ && rd_pend && dbg_rvalid && !soft_rst) begin
            rd_acc <= {rd_acc[56*PB-1:0], ({4'd0, rd_i} < rd_count) ? rd_word : {(8*PB){1'b0}}};
        end
    end

    always @(posedge clk) begin
        soft_rst <= 1'b0;
        if (rst || soft_rst) begin
            st         <= S_IDLE;
            cfg_w0     <= 16'd0;
            cfg_w1     <= 16'd0;
            cfg_noise  <= 16'd0;
            cfg_init   <= 16'd0;
            cfg_seed   <= 32'd0;
            started    <= 1'b0;
            stepped    <= 1'b0;
            first_step <= 1'b0;
            next_num   <= {SNW{1'b0}};
            c_val      <= {WINDOW{1'b0}};
            c_wp       <= {WPW{1'b0}};
            n_good     <= 32'd0;
            n_crc      <= 32'd0;
            n_framing  <= 32'd0;
            n_overrun  <= 32'd0;
            n_nack     <= 32'd0;
            n_steps    <= 32'd0;
            n_replay   <= 32'd0;
            last_max_sector <= 3'd0;
            if (soft_rst && !rst) begin
                // the RESET acknowledgement, sent after the state is cleared (a hard reset answers
                // nothing, whatever soft_rst powered up as: found by the formal harness)
                st <= S_SEND;
            end
        end else begin
            if (overrun) begin
                n_overrun <= n_overrun + 1'b1;
            end
            case (st)
                S_IDLE: begin
                    if (rq_valid) begin
                        kind   <= rq_kind;
                        typ    <= rq_type;
                        seq    <= rq_seq;
                        len    <= rq_len;
                        nbytes <= rq_nbytes;
                        pl     <= rq_payload;
                        st     <= S_CHECK;
                    end
                end
                S_CHECK: st <= S_DECIDE;
                S_DECIDE: begin
                    case (kind)
                        K_FRAMING: begin
                            n_framing <= n_framing + 1'b1;
                            st        <= S_IDLE;
                        end
                        K_OVERFLOW: nack(E_RX_OVERFLOW);
                        K_CRC: begin
                            n_crc <= n_crc + 1'b1;
                            nack(E_BAD_CRC);
                        end
                        default: begin
                            n_good <= n_good + 1'b1;
                            if (req_bad_q) begin
                                nack(len_bad_q || known_q ? E_BAD_LENGTH : E_UNKNOWN_TYPE);
                            end else begin
                                // one of the seven types (req_bad_q holds for any other)
                                if (ident_q) begin
                                    respond(T_IDENTIFY | T_RESPONSE, L_IDENTIFY_RSP, SRC_IDENT);
                                end else if (cfg_q) begin
                                    if (cfg_bad_q) begin
                                        nack(E_BAD_ARGUMENT);
                                    end else begin
                                        cfg_w0    <= {pbyte(pl, 0), pbyte(pl, 1)};
                                        cfg_w1    <= {pbyte(pl, 2), pbyte(pl, 3)};
                                        cfg_noise <= {pbyte(pl, 4), pbyte(pl, 5)};
                                        cfg_init  <= {pbyte(pl, 6), pbyte(pl, 7)};
                                        cfg_seed  <= {pbyte(pl, 8), pbyte(pl, 9), pbyte(pl, 10), pbyte(pl, 11)};
                                        respond(T_CONFIGURE | T_RESPONSE, 8'd0, SRC_ZERO);
                                    end
                                end else if (start_q) begin
                                    st <= S_START;              // handed to the bank there
                                end else if (step_q) begin
                                    if (!started) begin
                                        nack(E_NOT_STARTED);
                                    end else if (run_q) begin
                                        st <= S_STEP_RUN;
                                    end else if (hit_q && same_q) begin
                                        n_replay <= n_replay + 1'b1;
                                        respond(T_STEP | T_RESPONSE, L_STEP_RSP, SRC_CACHE);
                                    end else if (hit_q) begin
                                        nack(E_STEP_MISMATCH);
                                    end else if (ahead_q) begin
                                        nack(E_OUT_OF_ORDER);
                                    end else begin
                                        nack(E_STALE_STEP);
                                    end
                                end else if (read_q) begin
                                    if (!stepped) begin
                                        nack(E_NOT_STARTED);
                                    end else if (rd_bad_q) begin
                                        nack(E_BAD_ARGUMENT);
                                    end else begin
                                        rd_i     <= 4'd0;
                                        rd_pend  <= 1'b0;
                                        dbg_k    <= rd_k[KW-1:0];
                                        dbg_addr <= rd_addr[AW-1:0];
                                        st       <= S_READ;
                                    end
                                end else if (stats_q) begin
                                    respond(T_STATS | T_RESPONSE, L_STATS_RSP, SRC_STATS);   // n_good counts it
                                end else begin                  // T_RESET
                                    r_type   <= T_RESET | T_RESPONSE;
                                    r_seq    <= seq;
                                    r_len    <= 8'd0;
                                    r_src    <= SRC_ZERO;
                                    j        <= 8'd0;
                                    j0_q     <= 1'b1;
                                    body_q   <= 1'b0;
                                    left     <= HEAD_BYTES - 8'd1;
                                    last_q   <= 1'b0;
                                    soft_rst <= 1'b1;
                                end
                            end
                        end
                    endcase
                end
                S_STEP_RUN, S_STEP_WAIT: begin
                    if (rq_reset) begin
                        // RESET while the bank is busy: abort the iteration, then acknowledge
                        r_type   <= T_RESET | T_RESPONSE;
                        r_seq    <= rq_seq;
                        r_len    <= 8'd0;
                        r_src    <= SRC_ZERO;
                        j        <= 8'd0;
                        j0_q     <= 1'b1;
                        body_q   <= 1'b0;
                        left     <= HEAD_BYTES - 8'd1;
                        last_q   <= 1'b0;
                        soft_rst <= 1'b1;
                    end else if (st == S_STEP_RUN) begin
                        if (b_s_ready) begin
                            st <= S_STEP_WAIT;
                        end
                    end else if (b_m_valid) begin
                        for (e = 0; e < WINDOW; e = e + 1) begin   // a decoder, not a shifter over the cache
                            if (c_wp == e[WPW-1:0]) begin
                                c_num[SNW*e +: SNW] <= s_num;
                                c_req[RQW*e +: RQW] <= s_req;
                                c_pay[RSW*e +: RSW] <= step_pay;
                                c_val[e]            <= 1'b1;
                            end
                        end
                        c_wp                 <= (c_wp == WLAST) ? {WPW{1'b0}} : c_wp + 1'b1;
                        next_num             <= s_num + 1'b1;
                        n_steps              <= n_steps + 1'b1;
                        stepped              <= 1'b1;
                        first_step           <= 1'b0;
                        last_max_sector      <= b_m_max_sector[2:0];
                        respond(T_STEP | T_RESPONSE, L_STEP_RSP, SRC_CACHE);   // the entry just written
                    end
                end
                S_READ: begin
                    if (!rd_pend) begin
                        rd_pend <= dbg_ready;                // dbg_valid is high: taken in this cycle
                    end else if (dbg_rvalid) begin               // rd_acc takes the particle (above)
                        rd_pend  <= 1'b0;
                        rd_i     <= rd_i + 1'b1;
                        dbg_addr <= dbg_addr + 1'b1;
                        if (rd_i == 4'd7) begin
                            st <= S_READ_DONE;
                        end
                    end
                end
                S_START: begin
                    if (b_start_ready) begin                 // the bank takes the start in this cycle
                        started    <= 1'b1;
                        stepped    <= 1'b0;
                        first_step <= 1'b1;
                        next_num   <= {pbyte(pl, SO), pbyte(pl, SO+1), pbyte(pl, SO+2), pbyte(pl, SO+3)};
                        c_val      <= {WINDOW{1'b0}};
                        respond(T_START | T_RESPONSE, 8'd0, SRC_ZERO);
                    end
                end
                S_READ_DONE: begin
                    respond(T_READ | T_RESPONSE, rd_len_q, SRC_READ);
                end
                default: begin                               // S_SEND
                    if (t_ready) begin                       // r_pl shifts (above)
                        j      <= j + 1'b1;
                        j0_q   <= 1'b0;
                        body_q <= (j >= HEAD_BYTES - 8'd1);
                        left   <= left - 1'b1;
                        last_q <= (left == 8'd1);
                        if (t_last) begin
                            st <= S_IDLE;
                        end
                    end
                end
            endcase
        end
    end

`ifdef FORMAL
    // ------------------------------------------------------------------ formal properties
    // Checked by tb/formal/formal_pf_cmd.v (make formal), which drives the ports with any frames, bank
    // answers and sink stalls.  A shadow of the protocol kept from this block's ports alone says what must
    // hold: the bank is only ever started for the run's next step number (so a STEP whose request is cached
    // or stale, or one ahead, never runs); every frame taken gets exactly one answer, but a framing error
    // (none), and a STEP aborted by a RESET before its answer began (the RESET's answer only); no answer
    // nobody asked for.  The invariants after them tie the shadow to the state above, so that the proof
    // closes by induction for any run length, not only within the bounded depth.
    wire        fv_take  = rq_valid && rq_ready;
    wire        fv_good  = (rq_kind == K_GOOD) && (rq_nbytes == rq_len + FRAME_OVERHEAD) && (rq_nbytes <= MAXBODY);
    wire        fv_start = fv_take && fv_good && (rq_type == T_START) && (rq_len == L_START);
    wire        fv_reset = fv_take && fv_good && (rq_type == T_RESET) && (rq_len == L_RESET);
    wire        fv_isstep = fv_good && (rq_type == T_STEP) && (rq_len == L_STEP);
    wire [31:0] fv_num   = {rq_payload[7:0], rq_payload[15:8], rq_payload[23:16], rq_payload[31:24]};
    wire [31:0] fv_first = {rq_payload[8*SO +: 8], rq_payload[8*(SO+1) +: 8], rq_payload[8*(SO+2) +: 8],
                            rq_payload[8*(SO+3) +: 8]};
    wire        fv_done  = t_valid && t_ready && t_last;
    reg         fv_run;                  // a START was taken since the last RESET
    reg  [31:0] fv_next;                 // the run's next step number, counted from the bank's answers
    reg  [31:0] fv_cur;                  // the step number of the frame taken last
    reg         fv_step;                 // the frame taken last is a STEP
    reg         fv_began;                // an answer's first byte has gone out, not yet its last
    reg  [1:0]  fv_owed;                 // answers due for frames taken
    reg         fv_start_held;           // a START offered to the bank last cycle was not taken
    always @(posedge clk) begin
        if (rst) begin
            fv_run   <= 1'b0;
            fv_owed  <= 2'd0;
            fv_began <= 1'b0;
            fv_step  <= 1'b0;
            fv_start_held <= 1'b0;
        end else begin
            if (fv_take) begin
                fv_cur  <= fv_num;
                fv_step <= fv_isstep;
            end
            if (fv_start) begin
                fv_run  <= 1'b1;
                fv_next <= fv_first;
            end
            if (fv_reset) fv_run <= 1'b0;
            if (b_m_valid && b_m_ready) fv_next <= fv_next + 1'b1;
            if (t_valid && t_ready) fv_began <= !t_last;
            fv_start_held <= b_start && !b_start_ready;
            fv_owed <= fv_owed + ((fv_take && rq_kind != K_FRAMING && !(fv_reset && fv_owed != 2'd0)) ? 2'd1 : 2'd0)
                               - (fv_done ? 2'd1 : 2'd0);
        end
    end
    wire fv_chk     = (st == S_CHECK) || (st == S_DECIDE);
    wire fv_p_start = (fv_chk || st == S_START) && (kind == K_GOOD) && (typ == T_START) && (len == L_START) && (nbytes == L_START + FRAME_OVERHEAD);
    wire fv_p_reset = fv_chk && (kind == K_GOOD) && (typ == T_RESET) && (len == L_RESET) && (nbytes == FRAME_OVERHEAD);
    wire fv_p_step  = (kind == K_GOOD) && (typ == T_STEP) && (len == L_STEP) && (nbytes == L_STEP + FRAME_OVERHEAD);
    always @* begin
        if (!rst) begin
            // the properties
            if (b_s_valid && b_s_ready) begin
                assert(fv_run && fv_cur == fv_next);       // the bank runs the run's next step only
            end
            assert(fv_owed <= 2'd1);                       // one answer at a time, exactly one per frame
            if (fv_take && fv_owed != 2'd0) begin
                assert(fv_reset && fv_step && !fv_began);  // nothing is taken while an answer is due, but a
            end                                            // RESET aborting a STEP not yet answered
            if (fv_done) begin
                assert(fv_owed == 2'd1);                   // no answer that nobody asked for
            end
            if (fv_start_held) begin
                assert(b_start);                           // a START offered stays offered until taken
            end
            // the induction invariants
            assert(st <= S_START);
            if (st != S_SEND) begin
                assert(!fv_began);
            end
            if (soft_rst) begin
                assert(fv_owed == 2'd1 && !fv_run);
            end else begin
                if (st == S_IDLE) begin
                    assert(fv_owed == 2'd0);
                end else if (fv_chk) begin
                    assert(fv_owed == ((kind != K_FRAMING) ? 2'd1 : 2'd0));
                end else begin
                    assert(fv_owed == 2'd1);
                end
                if (fv_p_start) begin
                    assert(fv_run && fv_next == {pbyte(pl, SO), pbyte(pl, SO+1), pbyte(pl, SO+2), pbyte(pl, SO+3)});
                end else if (fv_p_reset) begin
                    assert(!fv_run);
                end else begin
                    assert(fv_run == started && (!started || fv_next == next_num));
                end
                if (st == S_START) begin
                    assert(fv_p_start);                    // only a good START waits for the bank
                end
                if (fv_chk || busy) begin
                    assert(fv_cur == s_num && fv_step == fv_p_step);
                end
                if (busy) begin
                    assert(fv_p_step && started && s_num == next_num);
                end
                if (st == S_DECIDE) begin
                    assert(len_bad_q == ((nbytes > MAXBODY) || (len != nbytes - FRAME_OVERHEAD)));
                    assert(known_q == known && len_ok_q == (len == need_len) && run_q == (ahead == {SNW{1'b0}}));
                end
            end
        end
    end
`endif

endmodule

`resetall
