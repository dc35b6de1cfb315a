// Formal harness: pf_cmd (N = 16, K = 2, W = 4), with the frames, the bank's port and the response sink all
// free for the solver.  The properties and the invariants that make them inductive live in rtl/pf_cmd.v
// (`ifdef FORMAL, from its ports alone); this file is their environment: a reset first, then frames held
// until taken as pf_frame_rx holds them.
//  - The bank is only ever handed a step for the run's next step number: a STEP whose number was run
//    before (cached or stale), or one ahead of the next, never reaches it; so no step runs twice or out
//    of order (pf_bank_port's own proof: one step for the bank per step it is handed).
//  - Every frame taken gets exactly one response, but a framing error (none) and a STEP aborted by a
//    RESET before its answer began (the RESET's answer only); no frame is taken while an answer is due,
//    but such a RESET.
// make formal checks it to depth 24 from reset and by induction (any run length, cached and replayed
// STEPs included).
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
    input wire         stop_err,
    input wire         t_ready,
    input wire         op_ready,
    input wire         res_valid,
    input wire [207:0] res_step,
    input wire [383:0] res_particles
);
    wire         rq_ready, t_valid, t_last, bank_rst, op_valid, res_ready, started;
    wire [7:0]   t_data, op_type;
    wire [127:0] op_payload;
    pf_cmd #(.N(16), .K(2), .WINDOW(4), .CLOCK_HZ(100000000), .CLKS_PER_BIT(4), .MAXP(16)) dut (
        .clk(clk), .rst(rst), .rq_valid(rq_valid), .rq_ready(rq_ready), .rq_kind(rq_kind), .rq_type(rq_type),
        .rq_seq(rq_seq), .rq_len(rq_len), .rq_nbytes(rq_nbytes), .rq_payload(rq_payload), .overrun(overrun),
        .stop_err(stop_err),
        .t_valid(t_valid), .t_ready(t_ready), .t_data(t_data), .t_last(t_last), .bank_rst(bank_rst),
        .op_valid(op_valid), .op_ready(op_ready), .op_type(op_type), .op_payload(op_payload),
        .res_valid(res_valid), .res_ready(res_ready), .res_step(res_step), .res_particles(res_particles),
        .started(started));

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
