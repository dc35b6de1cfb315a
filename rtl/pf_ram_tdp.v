// Block RAM with two ports: port A writes or reads, port B reads; both reads registered, port A's
// read-first (a read in the cycle of a write gives the old word).  The two-step merge's weight memory
// (pf_wram, MERGE = 2): written by the importance unit through port A, read two words a cycle by the
// resampler through both ports, never both in one phase, so one block RAM (an 18 kb one on the
// Artix-7, a DP16KD on the ECP5) instead of two banks of one each.
//
// No read ever meets a write to the same word in the same cycle (port A's read word is not used while
// it writes; port B reads only while nothing writes), so the memory is marked no_rw_check: without it,
// yosys's ECP5 mapper keeps Verilog's read-old-word behaviour across the two ports by building a copy
// of the memory per read port (two DP16KD cells per weight memory, found by the fmax-vs-k sweep).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_ram_tdp #(
    parameter W = 16,                     // data width
    parameter D = 32                      // depth
) (
    input  wire                 clk,
    input  wire                 a_we,
    input  wire [$clog2(D)-1:0] a_addr,
    input  wire [W-1:0]         a_wdata,
    output reg  [W-1:0]         a_rdata,
    input  wire [$clog2(D)-1:0] b_addr,
    output reg  [W-1:0]         b_rdata
);

    (* ram_style = "block", no_rw_check *) reg [W-1:0] mem [0:D-1];

    always @(posedge clk) begin
        if (a_we) begin
            mem[a_addr] <= a_wdata;
        end
        a_rdata <= mem[a_addr];
    end

    always @(posedge clk) begin
        b_rdata <= mem[b_addr];
    end

endmodule

`resetall
