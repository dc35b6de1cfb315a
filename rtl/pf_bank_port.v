// The bank's side of the protocol for pf_cmd (docs/protocol.md): takes one request that needs the filter
// bank at a time (CONFIGURE, START, STEP or READ, with its payload), carries it out over the bank's
// handshakes and offers its result: for STEP the answer's payload after its step number (the bank's
// estimate, counts, cycles and the status byte), for READ the particles (through pf_read_seq).
// CONFIGURE's settings are held here for the bank.  m_step and m_particles hold still until the next
// request of their kind.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_bank_port #(
    parameter N    = 256,
    parameter K    = 8,
    parameter DIMS = 2,
    parameter MAXP = 16
) (
    input  wire              clk,
    input  wire              rst,
    // a request from pf_cmd, and its result
    input  wire              s_valid,
    output wire              s_ready,
    input  wire [7:0]        s_type,        // T_CONFIGURE, T_START, T_STEP or T_READ
    input  wire [8*MAXP-1:0] s_payload,     // the request's payload, its first byte at the bottom
    output wire              m_valid,
    input  wire              m_ready,
    output reg  [8*(2*DIMS+16*(DIMS-1)+6)-1:0] m_step,        // STEP's answer after its number
    output wire [64*(2*DIMS+2)-1:0]            m_particles,   // READ's particles, the first at the top
    // the filter bank
    output reg  [15:0]       cfg_w0,
    output reg  [15:0]       cfg_w1,
    output reg  [15:0]       cfg_noise,
    output reg  [15:0]       cfg_init,
    output reg  [31:0]       cfg_seed,
    output reg  [7:0]        cfg_trust_on,   // sensor trust (docs/spec.md section 18)
    output reg  [7:0]        cfg_trust_off,
    output reg  [15:0]       cfg_wn,
    output wire              b_start,        // valid/ready with b_start_ready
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
    output wire [((K > 1) ? $clog2(K) : 1)-1:0] dbg_k,
    output wire [$clog2(N / K)-1:0]             dbg_addr,
    input  wire              dbg_rvalid,     // the answer: dbg_x, dbg_y (dbg_h), dbg_w
    input  wire [15:0]       dbg_x,
    input  wire [15:0]       dbg_y,
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [15:0]       dbg_h,          // DIMS = 3 only
    /* verilator lint_on UNUSEDSIGNAL */
    input  wire [15:0]       dbg_w,
    output reg  [2:0]        last_max_sector // for LEDs; in 3D its azimuth part (the max sector mod 8)
);

