// Pipelined CORDIC atan2 in vectoring mode (docs/spec.md section 6).
//
// theta = atan2(dy, dx) in 12-bit binary angle units, one result per clock,
// latency 16 cycles: an input stage, the quadrant's half turn with the
// leading-zero count, the shift to 12 significant bits, 12 micro-rotations on a 17-bit
// datapath with 2 guard bits, an output stage.  The angle accumulates in
// 16-bit BAU and is rounded to 12 bits.  A side-band tag travels with each sample.
// The result is relative to in_ref: theta - in_ref modulo 4096, (0, 0) giving
// 0 - in_ref; the rounding's 8 and -16 in_ref start the angle's accumulation (the
// importance unit's heading; it must hold while samples are in flight).
//
// Beside the angle, out_bit is in_tab's bit at the result's octant (out_theta[11:9]), looked up in
// the output stage so that a caller choosing by the octant (the importance unit's photodiode)
// starts its cycle from a flip-flop.  TAB_W = 16: the table's upper half for a sample whose tag's
// top bit is 1.  TABS tables side by side (in_tab's table t in bits [t*TAB_W +: TAB_W]) give TABS
// bits, out_bit[t] from table t.  in_tab, like in_ref, must hold while samples are in flight.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_cordic #(
    parameter TAG_W = 1,
    parameter TAB_W = 8,                  // 8, or 16: the tag's top bit picks a half
    parameter TABS  = 1                   // tables looked up: 1 or 2
) (
    input  wire             clk,
    input  wire             rst,
    input  wire             in_valid,
    input  wire [16:0]      in_dx,        // signed, -65535..65535
    input  wire [16:0]      in_dy,
    input  wire [TAG_W-1:0] in_tag,
    input  wire [11:0]      in_ref,       // subtracted from every result, modulo 4096
    input  wire [TABS*TAB_W-1:0] in_tab,  // out_bit's tables
    output reg              out_valid,
    output reg  [11:0]      out_theta,
    output reg  [TABS-1:0]  out_bit,      // each table's bit at the result's octant
    output reg  [TAG_W-1:0] out_tag
);

    generate
        if (TAB_W != 8 && TAB_W != 16) begin : g_bad_tab
            pf_cordic_parameter_error_TAB_W_must_be_8_or_16 u_err ();
        end
        if (TABS != 1 && TABS != 2) begin : g_bad_tabs
            pf_cordic_parameter_error_TABS_must_be_1_or_2 u_err ();
        end
    endgenerate

    localparam NIT   = 12;
    localparam GUARD = 2;
    localparam W     = 17;                 // sign, 12 significant bits, 2 guard bits, 2 for the gain

    // atan(2^-i) in 16-bit BAU, rounded to nearest.
    function [15:0] atan_bau;
        input integer i;
        begin
            case (i)
                0:  atan_bau = 16'd8192;
                1:  atan_bau = 16'd4836;
                2:  atan_bau = 16'd2555;
                3:  atan_bau = 16'd1297;
                4:  atan_bau = 16'd651;
                5:  atan_bau = 16'd326;
                6:  atan_bau = 16'd163;
                7:  atan_bau = 16'd81;
                8:  atan_bau = 16'd41;
                9:  atan_bau = 16'd20;
                10: atan_bau = 16'd10;
                11: atan_bau = 16'd5;
                default: atan_bau = 16'd0;
            endcase
        end
    endfunction

    // Bits (signed) that y needs after stage s: the largest |y| over every
    // normalised input, found by trying all of them (tests/test_spec.py repeats
    // the search).  Bits above are copies of the sign, so synthesis drops them.
    function integer ybits;
        input integer st;
        begin
            case (st)
                0, 1:    ybits = 16;
                2:       ybits = 15;
                3:       ybits = 14;
                4, 5:    ybits = 13;
                6:       ybits = 12;
                7:       ybits = 11;
                8:       ybits = 10;
                9:       ybits = 9;
                10:      ybits = 8;
                11:      ybits = 7;
                default: ybits = 6;
            endcase
        end
    endfunction

    // Leading zeros of a 16-bit value (15 for 0).
    function [3:0] clz16;
        input [15:0] m;
        integer b;
        begin
            clz16 = 4'd15;
            for (b = 0; b < 16; b = b + 1) begin
                if (m[b]) begin
                    clz16 = 4'd15 - b[3:0];
                end
            end
        end
    endfunction

    // ---------------------------------------------------------------- stage Q
    // The vector as it comes, into flip-flops of the CORDIC's own: the caller's subtraction (the
    // importance unit's particle - UGV) is the only logic before them (timing).
    reg  [16:0] dq, eq;                    // dx, dy, signed
    reg         vq;
    reg  [TAG_W-1:0] tagq;
    always @(posedge clk) begin
        if (in_valid) begin
            dq   <= in_dx;
            eq   <= in_dy;
            tagq <= in_tag;
        end
        vq <= rst ? 1'b0 : in_valid;
    end

    // -in_ref and the table in flip-flops of each CORDIC's own: they hold while samples are in flight,
    // so their registers follow the inputs a cycle behind (timing).
    reg  [11:0]      neg_ref;
    reg  [TABS*TAB_W-1:0] tab_q;
    always @(posedge clk) begin
        neg_ref <= 12'd0 - in_ref;
        tab_q   <= in_tab;
    end

    // ---------------------------------------------------------------- stage L
    // Rotate the left half-plane by a half turn so that x >= 0, and find the shift that makes
    // max(x, |y|) fill 16 bits; |y| is |dy| either way, made beside the rotation (not after it).
    // |dx|, |dy| <= 65535: 16 bits.
    wire [16:0] ndx = -dq;
    wire [16:0] ndy = -eq;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [16:0] xa  = dq[16] ? ndx : dq;
    wire [16:0] ya  = eq[16] ? ndy : eq;
    /* verilator lint_on UNUSEDSIGNAL */
    reg  [15:0] xl;
    reg  [16:0] yl;
    reg  [15:0] zl;
    reg  [3:0]  shl;
    reg         vl, zerol;
    reg  [TAG_W-1:0] tagl;
    always @(posedge clk) begin
        if (vq) begin
            xl    <= xa[15:0];
            yl    <= dq[16] ? ndy : eq;
            zl    <= {neg_ref[11] ^ dq[16], neg_ref[10:0], 4'd8};     // half turn + 8 - 16 ref (see the rounding)
            shl   <= clz16(xa[15:0] | ya[15:0]);
            zerol <= (dq == 17'd0) && (eq == 17'd0);
            tagl  <= tagq;
        end
        vl <= rst ? 1'b0 : vq;
    end

    // ---------------------------------------------------------------- stage N
    // Shift and keep the top 12 bits (floor), then the guard bits.
    // The low 4 bits of the shifted values are what the normalisation drops.
    /* verilator lint_off UNUSEDSIGNAL */
    wire [30:0] xsh = {15'd0, xl} << shl;
    wire [31:0] ysh = {{15{yl[16]}}, yl} << shl;
    /* verilator lint_on UNUSEDSIGNAL */
    wire [W-1:0] x0 = {3'b000, xsh[15:4], {GUARD{1'b0}}};              // 0 .. 4095, << GUARD
    wire [W-1:0] y0 = {{2{ysh[16]}}, ysh[16:4], {GUARD{1'b0}}};          // signed, << GUARD

    wire [W-1:0]     x_w    [0:NIT];
    wire [W-1:0]     y_w    [0:NIT];
    wire [15:0]      z_w    [0:NIT];
    wire             v_w    [0:NIT];
    wire             zero_w [0:NIT];
    wire [TAG_W-1:0] tag_w  [0:NIT];

    reg [W-1:0]     xn, yn;
    reg [15:0]      zn;
    reg             vn, zeron;
    reg [TAG_W-1:0] tagn;
    always @(posedge clk) begin
        if (vl) begin
            xn    <= x0;
            yn    <= y0;
            zn    <= zl;
            zeron <= zerol;
            tagn  <= tagl;
        end
        vn <= rst ? 1'b0 : vl;
    end
    assign x_w[0]    = xn;
    assign y_w[0]    = yn;
    assign z_w[0]    = zn;
    assign v_w[0]    = vn;
    assign zero_w[0] = zeron;
    assign tag_w[0]  = tagn;

    // ---------------------------------------------------------------- stages R0..R11
    // Drive y to zero; arithmetic shifts by the stage number.
    genvar s;
    generate
        for (s = 0; s < NIT; s = s + 1) begin : g_stage
            wire signed [W-1:0] xc = x_w[s];
            wire signed [W-1:0] yc = y_w[s];
            wire                up = ~yc[W-1];              // y >= 0: rotate clockwise
            wire signed [W-1:0] xs = xc >>> s;
            wire signed [W-1:0] ys = yc >>> s;
            wire [15:0]         a  = atan_bau(s);
            localparam          YB = ybits(s + 1);
            wire [W-1:0]        y_new = up ? yc - xs : yc + xs;
            reg  [W-1:0]        x_q, y_q;
            reg  [15:0]         z_q;
            reg                 v_q, zero_q;
            reg  [TAG_W-1:0]    tag_q;
            always @(posedge clk) begin
                if (v_w[s]) begin               // data moves only with a valid sample
                    x_q    <= up ? xc + ys : xc - ys;
                    y_q    <= {{(W-YB){y_new[YB-1]}}, y_new[YB-1:0]};   // |y| < 2^(YB-1) here
                    z_q    <= up ? z_w[s] + a : z_w[s] - a;
                    zero_q <= zero_w[s];
                    tag_q  <= tag_w[s];
                end
                v_q <= rst ? 1'b0 : v_w[s];
            end
            assign x_w[s+1]    = x_q;
            assign y_w[s+1]    = y_q;
            assign z_w[s+1]    = z_q;
            assign v_w[s+1]    = v_q;
            assign zero_w[s+1] = zero_q;
            assign tag_w[s+1]  = tag_q;
        end
    endgenerate

    // Rounded to nearest 12-bit BAU and relative to in_ref: ((z + 8) >> 4) - ref = (z + 8 - 16 ref) >> 4
    // modulo 2^12, because 16 ref has no fraction bits.  The angle's micro-rotations only add modulo
    // 2^16, so 8 - 16 ref is added at the start (stage L) and the last stage's angle is the result:
    // no adder between it and the table's lookup.  (0, 0) gives 0 - ref.
    /* verilator lint_off UNUSEDSIGNAL */
    wire [15:0] z_round = z_w[NIT];
    wire [W-1:0] x_last = x_w[NIT];        // the last stage's x and y are not needed
    wire [W-1:0] y_last = y_w[NIT];
    /* verilator lint_on UNUSEDSIGNAL */

    wire [11:0] theta = zero_w[NIT] ? neg_ref : z_round[15:4];
    wire [TABS-1:0] tab_bit;               // each table's bit at the octant
    genvar t;
    generate
        for (t = 0; t < TABS; t = t + 1) begin : g_tab
            wire [7:0] half;                // the 8 entries this sample chooses from
            if (TAB_W == 16) begin : g_tab16
                assign half = tag_w[NIT][TAG_W-1] ? tab_q[TAB_W*t + 8 +: 8] : tab_q[TAB_W*t +: 8];
            end else begin : g_tab8
                assign half = tab_q[TAB_W*t +: 8];
            end
            assign tab_bit[t] = half[theta[11:9]];
        end
    endgenerate

    always @(posedge clk) begin
        if (rst) begin
            out_valid <= 1'b0;
        end else begin
            out_valid <= v_w[NIT];
        end
        if (v_w[NIT]) begin
            out_theta <= theta;
            out_bit   <= tab_bit;
            out_tag   <= tag_w[NIT];
        end
    end

endmodule

`resetall
