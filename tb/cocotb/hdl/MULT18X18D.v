// A simulation model of the part of Lattice's ECP5 MULT18X18D that rtl/pf_mul.v uses, written from
// the ECP5 sysDSP usage guide (FPGA-TN-02205): A and B (18 bits, signed when SIGNEDA/SIGNEDB),
// each with an input register on CLK0 or none, a product P (36 bits) with an output register on
// CLK0 or none, register enables CE0..CE3 chosen by REG_*_CE, synchronous resets RST0..RST3 chosen
// by REG_*_RST (to 0).  Anything else (the pipeline register, cascades, other clocks, the C input
// in use) stops the simulation with a message, so a test cannot pass on a configuration this model
// does not describe.  yosys has no behaviour for the cell (its ECP5 library declares it only).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module MULT18X18D #(
    parameter REG_INPUTA_CLK   = "NONE",
    parameter REG_INPUTA_CE    = "CE0",
    parameter REG_INPUTA_RST   = "RST0",
    parameter REG_INPUTB_CLK   = "NONE",
    parameter REG_INPUTB_CE    = "CE0",
    parameter REG_INPUTB_RST   = "RST0",
    parameter REG_PIPELINE_CLK = "NONE",
    parameter REG_OUTPUT_CLK   = "NONE",
    parameter REG_OUTPUT_CE    = "CE0",
    parameter REG_OUTPUT_RST   = "RST0",
    /* verilator lint_off UNUSEDPARAM */
    parameter GSR              = "ENABLED",            // the global reset: not modelled
    /* verilator lint_on UNUSEDPARAM */
    parameter RESETMODE        = "SYNC"
) (
    input  wire A0, A1, A2, A3, A4, A5, A6, A7, A8, A9, A10, A11, A12, A13, A14, A15, A16, A17,
    input  wire B0, B1, B2, B3, B4, B5, B6, B7, B8, B9, B10, B11, B12, B13, B14, B15, B16, B17,
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire C0, C1, C2, C3, C4, C5, C6, C7, C8, C9, C10, C11, C12, C13, C14, C15, C16, C17,
    input  wire SOURCEA, SOURCEB, CLK1, CLK2, CLK3,
    /* verilator lint_on UNUSEDSIGNAL */
    input  wire SIGNEDA, SIGNEDB,
    input  wire CLK0,
    input  wire CE0, CE1, CE2, CE3,
    input  wire RST0, RST1, RST2, RST3,
    output wire P0, P1, P2, P3, P4, P5, P6, P7, P8, P9, P10, P11, P12, P13, P14, P15, P16, P17,
    output wire P18, P19, P20, P21, P22, P23, P24, P25, P26, P27, P28, P29, P30, P31, P32, P33,
    output wire P34, P35
);

    wire [17:0] a = {A17, A16, A15, A14, A13, A12, A11, A10, A9, A8, A7, A6, A5, A4, A3, A2, A1, A0};
    wire [17:0] b = {B17, B16, B15, B14, B13, B12, B11, B10, B9, B8, B7, B6, B5, B4, B3, B2, B1, B0};
    wire [17:0] c = {C17, C16, C15, C14, C13, C12, C11, C10, C9, C8, C7, C6, C5, C4, C3, C2, C1, C0};
    wire [3:0]  ce  = {CE3, CE2, CE1, CE0};
    wire [3:0]  rst = {RST3, RST2, RST1, RST0};

    // The enable or reset a register uses: the name's last character ("CE2", "RST2" -> 2).
    function [1:0] pick;
        /* verilator lint_off UNUSEDSIGNAL */
        input [7:0] last;                      // its low 2 bits are the digit
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            pick = last[1:0];                  // "0".."3" are 8'h30..8'h33
        end
    endfunction
    localparam [1:0] CE_A  = pick(REG_INPUTA_CE[7:0]),  CE_B  = pick(REG_INPUTB_CE[7:0]);
    localparam [1:0] CE_P  = pick(REG_OUTPUT_CE[7:0]),  RST_A = pick(REG_INPUTA_RST[7:0]);
    localparam [1:0] RST_B = pick(REG_INPUTB_RST[7:0]), RST_P = pick(REG_OUTPUT_RST[7:0]);

    initial begin
        if ((REG_INPUTA_CLK != "NONE" && REG_INPUTA_CLK != "CLK0")
            || (REG_INPUTB_CLK != "NONE" && REG_INPUTB_CLK != "CLK0")
            || (REG_OUTPUT_CLK != "NONE" && REG_OUTPUT_CLK != "CLK0")
            || REG_PIPELINE_CLK != "NONE" || RESETMODE != "SYNC") begin
            $display("MULT18X18D model: %m uses a configuration this model does not describe");
            $finish;
        end
    end
    always @(posedge CLK0) begin
        if (c !== 18'd0 || SOURCEA !== 1'b0 || SOURCEB !== 1'b0) begin
            $display("MULT18X18D model: %m uses C or the shift sources, which this model does not describe");
            $finish;
        end
    end

    reg  [17:0] a_q, b_q;
    reg         sa_q, sb_q;
    always @(posedge CLK0) begin
        if (rst[RST_A]) begin
            a_q  <= 18'd0;
            sa_q <= 1'b0;
        end else if (ce[CE_A]) begin
            a_q  <= a;
            sa_q <= SIGNEDA;
        end
        if (rst[RST_B]) begin
            b_q  <= 18'd0;
            sb_q <= 1'b0;
        end else if (ce[CE_B]) begin
            b_q  <= b;
            sb_q <= SIGNEDB;
        end
    end
    wire [17:0] a_m  = (REG_INPUTA_CLK == "CLK0") ? a_q : a;
    wire [17:0] b_m  = (REG_INPUTB_CLK == "CLK0") ? b_q : b;
    wire        sa_m = (REG_INPUTA_CLK == "CLK0") ? sa_q : SIGNEDA;
    wire        sb_m = (REG_INPUTB_CLK == "CLK0") ? sb_q : SIGNEDB;
    // Each operand extended to 36 bits by its own sign flag; the low 36 bits of the product.
    wire [35:0] a_x  = {{18{sa_m & a_m[17]}}, a_m};
    wire [35:0] b_x  = {{18{sb_m & b_m[17]}}, b_m};
    wire [35:0] prod = a_x * b_x;

    reg  [35:0] p_q;
    always @(posedge CLK0) begin
        if (rst[RST_P]) begin
            p_q <= 36'd0;
        end else if (ce[CE_P]) begin
            p_q <= prod;
        end
    end
    wire [35:0] p = (REG_OUTPUT_CLK == "CLK0") ? p_q : prod;
    assign {P35, P34, P33, P32, P31, P30, P29, P28, P27, P26, P25, P24, P23, P22, P21, P20, P19, P18,
            P17, P16, P15, P14, P13, P12, P11, P10, P9, P8, P7, P6, P5, P4, P3, P2, P1, P0} = p;

endmodule

`resetall
