// Board wrapper for the Digilent Arty A7-100T (xc7a100tcsg324-1): the 100 MHz
// clock, the USB-UART, the reset button (ck_rst, active low) and 4 LEDs:
// LD4..LD6 the last max sector, LD7 a heartbeat (blinking twice a period while no run is started).
// constraints/arty_a7_100t.xdc.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module arty_a7_100t_top #(
    parameter N            = 256,
    parameter K            = 8,
    parameter MERGE        = 1,            // the resampler's merge steps a cycle: 1 or 2 (pf_bank)
    parameter DIMS         = 2,            // 2, or 3: the 3D bank of docs/spec.md section 17
    parameter RESET_HOLD_W = 16,           // the reset lasts 2^RESET_HOLD_W cycles after the button
    parameter MHZ          = 100,          // the design's clock: the oscillator, or an MMCM's (xc7_clock)
    // The USB-UART's rate: 4 Mbaud at 100 MHz (the FT2232H's 12 MHz / 3 and 25 clocks a bit, both exact), 3 Mbaud
    // at an MMCM's clock (12 MHz / 4, within pf_board's 2 % at every clock from 50 to 100 MHz; 4 Mbaud is 2.2 %
    // off at 90)
    parameter BAUD         = MHZ == 100 ? 4000000 : 3000000,
    parameter MIN_CLKS     = 16            // pf_board's fewest clocks a bit (make gatesim's netlist takes 4)
) (
    input  wire       CLK100MHZ,
    input  wire       ck_rst,          // active low
    input  wire       uart_txd_in,     // from the USB-UART: the FPGA's RX
    output wire       uart_rxd_out,    // to the USB-UART: the FPGA's TX
    output wire [3:0] led
);

    wire       clk, locked, heartbeat;
    /* verilator lint_off UNUSEDSIGNAL */
    wire       started;                // no LED of its own: the heartbeat shows it (IDLE_BLINK)
    /* verilator lint_on UNUSEDSIGNAL */
    wire [2:0] max_sector;

    xc7_clock #(.MHZ(MHZ)) u_clk (.clk_100mhz(CLK100MHZ), .clk(clk), .locked(locked));

    pf_board #(.N(N), .K(K), .MERGE(MERGE), .DIMS(DIMS), .BAUD(BAUD), .RESET_HOLD_W(RESET_HOLD_W),
               .CLOCK_HZ(MHZ * 1000000), .IDLE_BLINK(1), .MIN_CLKS(MIN_CLKS)) u_board (
        .clk(clk), .locked(locked), .btn_n(ck_rst), .uart_rxd(uart_txd_in), .uart_txd(uart_rxd_out),
        .started(started), .max_sector(max_sector), .heartbeat(heartbeat));

    assign led = {heartbeat, max_sector};

endmodule

`resetall
