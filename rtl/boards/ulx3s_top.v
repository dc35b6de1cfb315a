// Board wrapper for the Radiona ULX3S (LFE5U-85F-6BG381C, open tools): the 25 MHz
// oscillator through a PLL to the design's clock, the FT231X USB-UART, FIRE1 as
// the reset button (active high; held in reset until the PLL locks), and the 8
// LEDs: LED0..LED2 the last max sector, LED3 a run is started, LED7 a heartbeat.
// constraints/ulx3s.lpf; `make bitstream BOARD=ulx3s`.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module ulx3s_top #(
    parameter N            = 256,
    parameter K            = 8,
    parameter MERGE        = 1,            // the resampler's merge steps a cycle: 1 or 2 (pf_bank)
    parameter DIMS         = 2,            // 2, or 3: the 3D bank of docs/spec.md section 17
    parameter BAUD         = 3000000,         // the USB-UART's rate (pf_board: at least 16 clocks a bit)
    parameter RESET_HOLD_W = 16,           // the reset lasts 2^RESET_HOLD_W cycles after the button
    // The design's clock: what the PLL makes of 25 MHz with the divisors below (yowasp-ecppll's).
    // 100 MHz here; `make bitstream BOARD=ulx3s` asks for the board's default clock for the shape
    // (host/pfhost/rtl/boards.py: what the README's builds meet in nextpnr on the ECP5-85F at speed
    // grade 6, `make timing`, docs/results.md section 8) and sets all five (`MHZ=...` for another).
    parameter CLOCK_HZ     = 100000000,
    parameter CLKI_DIV     = 1,
    parameter CLKFB_DIV    = 4,
    parameter CLKOP_DIV    = 6,
    parameter CLKOP_CPHASE = 2
) (
    input  wire       clk_25mhz,
    input  wire       btn_fire1,       // active high
    input  wire       ftdi_txd,        // from the USB-UART: the FPGA's RX
    output wire       ftdi_rxd,        // to the USB-UART: the FPGA's TX
    output wire [7:0] led
);

    // The PLL's output is 25 MHz x CLKFB_DIV / CLKI_DIV (feedback from CLKOP): CLOCK_HZ, which sets the
    // UART's divider and what IDENTIFY reports, must be that clock.
    localparam [63:0] PLL_HZ_X_DIV = 64'd25000000 * CLKFB_DIV;
    localparam [63:0] CLOCK_X_DIV  = 64'd1 * CLOCK_HZ * CLKI_DIV;
    generate
        if (PLL_HZ_X_DIV != CLOCK_X_DIV) begin : g_bad_clock
            ulx3s_top_parameter_error_CLOCK_HZ_is_not_25MHz_times_CLKFB_DIV_over_CLKI_DIV u_err ();
        end
    endgenerate

    wire       clk, locked, started, heartbeat;
    wire [2:0] max_sector;

    ulx3s_pll #(.CLKI_DIV(CLKI_DIV), .CLKFB_DIV(CLKFB_DIV), .CLKOP_DIV(CLKOP_DIV), .CLKOP_CPHASE(CLKOP_CPHASE))
        u_pll (.clk_in(clk_25mhz), .clk_out(clk), .locked(locked));

    pf_board #(.N(N), .K(K), .MERGE(MERGE), .DIMS(DIMS), .BAUD(BAUD), .RESET_HOLD_W(RESET_HOLD_W),
               .CLOCK_HZ(CLOCK_HZ)) u_board (
        .clk(clk), .locked(locked), .btn_n(~btn_fire1), .uart_rxd(ftdi_txd), .uart_txd(ftdi_rxd),
        .started(started), .max_sector(max_sector), .heartbeat(heartbeat));

    assign led = {heartbeat, 3'b000, started, max_sector};

endmodule

`resetall
