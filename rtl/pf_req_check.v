// The request's checks for pf_cmd (docs/protocol.md): what a frame taken asks for, and whether it may.
// `check` registers the checks of the request given (its kind and fields, the run's next step number);
// a cycle later, the request and the run's state held, the decision is one of the a_* flags (one-hot)
// and, for a NACK, its code.  hit and same are the step cache's answer for the request, started and
// stepped the run's state, all read at the decision.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_req_check #(
    parameter N    = 256,
    parameter K    = 8,
    parameter DIMS = 2,
    parameter MAXP = 16
) (
    input  wire              clk,
    input  wire              check,
    input  wire [1:0]        kind,
    input  wire [7:0]        typ,
    input  wire [7:0]        len,
    input  wire [7:0]        nbytes,
    input  wire [8*MAXP-1:0] pl,
    input  wire [31:0]       next_num,
    input  wire              started,
    input  wire              stepped,
    input  wire              hit,
    input  wire              same,
    output wire              a_quiet,        // a framing error: no answer
    output wire              a_ident,
    output wire              a_cfg,          // CONFIGURE with good arguments
    output wire              a_start,
    output wire              a_run,          // a STEP for the run's next number: the bank runs it
    output wire              a_replay,       // a STEP answered from the cache
    output wire              a_read,         // a READ with good arguments after a step
    output wire              a_stats,
    output wire              a_reset,
    output wire              a_nack,         // anything else: a NACK with nack_code
    output reg  [7:0]        nack_code,
    output reg  [7:0]        rd_len          // a READ's response payload: its head and PB per particle
);

`include "pf_protocol.vh"
    localparam D3  = (DIMS == 3);
    localparam [7:0] L_START = D3 ? L_START_3D : L_START_2D;
    localparam [7:0] L_STEP  = D3 ? L_STEP_3D : L_STEP_2D;
    localparam [7:0] MAXBODY = FRAME_OVERHEAD + MAXP;
    localparam [31:0] M32 = N / K;
    localparam [31:0] K32 = K;
    wire [9:0] m10 = M32[9:0];
    wire [8:0] k9  = K32[8:0];

    function [7:0] pbyte;                   // request payload byte i
        input [8*MAXP-1:0] p;
        input integer      i;
        begin
            pbyte = p[8*i +: 8];
        end
    endfunction

    wire [31:0] ahead = {pbyte(pl, 0), pbyte(pl, 1), pbyte(pl, 2), pbyte(pl, 3)} - next_num;
    wire        known = (typ >= T_IDENTIFY) && (typ <= T_RESET);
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
    wire [7:0] rd_k     = pbyte(pl, 0);
    wire [7:0] rd_addr  = pbyte(pl, 1);
    wire [7:0] rd_count = pbyte(pl, 2);

    // Registered (timing: the decision drives the response's enables from flip-flops).
    reg good_q, len_bad_q, known_q, len_ok_q, req_bad_q, run_q, ahead_q, rd_bad_q, cfg_bad_q;
    reg ident_q, cfg_q, start_q, step_q, read_q, stats_q, reset_q;   // the type, one-hot (none: unknown)
    always @(posedge clk) begin
        if (check) begin
            good_q    <= (kind == K_GOOD);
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
            reset_q   <= (typ == T_RESET);
            run_q     <= (ahead == 32'd0);
            ahead_q   <= !ahead[31];
            rd_bad_q  <= ({1'b0, rd_k} >= k9) || (rd_count == 8'd0) || (rd_count > READ_MAX) ||
                         ({2'b00, rd_addr} + {2'b00, rd_count} > m10);
            // the head + PB * count in shifts, PB = 4 + 2^(DIMS - 1) (yosys maps a `*` by a constant to a DSP)
            rd_len    <= L_READ_RSP_HEAD + (rd_count << 2) + (rd_count << (DIMS - 1));
            // docs/spec.md section 7: 1 <= W0 <= W1
            cfg_bad_q <= ({pbyte(pl, 0), pbyte(pl, 1)} == 16'd0) ||
                         ({pbyte(pl, 0), pbyte(pl, 1)} > {pbyte(pl, 2), pbyte(pl, 3)});
        end
    end

    wire legal = good_q && !req_bad_q;       // a good frame of a known type and its length
    assign a_quiet  = (kind == K_FRAMING);
    assign a_ident  = legal && ident_q;
    assign a_cfg    = legal && cfg_q && !cfg_bad_q;
    assign a_start  = legal && start_q;
    assign a_run    = legal && step_q && started && run_q;
    assign a_replay = legal && step_q && started && !run_q && hit && same;
    assign a_read   = legal && read_q && stepped && !rd_bad_q;
    assign a_stats  = legal && stats_q;
    assign a_reset  = legal && reset_q;
    assign a_nack   = !(a_quiet || a_ident || a_cfg || a_start || a_run || a_replay || a_read || a_stats || a_reset);

    // The NACK's code, flat: the same choices as the flags above (test_pf_cmd checks every code).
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
            nack_code = hit ? E_STEP_MISMATCH : ahead_q ? E_OUT_OF_ORDER : E_STALE_STEP;
        end else begin
            nack_code = E_BAD_ARGUMENT;                // CONFIGURE's and READ's arguments
        end
    end

`ifdef FORMAL
    // ------------------------------------------------------------------ formal properties
    // Checked inside pf_cmd's proof (make formal).  A cycle after a check, with the request and the run's
    // next number unchanged, the decision is the protocol's, stated here from the fields themselves: one
    // flag at a time; the bank runs only a good STEP of the right length for the run's next number; a
    // replay is a good STEP the cache holds with the same request; a framing error is never answered, and
    // a frame with a bad CRC or one lost byte is always refused with its own code.
    reg  [1:0]        fv_kind;
    reg  [7:0]        fv_typ, fv_len, fv_nbytes;
    reg  [8*MAXP-1:0] fv_pl;
    reg  [31:0]       fv_next;
    reg               fv_checked = 1'b0;
    always @(posedge clk) begin
        fv_checked <= check;
        {fv_kind, fv_typ, fv_len, fv_nbytes, fv_pl, fv_next} <= {kind, typ, len, nbytes, pl, next_num};
    end
    wire fv_held  = fv_checked && {fv_kind, fv_typ, fv_len, fv_nbytes, fv_pl, fv_next}
                                  == {kind, typ, len, nbytes, pl, next_num};
    wire fv_good  = (kind == K_GOOD) && (nbytes == len + FRAME_OVERHEAD) && (nbytes <= MAXBODY);
    wire fv_step  = fv_good && (typ == T_STEP) && (len == L_STEP);
    wire fv_isnext = ({pbyte(pl, 0), pbyte(pl, 1), pbyte(pl, 2), pbyte(pl, 3)} == next_num);
    always @* begin
        if (fv_held) begin
            assert({4'd0, a_quiet} + a_ident + a_cfg + a_start + a_run + a_replay + a_read + a_stats + a_reset
                   + a_nack == 5'd1);
            assert(a_run == (fv_step && started && fv_isnext));
            assert(a_replay == (fv_step && started && !fv_isnext && hit && same));
            assert(a_reset == (fv_good && typ == T_RESET && len == L_RESET));
            assert(a_start == (fv_good && typ == T_START && len == L_START));
            assert(a_quiet == (kind == K_FRAMING));
            if (kind == K_CRC) begin
                assert(a_nack && nack_code == E_BAD_CRC);
            end
            if (kind == K_OVERFLOW) begin
                assert(a_nack && nack_code == E_RX_OVERFLOW);
            end
        end
    end
`endif

endmodule

`resetall
