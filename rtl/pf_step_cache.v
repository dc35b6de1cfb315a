// The exactly-once cache of pf_cmd (docs/protocol.md, "Steps exactly once"): the last WINDOW steps, each
// its number, its request and its answer's payload.  A lookup takes two strobes from its user: `look`
// compares the key (a STEP's number and request, as the frame is taken) with every entry and registers
// the compares; `hold` combines them into hit (an entry holds the number), same (that entry's request is
// the key's) and the entry whose payload `pay` shows.  The cache must not be written between the two.
// `wr` stores a new step in the oldest entry and selects it for `pay`; `clear` forgets every entry
// (a START); rst also restarts the write order.  The step numbers a user writes between clears are
// distinct (pf_cmd writes only the run's next number), so at most one entry holds a number.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_step_cache #(
    parameter WINDOW = 4,
    parameter NW     = 32,                  // step number bits
    parameter QW     = 8 * 6,               // request bits (after the number)
    parameter PW     = 8 * 26               // answer payload bits (after the number)
) (
    input  wire          clk,
    input  wire          rst,
    input  wire          clear,
    input  wire          look,
    input  wire [NW-1:0] look_num,
    input  wire [QW-1:0] look_req,
    input  wire          hold,
    output reg           hit,
    output reg           same,
    input  wire          wr,
    input  wire [NW-1:0] wr_num,
    input  wire [QW-1:0] wr_req,
    input  wire [PW-1:0] wr_pay,
    output reg  [PW-1:0] pay
);

    generate
        if (WINDOW < 1 || WINDOW > 16) begin : g_bad_w
            pf_step_cache_parameter_error_WINDOW_must_be_1_to_16 u_err ();
        end
    endgenerate

    localparam WPW = (WINDOW > 1) ? $clog2(WINDOW) : 1;
    localparam [31:0] W32 = WINDOW;
    localparam [WPW-1:0] WLAST = W32[WPW-1:0] - 1'b1;

    reg  [NW*WINDOW-1:0] c_num;
    reg  [QW*WINDOW-1:0] c_req;
    reg  [PW*WINDOW-1:0] c_pay;
    reg  [WINDOW-1:0]    c_val;
    reg  [WPW-1:0]       c_wp;              // the oldest entry: the next written
    reg  [WINDOW-1:0]    m_num, m_req;      // entry e holds the key's number, its request
    reg  [WINDOW-1:0]    sel;               // the entry pay shows (one-hot)

    // The compares, registered (timing: the decision downstream starts at flip-flops).
    integer mc;
    always @(posedge clk) begin
        if (look) begin
            for (mc = 0; mc < WINDOW; mc = mc + 1) begin
                m_num[mc] <= c_val[mc] && (c_num[NW*mc +: NW] == look_num);
                m_req[mc] <= (c_req[QW*mc +: QW] == look_req);
            end
        end
    end

    // The entry holding the number (the last in entry order, should two hold it), one-hot.
    reg              f_hit, f_same;
    reg [WINDOW-1:0] f_sel;
    integer c;
    always @* begin
        f_hit  = 1'b0;
        f_same = 1'b0;
        f_sel  = {WINDOW{1'b0}};
        for (c = 0; c < WINDOW; c = c + 1) begin
            if (m_num[c]) begin
                f_hit    = 1'b1;
                f_same   = m_req[c];
                f_sel    = {WINDOW{1'b0}};
                f_sel[c] = 1'b1;
            end
        end
    end

    integer e;
    always @(posedge clk) begin
        if (hold) begin
            hit  <= f_hit;
            same <= f_same;
            sel  <= f_sel;
        end else if (wr) begin
            for (e = 0; e < WINDOW; e = e + 1) begin
                sel[e] <= (c_wp == e[WPW-1:0]);
            end
        end
    end

    integer w;
    always @(posedge clk) begin
        if (rst) begin
            c_val <= {WINDOW{1'b0}};
            c_wp  <= {WPW{1'b0}};
        end else if (clear) begin
            c_val <= {WINDOW{1'b0}};
        end else if (wr) begin
            for (w = 0; w < WINDOW; w = w + 1) begin    // a decoder, not a shifter over the cache
                if (c_wp == w[WPW-1:0]) begin
                    c_num[NW*w +: NW] <= wr_num;
                    c_req[QW*w +: QW] <= wr_req;
                    c_pay[PW*w +: PW] <= wr_pay;
                    c_val[w]          <= 1'b1;
                end
            end
            c_wp <= (c_wp == WLAST) ? {WPW{1'b0}} : c_wp + 1'b1;
        end
    end

    integer sp;
    always @* begin
        pay = {PW{1'b0}};
        for (sp = 0; sp < WINDOW; sp = sp + 1) begin
            pay = pay | (c_pay[PW*sp +: PW] & {PW{sel[sp]}});
        end
    end

`ifdef FORMAL_PF_STEP_CACHE
    // ------------------------------------------------------------------ formal properties
    // Proved by tb/formal/formal_pf_step_cache.v (make formal, which defines FORMAL_PF_STEP_CACHE; a
    // proof of a block that holds this one leaves them out).  The solver
    // picks any step number fv_num and follows what was last stored for it.  A hit returns the payload
    // stored for that number, and `same` says whether the key's request is the one stored with it; a
    // number stored since the last clear and not yet overwritten is found.  They hold for a user that
    // keeps the contract above (the numbers distinct, no write between look and hold); the shadow below
    // watches it, and the properties claim nothing once it is broken.
    (* anyconst *) reg [NW-1:0] fv_num;
    reg          fv_ok;                      // the contract kept since the last clear
    reg          fv_have;                    // fv_num stored since the last clear
    reg [WPW-1:0] fv_slot;                   // the entry it went to
    reg [QW-1:0] fv_req;
    reg [PW-1:0] fv_pay;
    reg          fv_looked, fv_key;          // a look since the last hold, its key's number is fv_num
    reg [QW-1:0] fv_kreq;
    reg          fv_sel;                     // pay shows the entry of fv_num (a hold that hit it, or its write)
    always @(posedge clk) begin
        if (rst) begin
            fv_ok   <= 1'b1;
            fv_have <= 1'b0;
            fv_slot <= {WPW{1'b0}};
        end else if (clear) begin
            fv_ok   <= !(fv_looked || look);     // a clear between a look and its hold breaks the contract
            fv_have <= 1'b0;
        end else if (wr) begin
            if (fv_looked || look || (wr_num == fv_num && fv_have)) begin
                fv_ok <= 1'b0;                   // so do a write there and a number stored twice
            end
            if (wr_num == fv_num) begin
                fv_have <= 1'b1;
                fv_slot <= c_wp;
                fv_req  <= wr_req;
                fv_pay  <= wr_pay;
            end else if (c_wp == fv_slot) begin
                fv_have <= 1'b0;                 // overwritten
            end
        end
        if (rst) begin
            fv_looked <= 1'b0;
        end else if (look) begin
            fv_looked <= 1'b1;
            fv_key    <= (look_num == fv_num);
            fv_kreq   <= look_req;
        end else if (hold) begin
            fv_looked <= 1'b0;
        end
        if (hold) begin
            fv_sel <= fv_looked && fv_key && f_hit;
        end else if (wr) begin
            fv_sel <= (wr_num == fv_num);
        end
    end
    integer fe;
    always @* begin
        if (!rst) begin
            assert(c_wp <= WLAST && fv_slot <= WLAST);
        end
        if (!rst && fv_ok) begin
            // the properties
            if (fv_sel && fv_have) begin
                assert(pay == fv_pay);               // a hit returns the payload stored for that number
            end
            if (hold && fv_looked && fv_key) begin
                assert(f_hit == fv_have);            // a number stored and not overwritten is found
                if (fv_have) begin
                    assert(f_same == (fv_kreq == fv_req));
                end
            end
            // the induction invariants
            if (fv_have) begin
                assert(c_val[fv_slot] && c_num[NW*fv_slot +: NW] == fv_num);
                assert(c_req[QW*fv_slot +: QW] == fv_req && c_pay[PW*fv_slot +: PW] == fv_pay);
                if (fv_sel) begin
                    assert(sel == ({{(WINDOW-1){1'b0}}, 1'b1} << fv_slot));
                end
            end
            if (fv_looked && fv_key) begin
                assert(m_num == (fv_have ? ({{(WINDOW-1){1'b0}}, 1'b1} << fv_slot) : {WINDOW{1'b0}}));
                if (fv_have) begin
                    assert(m_req[fv_slot] == (fv_kreq == fv_req));
                end
            end
            for (fe = 0; fe < WINDOW; fe = fe + 1) begin
                if (c_val[fe] && c_num[NW*fe +: NW] == fv_num) begin
                    assert(fv_have && fv_slot == fe[WPW-1:0]);   // only fv_num's own entry holds it
                end
            end
        end
    end
`endif

endmodule

`resetall
