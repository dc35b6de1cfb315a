// Board wrapper for the Digilent Nexys Video (xc7a200tsbg484-1): the 100 MHz
// clock, the USB-UART, the CPU reset button (cpu_resetn, active low) and 8
// LEDs: LD0..LD2 the last max sector, LD3 a run is started, LD7 a heartbeat.
// constraints/nexys_video.xdc.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module nexys_video_top #(
    parameter N            = 256,
    parameter K            = 8,
    parameter MERGE        = 1,            // the resampler's merge steps a cycle: 1 or 2 (pf_bank)
    parameter DIMS         = 2,            // 2, or 3: the 3D bank of docs/spec.md section 17
    parameter RESET_HOLD_W = 16,           // the reset lasts 2^RESET_HOLD_W cycles after the button
    parameter MHZ          = 100,          // the design's clock: the oscillator, or an MMCM's (xc7_clock)
    // The USB-UART's rate: 4 Mbaud at 100 MHz (the FT2232H's 12 MHz / 3 and 25 clocks a bit, both exact), 3 Mbaud
    // at an MMCM's clock (12 MHz / 4, within pf_board's 2 % at every clock from 50 to 100 MHz; 4 Mbaud is 2.2 %
    // off at 90)
    parameter BAUD         = MHZ == 100 ? 4000000 : 3000000
) (
    input  wire       sysclk,
    input  wire       cpu_resetn,      // active low
    input  wire       uart_tx_in,      // from the USB-UART: the FPGA's RX
    output wire       uart_rx_out,     // to the USB-UART: the FPGA's TX
    output wire [7:0] led
);

    wire       clk, locked, started, heartbeat;
    wire [2:0] max_sector;

    xc7_clock #(.MHZ(MHZ)) u_clk (.clk_100mhz(sysclk), .clk(clk), .locked(locked));

    pf_board #(.N(N), .K(K), .MERGE(MERGE), .DIMS(DIMS), .BAUD(BAUD), .RESET_HOLD_W(RESET_HOLD_W),
               .CLOCK_HZ(MHZ * 1000000)) u_board (
        .clk(clk), .locked(locked), .btn_n(cpu_resetn), .uart_rxd(uart_tx_in), .uart_txd(uart_rx_out),
        .started(started), .max_sector(max_sector), .heartbeat(heartbeat));

    assign led = {heartbeat, 3'b000, started, max_sector};

endmodule

`resetall
