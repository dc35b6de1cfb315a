// The design's clock on the Artix-7 boards: the 100 MHz oscillator itself (MHZ = 100, the default), or
// an MMCM's output at MHZ (a whole number of MHz), for a Vivado run that misses timing at 100 MHz
// (`make bitstream BOARD=arty-a7-100t MHZ=90`).  The MMCM's divisors are chosen at elaboration: the
// first D = 1..4, M = 2..64 (O = 1..128 follows) with 100 * M / D in the VCO's 600..1200 MHz (speed grade -1)
// and 100 * M / (D * O) = MHZ; a clock no divisors make stops elaboration.  locked stays low until the
// MMCM has locked (the board's reset waits for it).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module xc7_clock #(
    parameter MHZ = 100
) (
    input  wire clk_100mhz,
    output wire clk,
    output wire locked
);

    // {D, M, O} packed as 8 bits each; 0 when none fits.  For each D and M the only O that can fit is
    // 100 * M / (MHZ * D), so O is computed, not searched (a search over O made every synthesis of an
    // Artix-7 top spend seconds in this function).
    function [23:0] divisors;
        input integer mhz;
        integer d, m, o;
        begin
            divisors = 24'd0;
            for (d = 4; d >= 1; d = d - 1) begin
                for (m = 64; m >= 2; m = m - 1) begin
                    o = (mhz >= 1) ? (100 * m) / (mhz * d) : 0;
                    if (100 * m >= 600 * d && 100 * m <= 1200 * d && o >= 1 && o <= 128 && mhz * d * o == 100 * m) begin
                        divisors = {d[7:0], m[7:0], o[7:0]};        // the last found: the smallest d, then m
                    end
                end
            end
        end
    endfunction

    localparam [23:0] DIV = divisors(MHZ);
    localparam integer DIV_D = {24'd0, DIV[23:16]};
    localparam integer DIV_M = {24'd0, DIV[15:8]};
    localparam integer DIV_O = {24'd0, DIV[7:0]};

    generate
        if (MHZ == 100) begin : g_direct
            assign clk    = clk_100mhz;
            assign locked = 1'b1;
        end else if (MHZ < 5 || MHZ > 200 || DIV == 24'd0) begin : g_bad
            xc7_clock_parameter_error_no_MMCM_divisors_make_MHZ_from_100_MHz u_err ();
        end else begin : g_mmcm
            wire fb, clk_mmcm;
            MMCME2_BASE #(
                .CLKIN1_PERIOD(10),
                .DIVCLK_DIVIDE(DIV_D),
                .CLKFBOUT_MULT_F(DIV_M),
                .CLKOUT0_DIVIDE_F(DIV_O)
            ) u_mmcm (
                .CLKIN1(clk_100mhz), .CLKFBIN(fb), .CLKFBOUT(fb), .CLKOUT0(clk_mmcm), .LOCKED(locked),
                .RST(1'b0), .PWRDWN(1'b0)
            );
            BUFG u_bufg (.I(clk_mmcm), .O(clk));
        end
    endgenerate

endmodule

`resetall
