// Test wrapper: the Arty A7 board top as yosys maps it (a gate-level netlist of
// Xilinx primitives, simulated from yosys's cells_sim.v), with the host's UART
// in HDL on its USB-UART pins and the reset button driven by the testbench.
// The netlist was synthesized with BAUD = 100 MHz / CLKS_PER_BIT (built with
// -DGATES); without GATES the same wrapper runs the board top's source, the
// control that tells a netlist's defect from the testbench's.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_arty_gates #(
    parameter CLKS_PER_BIT = 4,
    // What the netlist was synthesized with (its parameters are constants now): for the testbench.
    parameter N            = 16,
    parameter K            = 2,
    parameter RESET_HOLD_W = 4
) (
    input  wire       clk,
    input  wire       rst,                 // the reset button, pressed while high
    input  wire [7:0] h_tx_data,
    input  wire       h_tx_valid,
    input  wire       h_tx_bad_stop,       // the byte written now goes out with a low stop bit
    output wire       h_tx_ready,
    output wire       h_tx_idle,
    output wire [7:0] h_rx_data,
    output wire       h_rx_valid,
    output wire       h_rx_framing_error,
    output wire       uart_rxd,
    output wire       uart_txd,
    output wire [3:0] led
);

    tb_uart_tx #(.CLKS_PER_BIT(CLKS_PER_BIT)) u_host_tx (
        .clk(clk), .rst(rst), .s_data(h_tx_data), .s_bad_stop(h_tx_bad_stop), .s_valid(h_tx_valid),
        .s_ready(h_tx_ready),
        .txd(uart_rxd), .idle(h_tx_idle));

`ifdef GATES
    arty_a7_100t_top u_board (              // the netlist: its parameters are constants now
`else
    arty_a7_100t_top #(.N(N), .K(K), .BAUD(100000000 / CLKS_PER_BIT), .MIN_CLKS(4), .RESET_HOLD_W(RESET_HOLD_W)) u_board (
`endif
        .CLK100MHZ(clk), .ck_rst(!rst), .uart_txd_in(uart_rxd), .uart_rxd_out(uart_txd), .led(led));

    tb_uart_rx #(.CLKS_PER_BIT(CLKS_PER_BIT)) u_host_rx (
        .clk(clk), .rst(rst), .rxd(uart_txd), .m_data(h_rx_data), .m_valid(h_rx_valid),
        .framing_error(h_rx_framing_error));

endmodule

`resetall
