// Formal harness (yosys-smtbmc): pf_step_cache finds what was stored for a step number and returns its
// payload.  The properties and the invariants that make them inductive live in rtl/pf_step_cache.v
// (`ifdef FORMAL, from its ports alone); this file is their environment: WINDOW = 3 (not a power of two),
// narrow fields, a reset first, then any looks, holds, writes and clears.  make formal checks it to depth
// 16 from reset and by induction.
`default_nettype none
module formal_pf_step_cache (
    input wire       clk,
    input wire       rst,
    input wire       clear,
    input wire       look,
    input wire [5:0] look_num,
    input wire [3:0] look_req,
    input wire       hold,
    input wire       wr,
    input wire [5:0] wr_num,
    input wire [3:0] wr_req,
    input wire [7:0] wr_pay
);
    wire       hit, same;
    wire [7:0] pay;
    pf_step_cache #(.WINDOW(3), .NW(6), .QW(4), .PW(8)) dut (
        .clk(clk), .rst(rst), .clear(clear), .look(look), .look_num(look_num), .look_req(look_req),
        .hold(hold), .hit(hit), .same(same), .wr(wr), .wr_num(wr_num), .wr_req(wr_req), .wr_pay(wr_pay),
        .pay(pay));
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
endmodule
