// Board wrapper for the Digilent Arty A7-100T (xc7a100tcsg324-1): the 100 MHz
// clock, the USB-UART, the reset button (ck_rst, active low) and 4 LEDs:
// LD4..LD6 the last max sector, LD7 a heartbeat.  constraints/arty_a7_100t.xdc.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module arty_a7_100t_top #(
    parameter N            = 256,
    parameter K            = 8,
    parameter MERGE        = 1,            // the resampler's merge steps a cycle: 1 or 2 (pf_bank)
    parameter DIMS         = 2,            // 2, or 3: the 3D bank of docs/spec.md section 17
    parameter BAUD         = 115200,
    parameter RESET_HOLD_W = 16,           // the reset lasts 2^RESET_HOLD_W cycles after the button
    parameter MHZ          = 100           // the design's clock: the oscillator, or an MMCM's (xc7_clock)
) (
    input  wire       CLK100MHZ,
    input  wire       ck_rst,          // active low
    input  wire       uart_txd_in,     // from the USB-UART: the FPGA's RX
    output wire       uart_rxd_out,    // to the USB-UART: the FPGA's TX
    output wire [3:0] led
);

    wire       clk, locked, rst;
    wire       started;
    wire [2:0] max_sector;
    reg  [26:0] beat;

    xc7_clock #(.MHZ(MHZ)) u_clk (.clk_100mhz(CLK100MHZ), .clk(clk), .locked(locked));

    pf_reset_sync #(.HOLD_W(RESET_HOLD_W)) u_rst (.clk(clk), .btn_n(locked & ck_rst), .rst(rst));

    top #(.N(N), .K(K), .MERGE(MERGE), .DIMS(DIMS), .CLOCK_HZ(MHZ * 1000000), .BAUD(BAUD)) u_top (
        .clk(clk), .rst(rst), .uart_rxd(uart_txd_in), .uart_txd(uart_rxd_out),
        .started(started), .max_sector(max_sector));

    always @(posedge clk) begin
        if (rst) beat <= 27'd0;
        else     beat <= beat + 1'b1;
    end

    assign led = {beat[26] & (started | beat[24]), max_sector};

endmodule

`resetall
