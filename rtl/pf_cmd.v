// Command handler (docs/protocol.md): takes one request frame at a time from pf_frame_rx, decides what it
// asks for and dispatches it to the filter bank, and answers it through its response transmitter.  It
// owns the run-time settings and the run's step order; its blocks do one job each: pf_req_check the
// request's checks and the decision, pf_step_cache the exactly-once cache of the last WINDOW steps,
// pf_read_seq READ's particle reads, pf_link_stats the counters STATS reports, pf_resp_tx the response's
// bytes.  A good RESET frame is taken even while the bank is busy: it aborts the iteration.  DIMS = 3 (the
// 3D bank, docs/spec.md section 17): START, STEP, READ carry a third coordinate, STEP 16 sensors and counts.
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
    input  wire              stop_err,       // the UART dropped a byte with a low stop bit
    // response body to pf_frame_tx
    output wire              t_valid,
    input  wire              t_ready,
    output wire [7:0]        t_data,
    output wire              t_last,
    // the filter bank, through pf_bank_port
    output wire              bank_rst,       // the reset or a RESET frame's: the bank and its port
    output wire              op_valid,       // valid/ready: CONFIGURE, START, STEP or READ for the bank
    input  wire              op_ready,
    output wire [7:0]        op_type,
    output wire [8*MAXP-1:0] op_payload,
    input  wire              res_valid,      // valid/ready: its result
    output wire              res_ready,
    input  wire [8*(2*DIMS+16*(DIMS-1)+6)-1:0] res_step,        // STEP's answer after its number
    input  wire [64*(2*DIMS+2)-1:0]            res_particles,   // READ's particles
    output reg               started         // for LEDs: a START since the last reset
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
`include "pf_protocol.vh"
    localparam D3  = (DIMS == 3);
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
    // IDENTIFY's payload, 22 bytes (protocol.Identity): the build's shape and clocks, the fixed-point widths
    localparam [31:0] N32 = N, K32 = K, W32 = WINDOW, CLK32 = CLOCK_HZ, CPB32 = CLKS_PER_BIT, BID32 = BUILD_ID,
                      MG32 = MERGE, DIM32 = DIMS;
    wire [8*L_IDENTIFY_RSP-1:0] IDENT = {PROTOCOL_VERSION, SPEC_VERSION, N32[15:0], K32[7:0], ID_POS_W, ID_POS_FRAC,
                                         ID_ANGLE_W, ID_WEIGHT_W, W32[7:0], MG32[7:0], CLK32, CPB32[15:0], BID32,
                                         DIM32[7:0]};

    localparam [3:0] S_IDLE = 4'd0, S_DECIDE = 4'd1, S_STEP_RUN = 4'd2, S_STEP_WAIT = 4'd3, S_BANK = 4'd4,
                     S_BANK_WAIT = 4'd5, S_SEND = 4'd6, S_CHECK = 4'd7, S_OUT = 4'd8;
    // S_STEP_RUN and S_BANK offer the request to pf_bank_port (a STEP, the others), S_STEP_WAIT and
    // S_BANK_WAIT take its result; S_SEND offers the response to the transmitter, S_OUT waits while it
    // goes out.

    reg  [3:0]        st;
    // The request: taken from pf_frame_rx as it is taken (a RESET aborting a step replaces the STEP).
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

    reg                stepped;             // a step since the START: READ may read
    reg  [SNW-1:0]     next_num;            // the number the next new step must carry
    reg                soft_rst;            // a RESET's abort: the state is cleared in the next cycle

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
    wire take = rq_valid && rq_ready;
    always @(posedge clk) begin
        if (take) begin
            kind   <= rq_kind;
            typ    <= rq_type;
            seq    <= rq_seq;
            len    <= rq_len;
            nbytes <= rq_nbytes;
            pl     <= rq_payload;
        end
    end

    // The STEP being decided: its number and its request.
    wire [SNW-1:0] s_num = {pbyte(pl, 0), pbyte(pl, 1), pbyte(pl, 2), pbyte(pl, 3)};
    wire [RQW-1:0] s_req = pl[8*4 +: RQW];

    // ----------------------------------------------------------- the request's checks
    // Registered in S_CHECK; S_DECIDE acts on the decision (one of the a_* flags).
    wire a_quiet, a_ident, a_cfg, a_start, a_run, a_replay, a_read, a_stats, a_reset, a_nack;
    wire [7:0] nack_code, rd_len;
    wire       hit_q, same_q;
    pf_req_check #(.N(N), .K(K), .DIMS(DIMS), .MAXP(MAXP)) u_check (
        .clk(clk), .check(st == S_CHECK), .kind(kind), .typ(typ), .len(len), .nbytes(nbytes), .pl(pl),
        .next_num(next_num), .started(started), .stepped(stepped), .hit(hit_q), .same(same_q),
        .a_quiet(a_quiet), .a_ident(a_ident), .a_cfg(a_cfg), .a_start(a_start), .a_run(a_run),
        .a_replay(a_replay), .a_read(a_read), .a_stats(a_stats), .a_reset(a_reset), .a_nack(a_nack),
        .nack_code(nack_code), .rd_len(rd_len));
    wire decide = (st == S_DECIDE);
    wire [7:0] rd_k     = pbyte(pl, 0);
    wire [7:0] rd_addr  = pbyte(pl, 1);
    wire [7:0] rd_count = pbyte(pl, 2);

    // ----------------------------------------------------------- the blocks
    // The exactly-once cache: looked up by the frame's number and request as it is taken (the cache does
    // not change between S_IDLE and S_CHECK), its result held in S_CHECK.
    wire           step_done = (st == S_STEP_WAIT) && res_valid && !rq_reset && !soft_rst;
    wire [RSW-1:0] sel_pay;
    pf_step_cache #(.WINDOW(WINDOW), .NW(SNW), .QW(RQW), .PW(RSW)) u_cache (
        .clk(clk), .rst(bank_rst), .clear((st == S_BANK_WAIT) && res_valid && (typ == T_START)),
        .look(st == S_IDLE), .look_num({pbyte(rq_payload, 0), pbyte(rq_payload, 1), pbyte(rq_payload, 2),
                                        pbyte(rq_payload, 3)}), .look_req(rq_payload[8*4 +: RQW]),
        .hold(st == S_CHECK), .hit(hit_q), .same(same_q),
        .wr(step_done), .wr_num(s_num), .wr_req(s_req), .wr_pay(res_step), .pay(sel_pay));

    // A response: where its payload comes from (r_src); its type, SEQ and length follow from that and the
    // request.  It is offered to the transmitter in S_SEND, from flip-flops that hold still until then: the
    // request, the cache (a STEP's answer is its new entry), the READ's particles, the counters.
    localparam [2:0] SRC_ZERO = 3'd0, SRC_IDENT = 3'd1, SRC_NACK = 3'd2, SRC_CACHE = 3'd3, SRC_STATS = 3'd4,
                     SRC_READ = 3'd5, SRC_REPLAY = 3'd6;    // SRC_REPLAY: the cache's, counted as a replay
    reg  [2:0]     r_src;
    reg  [7:0]     r_code;                  // a NACK's error code
    reg  [7:0]     r_len;
    reg  [PLW-1:0] r_pl;
    wire [8*L_STATS_RSP-1:0] stats;        // pf_link_stats's eight counters
    wire            tx_ready;
    wire            sent = (st == S_SEND) && tx_ready;
    always @* begin
        case (r_src)
            SRC_IDENT:              begin r_len = L_IDENTIFY_RSP; r_pl = {IDENT, {(PLW-176){1'b0}}}; end
            SRC_NACK:               begin r_len = L_NACK_RSP;     r_pl = {r_code, typ, {(PLW-16){1'b0}}}; end
            SRC_CACHE, SRC_REPLAY:  begin r_len = L_STEP_RSP;     r_pl = {s_num, sel_pay, {(PLW-SNW-RSW){1'b0}}}; end
            SRC_STATS:              begin r_len = L_STATS_RSP;    r_pl = {stats, {(PLW-8*L_STATS_RSP){1'b0}}}; end
            SRC_READ:               begin r_len = rd_len;         r_pl = {rd_k, rd_addr, rd_count, res_particles}; end
            default:                begin r_len = 8'd0;           r_pl = {PLW{1'b0}}; end
        endcase
    end
    pf_resp_tx #(.PLW(PLW)) u_tx (
        .clk(clk), .rst(rst), .s_valid(st == S_SEND), .s_ready(tx_ready),
        .s_type((r_src == SRC_NACK) ? T_NACK : (typ | T_RESPONSE)), .s_seq(seq), .s_len(r_len),
        .s_payload(r_pl), .m_valid(t_valid), .m_ready(t_ready), .m_data(t_data), .m_last(t_last));

    pf_link_stats u_stats (
        .clk(clk), .rst(bank_rst), .good(decide && (kind == K_GOOD)), .crc(decide && (kind == K_CRC)),
        .framing(decide && (kind == K_FRAMING)), .overrun(overrun), .nack(sent && (r_src == SRC_NACK)),
        .step(step_done), .replay(sent && (r_src == SRC_REPLAY)), .stop_err(stop_err), .counts(stats));

    // ----------------------------------------------------------- the bank
    // Not while a RESET's abort is under way: the bank's port is reset then.
    assign op_valid   = ((st == S_STEP_RUN) || (st == S_BANK)) && !soft_rst;
    assign op_type    = typ;
    assign op_payload = pl;
    assign res_ready  = ((st == S_STEP_WAIT) || (st == S_BANK_WAIT)) && !soft_rst;

    // ----------------------------------------------------------- the decision
    // r_code's enable is the state alone, not the decision (timing); it is read only for a NACK.
    always @(posedge clk) begin
        if (decide) begin
            r_code <= nack_code;
        end
    end

    // A RESET, decided or aborting a step: the state is cleared in the next cycle, then it is answered.
    wire reset_now = !soft_rst && ((decide && a_reset) || (busy && rq_reset));

    always @(posedge clk) begin
        soft_rst <= reset_now && !rst;
        if (rst || soft_rst) begin
            st       <= S_IDLE;
            started  <= 1'b0;
            stepped  <= 1'b0;
            next_num <= {SNW{1'b0}};
            if (soft_rst && !rst) begin
                // the RESET's answer, sent after the state is cleared (a hard reset answers
                // nothing, whatever soft_rst powered up as: found by the formal harness)
                st <= S_SEND;
            end
        end else begin
            case (st)
                S_IDLE: begin
                    if (rq_valid) begin
                        st <= S_CHECK;               // the frame is taken (above)
                    end
                end
                S_CHECK: st <= S_DECIDE;
                S_DECIDE: begin
                    st <= S_SEND;                    // but where the decision says otherwise
                    if (a_quiet) begin
                        st <= S_IDLE;                // no answer
                    end else if (a_nack) begin
                        r_src <= SRC_NACK;
                    end else if (a_ident) begin
                        r_src <= SRC_IDENT;
                    end else if (a_cfg || a_start || a_read) begin
                        st <= S_BANK;                // handed to the bank's port there
                    end else if (a_run) begin
                        st <= S_STEP_RUN;
                    end else if (a_replay) begin
                        r_src <= SRC_REPLAY;
                    end else if (a_stats) begin
                        r_src <= SRC_STATS;          // the counters count it (n_good)
                    end else if (a_reset) begin
                        st <= S_DECIDE;              // held here while reset_now clears the state
                    end
                end
                S_STEP_RUN, S_STEP_WAIT: begin
                    if (rq_reset) begin
                        // RESET while the bank is busy: reset_now (above)
                    end else if (st == S_STEP_RUN) begin
                        if (op_ready) begin
                            st <= S_STEP_WAIT;
                        end
                    end else if (res_valid) begin
                        next_num <= s_num + 1'b1;
                        stepped  <= 1'b1;
                        r_src    <= SRC_CACHE;       // the entry just written (step_done)
                        st       <= S_SEND;
                    end
                end
                S_BANK: begin
                    if (op_ready) begin
                        st <= S_BANK_WAIT;
                    end
                end
                S_BANK_WAIT: begin
                    if (res_valid) begin             // CONFIGURE's, START's or READ's result
                        r_src <= (typ == T_READ) ? SRC_READ : SRC_ZERO;
                        st    <= S_SEND;
                        if (typ == T_START) begin
                            started  <= 1'b1;
                            stepped  <= 1'b0;
                            next_num <= {pbyte(pl, SO), pbyte(pl, SO+1), pbyte(pl, SO+2), pbyte(pl, SO+3)};
                        end
                    end
                end
                S_SEND: begin
                    if (tx_ready) begin
                        st <= S_OUT;                         // the transmitter has it
                    end
                end
                default: begin                               // S_OUT
                    if (t_valid && t_ready && t_last) begin
                        st <= S_IDLE;
                    end
                end
            endcase
        end
        if (reset_now) begin
            r_src <= SRC_ZERO;                       // the RESET's answer (after the case: it wins)
        end
    end

`ifdef FORMAL
    // ------------------------------------------------------------------ formal properties
    // Checked by tb/formal/formal_pf_cmd.v (make formal).  The protocol's properties, from the ports alone,
    // are tb/formal/pf_cmd_props.v's; the invariants below tie its shadow of the protocol to the state
    // above, so that the proof closes by induction for any run length, not only within the bounded depth.
    wire fv_run, fv_step, fv_began, fv_op_step;
    wire [31:0] fv_next, fv_cur;
    wire [1:0] fv_owed;
    pf_cmd_props #(.MAXP(MAXP), .DIMS(DIMS)) u_props (
        .clk(clk), .rst(rst), .rq_valid(rq_valid), .rq_ready(rq_ready), .rq_kind(rq_kind), .rq_type(rq_type),
        .rq_len(rq_len), .rq_nbytes(rq_nbytes), .rq_payload(rq_payload), .t_valid(t_valid), .t_ready(t_ready),
        .t_last(t_last), .bank_rst(bank_rst), .op_valid(op_valid), .op_ready(op_ready), .op_type(op_type),
        .res_valid(res_valid), .res_ready(res_ready), .fv_run(fv_run), .fv_next(fv_next),
        .fv_cur(fv_cur), .fv_step(fv_step), .fv_began(fv_began), .fv_owed(fv_owed), .fv_op_step(fv_op_step));
    wire fv_chk     = (st == S_CHECK) || (st == S_DECIDE);
    wire fv_bank    = (st == S_BANK) || (st == S_BANK_WAIT);
    wire fv_p_start = (fv_chk || (fv_bank && typ == T_START)) && (kind == K_GOOD) && (typ == T_START) && (len == L_START) && (nbytes == L_START + FRAME_OVERHEAD);
    wire fv_p_reset = fv_chk && (kind == K_GOOD) && (typ == T_RESET) && (len == L_RESET) && (nbytes == FRAME_OVERHEAD);
    wire fv_p_step  = (kind == K_GOOD) && (typ == T_STEP) && (len == L_STEP) && (nbytes == L_STEP + FRAME_OVERHEAD);
    always @* begin
        if (!rst) begin
            assert(st <= S_OUT && t_valid == (st == S_OUT));   // the transmitter busy in S_OUT only
            assert(st == S_OUT || !fv_began);
            if (soft_rst) begin
                assert(fv_owed == 2'd1 && !fv_run);
            end else begin
                assert(fv_owed == ((st == S_IDLE || (fv_chk && kind == K_FRAMING)) ? 2'd0 : 2'd1));
                if (fv_p_start) begin
                    assert(fv_run && fv_next == {pbyte(pl, SO), pbyte(pl, SO+1), pbyte(pl, SO+2), pbyte(pl, SO+3)});
                end else if (fv_p_reset) begin
                    assert(!fv_run);
                end else begin
                    assert(fv_run == started && (!started || fv_next == next_num));
                end
                assert(!fv_bank || typ == T_CONFIGURE || typ == T_READ || fv_p_start);   // only a good START
                assert(!fv_bank || st == S_BANK || !fv_op_step);
                assert(st != S_STEP_WAIT || fv_op_step);
                assert(!(fv_chk || busy) || (fv_cur == s_num && fv_step == fv_p_step));
                assert(!busy || (fv_p_step && started && s_num == next_num));
            end
        end
    end
`endif

endmodule

`resetall
