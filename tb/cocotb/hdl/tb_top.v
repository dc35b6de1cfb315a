// Test wrapper: the whole device (rtl/top.v) with the host's UART in HDL on its
// pins (tb_uart_tx drives uart_rxd, tb_uart_rx listens on uart_txd).  The
// testbench speaks bytes, not bits, so it costs the simulator a trigger per
// byte instead of one per bit.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_top #(
    parameter N            = 256,
    parameter K            = 8,
    parameter MERGE        = 1,
    parameter CLKS_PER_BIT = 4,
    parameter WINDOW       = 4,
    parameter DIMS         = 2,
    parameter HOST_CLKS_PER_BIT = CLKS_PER_BIT   // the host's bit time, to test a rate mismatch
) (
    input  wire       clk,
    input  wire       rst,
    input  wire [7:0] h_tx_data,           // host -> device bytes
    input  wire       h_tx_valid,
    input  wire       h_tx_bad_stop,       // the byte written now goes out with a low stop bit
    output wire       h_tx_ready,
    output wire       h_tx_idle,           // every byte written has left on uart_rxd
    output wire [7:0] h_rx_data,           // device -> host bytes, one clock each
    output wire       h_rx_valid,
    output wire       h_rx_framing_error,
    output wire       uart_rxd,
    output wire       uart_txd,
    output wire       started,
    output wire [2:0] max_sector
);

    tb_uart_tx #(.CLKS_PER_BIT(HOST_CLKS_PER_BIT)) u_host_tx (
        .clk(clk), .rst(rst), .s_data(h_tx_data), .s_bad_stop(h_tx_bad_stop), .s_valid(h_tx_valid), .s_ready(h_tx_ready),
        .txd(uart_rxd), .idle(h_tx_idle));

    top #(.N(N), .K(K), .MERGE(MERGE), .DIMS(DIMS), .CLOCK_HZ(100000000), .CLKS_PER_BIT(CLKS_PER_BIT), .WINDOW(WINDOW)) u_dut (
        .clk(clk), .rst(rst), .uart_rxd(uart_rxd), .uart_txd(uart_txd), .started(started),
        .max_sector(max_sector));

    tb_uart_rx #(.CLKS_PER_BIT(HOST_CLKS_PER_BIT)) u_host_rx (
        .clk(clk), .rst(rst), .rxd(uart_txd), .m_data(h_rx_data), .m_valid(h_rx_valid),
        .framing_error(h_rx_framing_error));

endmodule

`resetall
