// Lint-only stand-in for the Xilinx global clock buffer (Vivado's unisim library has the real one).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module BUFG (
    input  wire I,
    output wire O
);
    assign O = I;
endmodule

`resetall
