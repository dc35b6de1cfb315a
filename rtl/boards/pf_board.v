// What every board wrapper holds: the button's reset (held until the clock is locked), the device (top)
// on the USB-UART's pins, and a heartbeat counter for the LEDs.  A wrapper adds its clock, its pins'
// polarity and its LED mapping.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_board #(
    parameter N            = 256,
    parameter K            = 8,
    parameter MERGE        = 1,            // the resampler's merge steps a cycle: 1 or 2 (pf_bank)
    parameter DIMS         = 2,            // 2, or 3: the 3D bank of docs/spec.md section 17
    parameter BAUD         = 115200,
    parameter RESET_HOLD_W = 16,           // the reset lasts 2^RESET_HOLD_W cycles after the button
    parameter CLOCK_HZ     = 100000000,    // clk's frequency: the UART's divider, what IDENTIFY reports
    parameter IDLE_BLINK   = 0             // 1: the heartbeat blinks twice a period while no run is started
                                           // (a board with no LED to spare for `started`)
) (
    input  wire       clk,
    input  wire       locked,              // clk is stable (a PLL's or MMCM's lock; 1 for an oscillator)
    input  wire       btn_n,               // the reset button, active low, asynchronous
    input  wire       uart_rxd,            // from the USB-UART
    output wire       uart_txd,            // to the USB-UART
    output wire       started,             // a run is active
    output wire [2:0] max_sector,          // of the last step
    output wire       heartbeat            // on for half of every 2^27 cycles (1.34 s at 100 MHz)
);

    wire        rst;
    reg  [26:0] beat;

    pf_reset_sync #(.HOLD_W(RESET_HOLD_W)) u_rst (.clk(clk), .btn_n(locked & btn_n), .rst(rst));

    top #(.N(N), .K(K), .MERGE(MERGE), .DIMS(DIMS), .CLOCK_HZ(CLOCK_HZ), .BAUD(BAUD)) u_top (
        .clk(clk), .rst(rst), .uart_rxd(uart_rxd), .uart_txd(uart_txd),
        .started(started), .max_sector(max_sector));

    always @(posedge clk) begin
        if (rst) beat <= 27'd0;
        else     beat <= beat + 1'b1;
    end
    assign heartbeat = beat[26] & (started | beat[24] | (IDLE_BLINK == 0));

endmodule

`resetall
