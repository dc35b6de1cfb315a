// Simple dual-port RAM: one write port, one registered read port.
// Written in the pattern synthesis maps to block RAM (or LUT RAM when small).  A read in the cycle of a
// write to the same word gives the old word; a block RAM's two ports do not promise that, so synthesis
// adds an address compare and a bypass in front of the read register (yosys on the ECP5 does).  BLOCK = 2
// is for a memory whose owner never reads a word in the cycle it is written: it is marked no_rw_check,
// and the compare and bypass go (the weight memory, written in phase A and read in phase B).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_ram_dp #(
    parameter W  = 16,          // data width
    parameter D  = 32,          // depth
    parameter BLOCK = 0         // 1: ask synthesis for block RAM (ram_style "block"); 2: the same, and no
                                // read ever meets a write to its word (no_rw_check)
) (
    input  wire          clk,
    input  wire          we,
    input  wire [$clog2(D)-1:0] waddr,     // the address width follows from the depth
    input  wire [W-1:0]  wdata,
    input  wire          re,
    input  wire [$clog2(D)-1:0] raddr,
    output reg  [W-1:0]  rdata
);

    // Verilog-2005 attributes take only literal values, so the three styles are
    // three copies of the same memory, two of them marked.
    generate
        if (BLOCK < 0 || BLOCK > 2) begin : g_bad_block
            pf_ram_dp_parameter_error_BLOCK_must_be_0_1_or_2 u_err ();
        end
        if (BLOCK == 2) begin : g_block_nrw
            (* ram_style = "block", no_rw_check *) reg [W-1:0] mem [0:D-1];
            always @(posedge clk) begin
                if (we) begin
                    mem[waddr] <= wdata;
                end
            end
            always @(posedge clk) begin
                if (re) begin
                    rdata <= mem[raddr];
                end
            end
        end else if (BLOCK == 1) begin : g_block
            (* ram_style = "block" *) reg [W-1:0] mem [0:D-1];
            always @(posedge clk) begin
                if (we) begin
                    mem[waddr] <= wdata;
                end
            end
            always @(posedge clk) begin
                if (re) begin
                    rdata <= mem[raddr];
                end
            end
        end else begin : g_auto
            reg [W-1:0] mem [0:D-1];
            always @(posedge clk) begin
                if (we) begin
                    mem[waddr] <= wdata;
                end
            end
            always @(posedge clk) begin
                if (re) begin
                    rdata <= mem[raddr];
                end
            end
        end
    endgenerate

endmodule

`resetall
