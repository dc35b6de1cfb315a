// Formal harness (yosys-smtbmc): pf_trust's distrusted word is the one spec section 18 defines from two runs
// per sensor.  The spec's runs and the properties against them live in rtl/pf_trust.v (`ifdef
// FORMAL_PF_TRUST); this file is their environment: 8 sensors, a reset first, then any starts, steps, words
// and thresholds.  make formal checks it from reset to the job's depth (bounded).
`default_nettype none
module formal_pf_trust (
    input wire       clk,
    input wire       rst,
    input wire       start,
    input wire       take,
    input wire [7:0] z,
    input wire [7:0] cfg_on,
    input wire [7:0] cfg_off
);
    wire [7:0] distrust;
    pf_trust #(.NS(8)) dut (
        .clk(clk), .rst(rst), .start(start), .take(take), .z(z), .cfg_on(cfg_on), .cfg_off(cfg_off),
        .distrust(distrust));
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
endmodule
