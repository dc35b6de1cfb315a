// A memory of D words in NB banks (word a in bank a % NB at a / NB) that takes up to NB writes a cycle
// to neighbouring addresses (request a, then b), so never two to one bank; one registered read port
// over all of it.  The two-step merge's IndR (pf_resample, NB = 2); NB = 1 is one pf_ram_dp
// and request b is never made.  Writes land one cycle after the request (registered, as pf_resample's
// IndR writes always did).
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

    reg  [NB-1:0]    we;
    reg  [NB*BW-1:0] waddr;
    reg  [NB*W-1:0]  wdata;
    wire [NB*W-1:0]  q;
    integer          b;
    always @(posedge clk) begin
        for (b = 0; b < NB; b = b + 1) begin
            we[b] <= 1'b0;
            if (a_we && (NB == 1 || a_addr[0] == b[0])) begin
                we[b]             <= 1'b1;
                waddr[BW*b +: BW] <= a_addr[AW-1:LB];
                wdata[W*b +: W]   <= a_wdata;
            end else if (b_we && (NB == 1 || b_addr[0] == b[0])) begin
                we[b]             <= 1'b1;
                waddr[BW*b +: BW] <= b_addr[AW-1:LB];
                wdata[W*b +: W]   <= b_wdata;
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
