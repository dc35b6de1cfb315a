// A sub-filter's weight memory: M weights, one write port (the importance unit writes one weight a
// cycle) and NB registered read ports (the resampler's two-step merge reads two weights a cycle).  One
// block RAM either way: NB = 1 a write and a read port (pf_ram_dp), NB = 2 a write-or-read port and a
// read port (pf_ram_tdp), the writes and the two-port reads falling in different phases of an iteration.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_wram #(
    parameter M  = 32,
    parameter NB = 1                        // read ports: 1 or 2
) (
    input  wire                    clk,
    input  wire                    we,
    input  wire [$clog2(M)-1:0]    waddr,
    input  wire [15:0]             wdata,
    input  wire [NB*$clog2(M)-1:0] raddr,   // read port r's address at [AW*r +: AW]
    output wire [NB*16-1:0]        rdata    // its word at [16*r +: 16], one cycle later
);

    localparam AW = $clog2(M);

    generate
        if (NB != 1 && NB != 2) begin : g_bad_nb
            pf_wram_parameter_error_NB_must_be_1_or_2 u_err ();
        end
        if (NB == 1) begin : g_one
            // the importance unit writes in phase A, the resampler reads in phase B, the debug port while
            // idle: no read meets a write (BLOCK = 2, no read-during-write bypass)
            pf_ram_dp #(.W(16), .D(M), .BLOCK(2)) u_ram (
                .clk(clk), .we(we), .waddr(waddr), .wdata(wdata), .re(1'b1), .raddr(raddr), .rdata(rdata));
        end else begin : g_two
            // port A writes, or is read port 0; port B is read port 1
            pf_ram_tdp #(.W(16), .D(M)) u_ram (
                .clk(clk), .a_we(we), .a_addr(we ? waddr : raddr[0 +: AW]), .a_wdata(wdata),
                .a_rdata(rdata[0 +: 16]), .b_addr(raddr[AW +: AW]), .b_rdata(rdata[16 +: 16]));
        end
    endgenerate

endmodule

`resetall
