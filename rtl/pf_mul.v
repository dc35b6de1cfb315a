// A multiplier with its operands and its product in registers: a_q, b_q <= a, b when a_ce;
// p <= a_q * b_q (the low PW bits of the full product) when p_ce.  Two register stages, the
// same in every build; what differs is where the registers sit.
//
// Portable (the default): registers and a `*`, for simulation, the Artix-7 and any other synthesis.
// PF_ECP5_DSP defined (the ECP5 flow, pfhost.rtl.chip): one MULT18X18D with its input registers
// and its output register in use.  yosys maps a `*` to the MULT18X18D without them, so the route
// into the DSP, its multiply and the route out would share one clock period; with them the route
// in, the multiply and the route out each have a period of their own (timing at 100 MHz).
// tb/cocotb/hdl/MULT18X18D.v is the model the tests run this branch on.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_mul #(
    parameter AW     = 10,         // a's width, at most 18
    parameter BW     = 17,         // b's width, at most 18
    parameter PW     = 26,         // the product's bits kept (the low ones), at most AW + BW
    parameter SIGNED = 1           // 1: a and b are two's complement; 0: unsigned
) (
    input  wire          clk,
    input  wire          a_ce,     // take a and b
    input  wire          p_ce,     // take the product of the a and b taken
    input  wire [AW-1:0] a,
    input  wire [BW-1:0] b,
    output wire [PW-1:0] p
);

    generate
        if (AW < 1 || AW > 18 || BW < 1 || BW > 18) begin : g_bad_w
            pf_mul_parameter_error_AW_and_BW_must_be_1_to_18 u_err ();
        end
        if (PW < 1 || PW > AW + BW) begin : g_bad_pw
            pf_mul_parameter_error_PW_must_be_1_to_AW_plus_BW u_err ();
        end
        if (SIGNED != 0 && SIGNED != 1) begin : g_bad_signed
            pf_mul_parameter_error_SIGNED_must_be_0_or_1 u_err ();
        end
    endgenerate

    localparam SG = (SIGNED == 1);

    // The operands extended to the multiplier's 18 bits (sign or zero).
    wire [17:0] a18 = {{(18 - AW){SG ? a[AW-1] : 1'b0}}, a};
    wire [17:0] b18 = {{(18 - BW){SG ? b[BW-1] : 1'b0}}, b};

`ifdef PF_ECP5_DSP
    /* verilator lint_off UNUSEDSIGNAL */
    wire [35:0] p36;               // bits above PW are not kept
    /* verilator lint_on UNUSEDSIGNAL */
    MULT18X18D #(
        .REG_INPUTA_CLK("CLK0"), .REG_INPUTA_CE("CE0"), .REG_INPUTA_RST("RST0"),
        .REG_INPUTB_CLK("CLK0"), .REG_INPUTB_CE("CE0"), .REG_INPUTB_RST("RST0"),
        .REG_OUTPUT_CLK("CLK0"), .REG_OUTPUT_CE("CE1"), .REG_OUTPUT_RST("RST0"),
        .GSR("DISABLED"), .RESETMODE("SYNC")
    ) u_dsp (
        .A0(a18[0]), .A1(a18[1]), .A2(a18[2]), .A3(a18[3]), .A4(a18[4]), .A5(a18[5]),
        .A6(a18[6]), .A7(a18[7]), .A8(a18[8]), .A9(a18[9]), .A10(a18[10]), .A11(a18[11]),
        .A12(a18[12]), .A13(a18[13]), .A14(a18[14]), .A15(a18[15]), .A16(a18[16]), .A17(a18[17]),
        .B0(b18[0]), .B1(b18[1]), .B2(b18[2]), .B3(b18[3]), .B4(b18[4]), .B5(b18[5]),
        .B6(b18[6]), .B7(b18[7]), .B8(b18[8]), .B9(b18[9]), .B10(b18[10]), .B11(b18[11]),
        .B12(b18[12]), .B13(b18[13]), .B14(b18[14]), .B15(b18[15]), .B16(b18[16]), .B17(b18[17]),
        .C0(1'b0), .C1(1'b0), .C2(1'b0), .C3(1'b0), .C4(1'b0), .C5(1'b0),
        .C6(1'b0), .C7(1'b0), .C8(1'b0), .C9(1'b0), .C10(1'b0), .C11(1'b0),
        .C12(1'b0), .C13(1'b0), .C14(1'b0), .C15(1'b0), .C16(1'b0), .C17(1'b0),
        .SIGNEDA(SG ? 1'b1 : 1'b0), .SIGNEDB(SG ? 1'b1 : 1'b0), .SOURCEA(1'b0), .SOURCEB(1'b0),
        .CLK0(clk), .CLK1(1'b0), .CLK2(1'b0), .CLK3(1'b0),
        .CE0(a_ce), .CE1(p_ce), .CE2(1'b0), .CE3(1'b0),
        .RST0(1'b0), .RST1(1'b0), .RST2(1'b0), .RST3(1'b0),
        .P0(p36[0]), .P1(p36[1]), .P2(p36[2]), .P3(p36[3]), .P4(p36[4]), .P5(p36[5]),
        .P6(p36[6]), .P7(p36[7]), .P8(p36[8]), .P9(p36[9]), .P10(p36[10]), .P11(p36[11]),
        .P12(p36[12]), .P13(p36[13]), .P14(p36[14]), .P15(p36[15]), .P16(p36[16]), .P17(p36[17]),
        .P18(p36[18]), .P19(p36[19]), .P20(p36[20]), .P21(p36[21]), .P22(p36[22]), .P23(p36[23]),
        .P24(p36[24]), .P25(p36[25]), .P26(p36[26]), .P27(p36[27]), .P28(p36[28]), .P29(p36[29]),
        .P30(p36[30]), .P31(p36[31]), .P32(p36[32]), .P33(p36[33]), .P34(p36[34]), .P35(p36[35])
    );
    assign p = p36[PW-1:0];
`else
    reg  [17:0] a_q, b_q;
    reg  [PW-1:0] p_q;
    // The 36-bit product of two 18-bit operands, signed or not (each product in a wire of its own: in
    // one expression `?:` would make both unsigned); its low PW bits are kept.
    /* verilator lint_off UNUSEDSIGNAL */
    wire signed [35:0] prod_s = $signed(a_q) * $signed(b_q);
    wire        [35:0] prod_u = a_q * b_q;
    wire        [35:0] prod   = SG ? prod_s : prod_u;
    /* verilator lint_on UNUSEDSIGNAL */
    always @(posedge clk) begin
        if (a_ce) begin
            a_q <= a18;
            b_q <= b18;
        end
        if (p_ce) begin
            p_q <= prod[PW-1:0];
        end
    end
    assign p = p_q;
`endif

endmodule

`resetall
