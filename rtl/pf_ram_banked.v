// A memory of D words in NB banks (word a in bank a % NB at a / NB) that takes up to NB writes a cycle
// to neighbouring addresses (request a, then b), so never two to one bank; one registered read port
// over all of it.  The two-step merge's IndR (pf_resample, NB = 2); NB = 1 is one pf_ram_dp
// and request b is never made.  A write lands NB cycles after its request (the memory's write port is
// registered): with NB = 2 the requests are registered as they come, then steered to their banks, so that
// the requester's logic and the banks' write ports are a register apart (timing: at N = 1024, K = 8 the
// steering of request b, whose enable comes from the merge's second decision, crossed the chip from the
// merge's adders to the block RAM's column, 9.6 ns of routing).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_ram_banked #(
    parameter W  = 8,                       // data width
    parameter D  = 32,                      // depth, a multiple of NB
    parameter NB = 1                        // banks: 1 or 2
) (
    input  wire                 clk,
    input  wire                 a_we,
    input  wire [$clog2(D)-1:0] a_addr,
    input  wire [W-1:0]         a_wdata,
    input  wire                 b_we,       // with NB = 2 only, to a_addr + 1 when a_we
    input  wire [$clog2(D)-1:0] b_addr,
    input  wire [W-1:0]         b_wdata,
    input  wire [$clog2(D)-1:0] raddr,
    output wire [W-1:0]         rdata       // one cycle later
);

    localparam AW = $clog2(D);
    localparam LB = NB - 1;                 // address bits that pick the bank
    localparam BW = AW - LB;                // address width inside a bank

    generate
        if (NB != 1 && NB != 2) begin : g_bad_nb
            pf_ram_banked_parameter_error_NB_must_be_1_or_2 u_err ();
        end
    endgenerate

    // The requests as the steering sees them: as they come (NB = 1), registered (NB = 2).
    wire          qa_we, qb_we;
    wire [AW-1:0] qa_addr, qb_addr;
    wire [W-1:0]  qa_wdata, qb_wdata;
    generate
        if (NB == 1) begin : g_req1
            assign qa_we = a_we; assign qa_addr = a_addr; assign qa_wdata = a_wdata;
            assign qb_we = 1'b0; assign qb_addr = b_addr; assign qb_wdata = b_wdata;
            wire unused_b = &{1'b0, b_we, b_addr, b_wdata};
        end else begin : g_req2
            reg          ra_we, rb_we;
            reg [AW-1:0] ra_addr, rb_addr;
            reg [W-1:0]  ra_wdata, rb_wdata;
            always @(posedge clk) begin
                ra_we <= a_we; ra_addr <= a_addr; ra_wdata <= a_wdata;
                rb_we <= b_we; rb_addr <= b_addr; rb_wdata <= b_wdata;
            end
            assign qa_we = ra_we; assign qa_addr = ra_addr; assign qa_wdata = ra_wdata;
            assign qb_we = rb_we; assign qb_addr = rb_addr; assign qb_wdata = rb_wdata;
        end
    endgenerate

    reg  [NB-1:0]    we;
    reg  [NB*BW-1:0] waddr;
    reg  [NB*W-1:0]  wdata;
    wire [NB*W-1:0]  q;
    integer          b;
    always @(posedge clk) begin
        for (b = 0; b < NB; b = b + 1) begin
            we[b] <= 1'b0;
            if (qa_we && (NB == 1 || qa_addr[0] == b[0])) begin
                we[b]             <= 1'b1;
                waddr[BW*b +: BW] <= qa_addr[AW-1:LB];
                wdata[W*b +: W]   <= qa_wdata;
            end else if (qb_we && (NB == 1 || qb_addr[0] == b[0])) begin
                we[b]             <= 1'b1;
                waddr[BW*b +: BW] <= qb_addr[AW-1:LB];
                wdata[W*b +: W]   <= qb_wdata;
            end
        end
    end

    genvar g;
    generate
        for (g = 0; g < NB; g = g + 1) begin : g_bank
            pf_ram_dp #(.W(W), .D(D / NB)) u_ram (
                .clk(clk), .we(we[g]), .waddr(waddr[BW*g +: BW]), .wdata(wdata[W*g +: W]),
                .re(1'b1), .raddr(raddr[AW-1:LB]), .rdata(q[W*g +: W]));
        end
        if (NB == 1) begin : g_q1
            assign rdata = q;
        end else begin : g_q2
            reg sel;                        // the bank of the word being read
            always @(posedge clk) begin
                sel <= raddr[0];
            end
            assign rdata = sel ? q[W +: W] : q[0 +: W];
        end
    endgenerate

endmodule

`resetall
