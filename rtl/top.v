// The whole device: UART (8N1, CLKS_PER_BIT cycles per bit) around pf_link,
// which holds the frame logic, the command handler and the filter bank.
// Synchronous active-high reset; the board wrappers drive it from a button.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module top #(
    parameter N            = 256,
    parameter K            = 8,
    parameter MERGE        = 1,             // the resampler's merge steps a cycle: 1 or 2 (pf_bank)
    parameter CLOCK_HZ     = 100000000,
    parameter BAUD         = 115200,
    parameter CLKS_PER_BIT = CLOCK_HZ / BAUD,
    parameter WINDOW       = 4,
    parameter BUILD_ID     = 0,
    parameter DIMS         = 2              // the bank's dimensions: 2, or 3 (docs/spec.md section 17)
) (
    input  wire       clk,
    input  wire       rst,
    input  wire       uart_rxd,            // from the host (asynchronous)
    output wire       uart_txd,            // to the host
    output wire       started,             // a run is active
    output wire [2:0] max_sector           // of the last step, for LEDs
);

    wire       rx_valid, rx_ready, rx_stop_err, tx_valid, tx_ready;
    wire [7:0] rx_data, tx_data;

    uart_rx #(.CLKS_PER_BIT(CLKS_PER_BIT)) u_uart_rx (
        .clk(clk), .rst(rst), .rxd(uart_rxd), .m_valid(rx_valid), .m_data(rx_data),
        .m_stop_err(rx_stop_err));

    pf_link #(.N(N), .K(K), .MERGE(MERGE), .WINDOW(WINDOW), .CLOCK_HZ(CLOCK_HZ), .CLKS_PER_BIT(CLKS_PER_BIT),
              .BUILD_ID(BUILD_ID), .DIMS(DIMS)) u_link (
        .clk(clk), .rst(rst),
        .s_rx_valid(rx_valid), .s_rx_ready(rx_ready), .s_rx_data(rx_data), .s_rx_stop_err(rx_stop_err),
        .m_tx_valid(tx_valid), .m_tx_ready(tx_ready), .m_tx_data(tx_data),
        .started(started), .max_sector(max_sector));

    uart_tx #(.CLKS_PER_BIT(CLKS_PER_BIT)) u_uart_tx (
        .clk(clk), .rst(rst), .s_valid(tx_valid), .s_ready(tx_ready), .s_data(tx_data), .txd(uart_txd));

    // The UART cannot wait: a byte that finds the FIFO full is counted by pf_link as an overrun.
    wire unused_ok = &{1'b0, rx_ready};

endmodule

`resetall