`include "pf_protocol.vh"
    localparam D3  = (DIMS == 3);
    localparam NS  = 8 * (DIMS - 1);        // sensors, sectors
    localparam PB  = 2 * DIMS + 2;          // READ bytes per particle: X, Y (, Z), weight
    localparam M   = N / K;
    localparam AW  = $clog2(M);
    localparam KW  = (K > 1) ? $clog2(K) : 1;
    localparam [7:0] L_STEP     = D3 ? L_STEP_3D : L_STEP_2D;
    localparam [7:0] L_STEP_RSP = D3 ? L_STEP_RSP_3D : L_STEP_RSP_2D;
    localparam HO  = L_STEP - 2;            // STEP: the byte of the heading (its last two)
    localparam RSW = 8 * (L_STEP_RSP - 4);  // a STEP's answer after its number
    localparam [31:0] RSW_PORT = 8 * (2 * DIMS + 16 * (DIMS - 1) + 6);
    generate
        if (RSW_PORT != RSW) begin : g_bad_rsp
            pf_bank_port_error_m_step_width_is_not_the_protocols_step_answer u_err ();
        end
    endgenerate

    function [7:0] pbyte;                   // request payload byte i
        input [8*MAXP-1:0] p;
        input integer      i;
        begin
            pbyte = p[8*i +: 8];
        end
    endfunction

    localparam [2:0] S_IDLE = 3'd0, S_START = 3'd1, S_RUN = 3'd2, S_WAIT = 3'd3, S_READ = 3'd4,
                     S_READ_WAIT = 3'd5, S_DONE = 3'd6, S_CONFIG = 3'd7;
    reg [2:0]        st;
    reg [8*MAXP-1:0] pl;                    // the request's payload
    reg              first_step;            // a START since the last step: the next answer's status bit

    assign s_ready = (st == S_IDLE);
    assign m_valid = (st == S_DONE);

    // The counts in the response's order, sector 0 first (the bank has sector j at 16j).
    reg [NS*16-1:0] counts_be;
    integer cj;
    always @* begin
        for (cj = 0; cj < NS; cj = cj + 1) begin
            counts_be[16*(NS-1-cj) +: 16] = b_m_counts[16*cj +: 16];
        end
    end

    // The bank's fields from the payload, the step's answer from the bank's result.
    wire [RSW-1:0]              step_pay;
    wire [8*PB-1:0]             rd_word;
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
    assign b_start_x   = {pbyte(pl, 0), pbyte(pl, 1)};
    assign b_start_y   = {pbyte(pl, 2), pbyte(pl, 3)};
    assign b_s_heading = {pl[8*HO +: 4], pl[8*(HO+1) +: 8]};  // the low 12 bits of the big-endian u16
    // START waits until the bank takes it (it takes a start only while idle).  No step handshake in a
    // reset's cycle: the bank is reset a cycle later (pf_link's registered reset).
    assign b_start   = (st == S_START);
    assign b_s_valid = (st == S_RUN) && !rst;
    assign b_m_ready = (st == S_WAIT) && !rst;

    wire rd_ready, rd_valid;
    pf_read_seq #(.K(K), .M(M), .PB(PB)) u_read (
        .clk(clk), .rst(rst), .s_valid(st == S_READ), .s_ready(rd_ready), .s_k(pl[KW-1:0]),
        .s_addr(pl[8 +: AW]), .s_count(pbyte(pl, 2)), .dbg_valid(dbg_valid), .dbg_ready(dbg_ready),
        .dbg_k(dbg_k), .dbg_addr(dbg_addr), .dbg_rvalid(dbg_rvalid), .dbg_word(rd_word),
        .m_valid(rd_valid), .m_ready(st == S_READ_WAIT), .m_particles(m_particles));

    always @(posedge clk) begin
        if (rst) begin
            st              <= S_IDLE;
            cfg_w0          <= 16'd0;
            cfg_w1          <= 16'd0;
            cfg_noise       <= 16'd0;
            cfg_init        <= 16'd0;
            cfg_seed        <= 32'd0;
            cfg_trust_on    <= 8'd0;
            cfg_trust_off   <= 8'd0;
            cfg_wn          <= 16'd0;
            first_step      <= 1'b0;
            last_max_sector <= 3'd0;
        end else begin
            case (st)
                S_IDLE: begin
                    if (s_valid) begin
                        pl <= s_payload;
                        if (s_type == T_CONFIGURE) begin
                            st <= S_CONFIG;
                        end else if (s_type == T_START) begin
                            st <= S_START;
                        end else if (s_type == T_STEP) begin
                            st <= S_RUN;
                        end else begin
                            st <= S_READ;
                        end
                    end
                end
                S_CONFIG: begin
                    // the settings from the held payload: their 128 enables from the state register, not
                    // from the request's type (timing: that decode reached every one of them)
                    cfg_w0        <= {pbyte(pl, 0), pbyte(pl, 1)};
                    cfg_w1        <= {pbyte(pl, 2), pbyte(pl, 3)};
                    cfg_noise     <= {pbyte(pl, 4), pbyte(pl, 5)};
                    cfg_init      <= {pbyte(pl, 6), pbyte(pl, 7)};
                    cfg_seed      <= {pbyte(pl, 8), pbyte(pl, 9), pbyte(pl, 10), pbyte(pl, 11)};
                    cfg_trust_on  <= pbyte(pl, 12);
                    cfg_trust_off <= pbyte(pl, 13);
                    cfg_wn        <= {pbyte(pl, 14), pbyte(pl, 15)};
                    st            <= S_DONE;
                end
                S_START: begin
                    if (b_start_ready) begin         // the bank takes the start in this cycle
                        first_step <= 1'b1;
                        st         <= S_DONE;
                    end
                end
                S_RUN: begin
                    if (b_s_ready) begin
                        st <= S_WAIT;
                    end
                end
                S_WAIT: begin
                    if (b_m_valid) begin
                        m_step          <= step_pay;
                        first_step      <= 1'b0;
                        last_max_sector <= b_m_max_sector[2:0];
                        st              <= S_DONE;
                    end
                end
                S_READ: begin
                    if (rd_ready) begin
                        st <= S_READ_WAIT;
                    end
                end
                S_READ_WAIT: begin
                    if (rd_valid) begin
                        st <= S_DONE;
                    end
                end
                default: begin                       // S_DONE
                    if (m_ready) begin
                        st <= S_IDLE;
                    end
                end
            endcase
        end
    end

`ifdef FORMAL
    // ------------------------------------------------------------------ formal properties
    // Checked by tb/formal/formal_pf_bank_port.v (make formal), which drives both sides freely: each
    // request taken gets exactly one result and one handshake of its kind with the bank (a START one
    // start, a STEP one step and one result taken, a READ eight particle reads), none without a request;
    // a START and a step stay offered until the bank takes them.
    reg [7:0] fv_type;                       // the request taken last
    reg       fv_open;                       // it has no result yet
    reg [1:0] fv_starts, fv_steps, fv_results;   // the bank's handshakes for it
    reg       fv_start_held, fv_step_held;
    always @(posedge clk) begin
        fv_start_held <= !rst && b_start && !b_start_ready;
        fv_step_held  <= !rst && b_s_valid && !b_s_ready;
        if (rst) begin
            fv_open <= 1'b0;
        end else begin
            if (s_valid && s_ready) begin
                fv_type    <= s_type;
                fv_open    <= 1'b1;
                fv_starts  <= 2'd0;
                fv_steps   <= 2'd0;
                fv_results <= 2'd0;
            end else begin
                if (b_start && b_start_ready) fv_starts <= fv_starts + 2'd1;
                if (b_s_valid && b_s_ready) fv_steps <= fv_steps + 2'd1;
                if (b_m_valid && b_m_ready) fv_results <= fv_results + 2'd1;
                if (m_valid && m_ready) fv_open <= 1'b0;
            end
        end
    end
    wire fv_step = (fv_type == T_STEP);
    always @* begin
        if (!rst) begin
            // the properties
            if (b_start || b_s_valid || b_m_ready || m_valid) begin
                assert(fv_open);                     // nothing without a request
            end
            if (m_valid) begin
                assert(fv_type != T_START || fv_starts == 2'd1);
                assert(fv_step ? (fv_steps == 2'd1 && fv_results == 2'd1) : (fv_steps == 2'd0 && fv_results == 2'd0));
            end
            if (b_start) assert(fv_type == T_START && fv_starts == 2'd0);
            if (b_s_valid) assert(fv_step && fv_steps == 2'd0);
            if (b_m_ready) assert(fv_step && fv_steps == 2'd1 && fv_results == 2'd0);
            if (fv_start_held) assert(b_start);
            if (fv_step_held) assert(b_s_valid);
            // the induction invariants
            assert((st == S_IDLE) == !fv_open);
            if (st == S_START) assert(fv_type == T_START);
            if (st == S_CONFIG) assert(fv_type == T_CONFIGURE);
            if (st == S_RUN || st == S_WAIT) assert(fv_step && fv_results == 2'd0);
            if (st == S_RUN) assert(fv_steps == 2'd0);
            if (st == S_WAIT) assert(fv_steps == 2'd1);
            if (st == S_READ || st == S_READ_WAIT) begin
                assert(fv_type != T_START && fv_type != T_STEP && fv_type != T_CONFIGURE);
            end
            if (fv_open && fv_type != T_START) assert(fv_starts == 2'd0);
            if (fv_open && !fv_step) assert(fv_steps == 2'd0 && fv_results == 2'd0);
            if (st == S_DONE && fv_type == T_START) assert(fv_starts == 2'd1);
        end
    end
`endif

endmodule

`resetall
