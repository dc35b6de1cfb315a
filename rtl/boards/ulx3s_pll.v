// ECP5 PLL for the ULX3S: the board's 25 MHz oscillator to the design's clock.
// The divisors are parameters, always given by ulx3s_top (its defaults are the
// board's clock; `make bitstream BOARD=ulx3s MHZ=` computes them with
// yowasp-ecppll).  Output = 25 MHz / CLKI_DIV * CLKFB_DIV; VCO = output * CLKOP_DIV.
// The defaults here are `yowasp-ecppll -i 25 -o 100`'s.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module ulx3s_pll #(
    parameter CLKI_DIV     = 1,
    parameter CLKFB_DIV    = 4,
    parameter CLKOP_DIV    = 6,
    parameter CLKOP_CPHASE = 2
) (
    input  wire clk_in,                    // 25 MHz
    output wire clk_out,
    output wire locked
);

    wire clkos, clkos2, clkos3, intlock, refclk, clkintfb;   // the PLL's outputs this design does not use

    (* FREQUENCY_PIN_CLKI = "25" *)
    (* ICP_CURRENT = "12" *) (* LPF_RESISTOR = "8" *) (* MFG_ENABLE_FILTEROPAMP = "1" *) (* MFG_GMCREF_SEL = "2" *)
    EHXPLLL #(
        .PLLRST_ENA("DISABLED"), .INTFB_WAKE("DISABLED"), .STDBY_ENABLE("DISABLED"), .DPHASE_SOURCE("DISABLED"),
        .OUTDIVIDER_MUXA("DIVA"), .OUTDIVIDER_MUXB("DIVB"), .OUTDIVIDER_MUXC("DIVC"), .OUTDIVIDER_MUXD("DIVD"),
        .CLKI_DIV(CLKI_DIV), .CLKOP_ENABLE("ENABLED"), .CLKOP_DIV(CLKOP_DIV), .CLKOP_CPHASE(CLKOP_CPHASE),
        .CLKOP_FPHASE(0), .FEEDBK_PATH("CLKOP"), .CLKFB_DIV(CLKFB_DIV)
    ) u_pll (
        .RST(1'b0), .STDBY(1'b0), .CLKI(clk_in), .CLKOP(clk_out), .CLKFB(clk_out), .CLKINTFB(clkintfb),
        .PHASESEL0(1'b0), .PHASESEL1(1'b0), .PHASEDIR(1'b1), .PHASESTEP(1'b1), .PHASELOADREG(1'b1),
        .PLLWAKESYNC(1'b0), .ENCLKOP(1'b0), .ENCLKOS(1'b0), .ENCLKOS2(1'b0), .ENCLKOS3(1'b0), .LOCK(locked),
        .CLKOS(clkos), .CLKOS2(clkos2), .CLKOS3(clkos3), .INTLOCK(intlock), .REFCLK(refclk)
    );

    wire unused_ok = &{1'b0, clkos, clkos2, clkos3, intlock, refclk, clkintfb};

endmodule

`resetall
