// Simple dual-port RAM: one write port, one registered read port.
// Written in the pattern synthesis maps to block RAM (or LUT RAM when small).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_ram_dp #(
    parameter W  = 16,          // data width
    parameter D  = 32,          // depth
    parameter BLOCK = 0         // 1: ask synthesis for block RAM (ram_style "block")
) (
    input  wire          clk,
    input  wire          we,
    input  wire [$clog2(D)-1:0] waddr,     // the address width follows from the depth
    input  wire [W-1:0]  wdata,
    input  wire          re,
    input  wire [$clog2(D)-1:0] raddr,
    output reg  [W-1:0]  rdata
);

    // Verilog-2005 attributes take only literal values, so the two styles are
    // two copies of the same memory, one of them marked.
    generate
        if (BLOCK != 0) begin : g_block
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
