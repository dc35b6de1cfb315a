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
    parameter BAUD         = 115200,       // the UART's rate: CLKS_PER_BIT below, at least 16 and within 2 %
    parameter RESET_HOLD_W = 16,           // the reset lasts 2^RESET_HOLD_W cycles after the button
    parameter CLOCK_HZ     = 100000000,    // clk's frequency: the UART's divider, what IDENTIFY reports
    parameter IDLE_BLINK   = 0,            // 1: the heartbeat blinks twice a period while no run is started
                                           // (a board with no LED to spare for `started`)
    parameter MIN_CLKS     = 16            // the fewest clocks a bit the build takes: 16 on a board (below);
                                           // a simulation whose far end keeps time exactly may take 4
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

    // The UART's divider: CLOCK_HZ / BAUD to the nearest clock.  uart_rx takes a far end within 3 % of its own
    // bit time from 16 clocks a bit on (make formal's uart_rate, tests/test_rtl_link_blocks.py's rate errors);
    // the design's own rate may be at most 2 % off BAUD, leaving 1 % for the USB bridge's divider.
    localparam integer CLKS_PER_BIT = (CLOCK_HZ + BAUD / 2) / BAUD;
    localparam [63:0]  LINE_HZ      = 64'd1 * CLKS_PER_BIT * BAUD;   // CLKS_PER_BIT's rate times it
    localparam [63:0]  CLOCK_HZ64   = 64'd1 * CLOCK_HZ;
    localparam [63:0]  RATE_OFF     = CLOCK_HZ64 > LINE_HZ ? CLOCK_HZ64 - LINE_HZ : LINE_HZ - CLOCK_HZ64;
    generate
        if (CLKS_PER_BIT < MIN_CLKS || MIN_CLKS < 4) begin : g_bad_baud_fast
            pf_board_parameter_error_BAUD_leaves_fewer_than_MIN_CLKS_clocks_a_bit u_err ();
        end
        if (RATE_OFF * 64'd50 > LINE_HZ) begin : g_bad_baud_off
            pf_board_parameter_error_CLOCK_HZ_makes_BAUD_only_more_than_2_percent_off u_err ();
        end
    endgenerate

    wire        rst;
    reg  [26:0] beat;

    pf_reset_sync #(.HOLD_W(RESET_HOLD_W)) u_rst (.clk(clk), .btn_n(locked & btn_n), .rst(rst));

    top #(.N(N), .K(K), .MERGE(MERGE), .DIMS(DIMS), .CLOCK_HZ(CLOCK_HZ), .BAUD(BAUD), .CLKS_PER_BIT(CLKS_PER_BIT)) u_top (
        .clk(clk), .rst(rst), .uart_rxd(uart_rxd), .uart_txd(uart_txd),
        .started(started), .max_sector(max_sector));

    always @(posedge clk) begin
        if (rst) beat <= 27'd0;
        else     beat <= beat + 1'b1;
    end
    assign heartbeat = beat[26] & (started | beat[24] | (IDLE_BLINK == 0));

endmodule

`resetall
