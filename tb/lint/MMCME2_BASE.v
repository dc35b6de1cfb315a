// Lint-only stand-in for the Xilinx 7-series MMCM primitive (Vivado's unisim library has the real one):
// the ports used by rtl/boards/xc7_clock.v, so that Verilator can lint it.  Not a model: the output clock
// is the input clock.
`resetall
`timescale 1ns / 1ps
`default_nettype none

/* verilator lint_off UNUSEDPARAM */
/* verilator lint_off UNUSEDSIGNAL */
module MMCME2_BASE #(
    parameter CLKIN1_PERIOD = 10, parameter DIVCLK_DIVIDE = 1, parameter CLKFBOUT_MULT_F = 10,
    parameter CLKOUT0_DIVIDE_F = 10
) (
    input  wire CLKIN1, input wire CLKFBIN, input wire RST, input wire PWRDWN,
    output wire CLKFBOUT, output wire CLKOUT0, output wire LOCKED
);
    assign CLKFBOUT = CLKIN1;
    assign CLKOUT0  = CLKIN1;
    assign LOCKED   = 1'b1;
endmodule
/* verilator lint_on UNUSEDSIGNAL */
/* verilator lint_on UNUSEDPARAM */

`resetall
