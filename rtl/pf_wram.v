// A sub-filter's weight memory: M weights seen as NB banks (weight a in bank a % NB at a / NB), one write
// port (the importance unit writes one weight a cycle), one registered read port per bank (the
// resampler's two-step merge reads two neighbouring weights a cycle, one from each bank).  Either way it
// is one block RAM: NB = 1 a write and a read port (pf_ram_dp), NB = 2 a write-or-read port and a read
// port (pf_ram_tdp), the writes and the two-step reads falling in different phases of an iteration.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_wram #(
    parameter M  = 32,
    parameter NB = 1                        // banks: 1 or 2
) (
    input  wire                          clk,
    input  wire                          we,
    input  wire [$clog2(M)-1:0]          waddr,
    input  wire [15:0]                   wdata,
    input  wire [NB*($clog2(M)-NB+1)-1:0] raddr,   // bank b's address at [BW*b +: BW]
    output wire [NB*16-1:0]              rdata     // bank b's word at [16*b +: 16], one cycle later
);

    localparam AW = $clog2(M);                     // address of a weight
    localparam LB = NB - 1;                        // its bits that pick the bank (NB is 1 or 2)
    localparam BW = AW - LB;                       // address width inside a bank

    generate
        if (NB != 1 && NB != 2) begin : g_bad_nb
            pf_wram_parameter_error_NB_must_be_1_or_2 u_err ();
        end
        if (NB == 1) begin : g_one
            pf_ram_dp #(.W(16), .D(M), .AW(AW), .BLOCK(1)) u_ram (
                .clk(clk), .we(we), .waddr(waddr), .wdata(wdata), .re(1'b1), .raddr(raddr), .rdata(rdata));
        end else begin : g_two
            // Both "banks" are one two-port block RAM: port A writes, or reads the even word of the pair,
            // port B reads the odd one (the importance unit and the resampler never use it in one phase).
            pf_ram_tdp #(.W(16), .D(M)) u_ram (
                .clk(clk), .a_we(we), .a_addr(we ? waddr : {raddr[0 +: BW], 1'b0}), .a_wdata(wdata),
                .a_rdata(rdata[0 +: 16]), .b_addr({raddr[BW +: BW], 1'b1}), .b_rdata(rdata[16 +: 16]));
        end
    endgenerate

endmodule

`resetall
