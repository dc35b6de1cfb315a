// The command handler's protocol as properties of its ports alone (docs/protocol.md), for pf_cmd's proof
// (make formal): pf_cmd instantiates it inside its `ifdef FORMAL section and ties its own state to the
// shadow this module keeps (its outputs), so that the proof closes by induction.  What must hold:
//  - the bank is only ever handed a step for the run's next step number (so a STEP whose request is
//    cached or stale, or one ahead, never runs), counted from the STARTs taken and the steps' results;
//  - every frame taken gets exactly one answer, but a framing error (none), and a STEP aborted by a RESET
//    before its answer began (the RESET's answer only); nothing is taken while an answer is due but such
//    a RESET; no answer nobody asked for;
//  - a request offered to the bank stays offered, unchanged, until taken (but in the bank's reset).
`default_nettype none
module pf_cmd_props #(
    parameter MAXP = 16,
    parameter DIMS = 2
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              rq_valid,
    input  wire              rq_ready,
    input  wire [1:0]        rq_kind,
    input  wire [7:0]        rq_type,
    input  wire [7:0]        rq_len,
    input  wire [7:0]        rq_nbytes,
    input  wire [8*MAXP-1:0] rq_payload,
    input  wire              t_valid,
    input  wire              t_ready,
    input  wire              t_last,
    input  wire              bank_rst,
    input  wire              op_valid,
    input  wire              op_ready,
    input  wire [7:0]        op_type,
    input  wire              res_valid,
    input  wire              res_ready,
    output reg               fv_run,        // a START was taken since the last RESET
    output reg  [31:0]       fv_next,       // the run's next step number
    output reg  [31:0]       fv_cur,        // the step number of the frame taken last
    output reg               fv_step,       // the frame taken last is a STEP
    output reg               fv_began,      // an answer's first byte has gone out, not yet its last
    output reg  [1:0]        fv_owed,       // answers due for frames taken
    output reg               fv_op_step     // the bank's request taken last is a STEP
);
`include "pf_protocol.vh"
    localparam [7:0] L_START = (DIMS == 3) ? L_START_3D : L_START_2D;
    localparam [7:0] L_STEP  = (DIMS == 3) ? L_STEP_3D : L_STEP_2D;
    localparam SO = L_START - 4;            // START: the byte of the first step number
    localparam [7:0] MAXBODY = FRAME_OVERHEAD + MAXP;

    wire        take   = rq_valid && rq_ready;
    wire        good   = (rq_kind == K_GOOD) && (rq_nbytes == rq_len + FRAME_OVERHEAD) && (rq_nbytes <= MAXBODY);
    wire        start  = take && good && (rq_type == T_START) && (rq_len == L_START);
    wire        reset  = take && good && (rq_type == T_RESET) && (rq_len == L_RESET);
    wire        isstep = good && (rq_type == T_STEP) && (rq_len == L_STEP);
    wire [31:0] num    = {rq_payload[7:0], rq_payload[15:8], rq_payload[23:16], rq_payload[31:24]};
    wire [31:0] first  = {rq_payload[8*SO +: 8], rq_payload[8*(SO+1) +: 8], rq_payload[8*(SO+2) +: 8],
                          rq_payload[8*(SO+3) +: 8]};
    wire        done   = t_valid && t_ready && t_last;
    reg         op_held;                    // a request offered to the bank last cycle was not taken
    reg  [7:0]  op_held_type;
    always @(posedge clk) begin
        if (rst) begin
            fv_run   <= 1'b0;
            fv_owed  <= 2'd0;
            fv_began <= 1'b0;
            fv_step  <= 1'b0;
            op_held  <= 1'b0;
        end else begin
            if (take) begin
                fv_cur  <= num;
                fv_step <= isstep;
            end
            if (start) begin
                fv_run  <= 1'b1;
                fv_next <= first;
            end
            if (reset) fv_run <= 1'b0;
            if (op_valid && op_ready) fv_op_step <= (op_type == T_STEP);
            if (res_valid && res_ready && fv_op_step) fv_next <= fv_next + 1'b1;
            if (t_valid && t_ready) fv_began <= !t_last;
            op_held      <= op_valid && !op_ready;
            op_held_type <= op_type;
            fv_owed <= fv_owed + ((take && rq_kind != K_FRAMING && !(reset && fv_owed != 2'd0)) ? 2'd1 : 2'd0)
                               - (done ? 2'd1 : 2'd0);
        end
    end
    always @* begin
        if (!rst) begin
            if (op_valid && op_ready && op_type == T_STEP) begin
                assert(fv_run && fv_cur == fv_next);       // the bank runs the run's next step only
            end
            assert(fv_owed <= 2'd1);                       // one answer at a time, exactly one per frame
            if (take && fv_owed != 2'd0) begin
                assert(reset && fv_step && !fv_began);     // nothing is taken while an answer is due, but a
            end                                            // RESET aborting a STEP not yet answered
            if (done) begin
                assert(fv_owed == 2'd1);                   // no answer that nobody asked for
            end
            if (op_held && !bank_rst) begin
                assert(op_valid && op_type == op_held_type);   // offered until taken
            end
        end
    end
endmodule
