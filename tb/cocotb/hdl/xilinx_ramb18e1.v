// Behavioural model of the Xilinx 7-series RAMB18E1 for the gate-level simulation
// (make gatesim), after UG473 (7 Series FPGAs Memory Resources).  yosys 0.23's
// cells_sim.v declares RAMB18E1 with its ports and timing only, no behaviour, so
// pfhost.sim.gatesim leaves that declaration out and reads this file instead.
//
// What is modelled: the modes yosys maps memories to.
//   RAM_MODE "SDP": 36 bits wide, read on port A (ADDRARDADDR[13:5], DOADO/DOPADOP
//     the low 18 bits, DOBDO/DOPBDOP the high 18), write on port B
//     (ADDRBWRADDR[13:5], DIADI/DIPADIP low, DIBDI/DIPBDIP high, WEBWE[3:0] one
//     enable per 9-bit byte).
//   RAM_MODE "TDP": each port 1, 2, 4, 9 or 18 bits wide (its read and write width
//     equal, or one of them 0), WEA[1:0] / WEBWE[1:0] one enable per byte at 18.
//   WRITE_MODE READ_FIRST, WRITE_FIRST, NO_CHANGE on the port that writes; the
//   optional output register (DO?_REG = 1, REGCE, RSTREG); the output latch's
//   reset (RSTRAM) to SRVAL; INIT_A/INIT_B as the outputs' first values.
// Pessimistic where the primitive is: the contents start unknown (X; INIT_xx and
// INITP_xx are not loaded: the design's memories have no initial contents), a read
// of an entry the other port writes on the same edge is X unless the writer is
// READ_FIRST, and an SDP read of the entry being written is X in WRITE_FIRST.
// Anything else (inverted pins, other widths, cascades) stops the simulation at
// time 0 with a message, rather than being simulated wrongly.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module RAMB18E1 #(
    parameter integer DOA_REG = 0,
    parameter integer DOB_REG = 0,
    parameter INIT_A = 18'h0,
    parameter INIT_B = 18'h0,
    parameter SRVAL_A = 18'h0,
    parameter SRVAL_B = 18'h0,
    parameter RAM_MODE = "TDP",
    parameter integer READ_WIDTH_A = 0,
    parameter integer READ_WIDTH_B = 0,
    parameter integer WRITE_WIDTH_A = 0,
    parameter integer WRITE_WIDTH_B = 0,
    parameter WRITE_MODE_A = "WRITE_FIRST",
    parameter WRITE_MODE_B = "WRITE_FIRST",
    parameter RDADDR_COLLISION_HWCONFIG = "DELAYED_WRITE",
    parameter RSTREG_PRIORITY_A = "RSTREG",
    parameter RSTREG_PRIORITY_B = "RSTREG",
    parameter SIM_COLLISION_CHECK = "ALL",
    parameter SIM_DEVICE = "7SERIES",
    parameter INIT_FILE = "NONE",
    parameter IS_CLKARDCLK_INVERTED = 1'b0,
    parameter IS_CLKBWRCLK_INVERTED = 1'b0,
    parameter IS_ENARDEN_INVERTED = 1'b0,
    parameter IS_ENBWREN_INVERTED = 1'b0,
    parameter IS_RSTRAMARSTRAM_INVERTED = 1'b0,
    parameter IS_RSTRAMB_INVERTED = 1'b0,
    parameter IS_RSTREGARSTREG_INVERTED = 1'b0,
    parameter IS_RSTREGB_INVERTED = 1'b0,
    // Initial contents: accepted, not loaded (see above).
    parameter INIT_00 = 256'h0, parameter INIT_01 = 256'h0, parameter INIT_02 = 256'h0, parameter INIT_03 = 256'h0,
    parameter INIT_04 = 256'h0, parameter INIT_05 = 256'h0, parameter INIT_06 = 256'h0, parameter INIT_07 = 256'h0,
    parameter INIT_08 = 256'h0, parameter INIT_09 = 256'h0, parameter INIT_0A = 256'h0, parameter INIT_0B = 256'h0,
    parameter INIT_0C = 256'h0, parameter INIT_0D = 256'h0, parameter INIT_0E = 256'h0, parameter INIT_0F = 256'h0,
    parameter INIT_10 = 256'h0, parameter INIT_11 = 256'h0, parameter INIT_12 = 256'h0, parameter INIT_13 = 256'h0,
    parameter INIT_14 = 256'h0, parameter INIT_15 = 256'h0, parameter INIT_16 = 256'h0, parameter INIT_17 = 256'h0,
    parameter INIT_18 = 256'h0, parameter INIT_19 = 256'h0, parameter INIT_1A = 256'h0, parameter INIT_1B = 256'h0,
    parameter INIT_1C = 256'h0, parameter INIT_1D = 256'h0, parameter INIT_1E = 256'h0, parameter INIT_1F = 256'h0,
    parameter INIT_20 = 256'h0, parameter INIT_21 = 256'h0, parameter INIT_22 = 256'h0, parameter INIT_23 = 256'h0,
    parameter INIT_24 = 256'h0, parameter INIT_25 = 256'h0, parameter INIT_26 = 256'h0, parameter INIT_27 = 256'h0,
    parameter INIT_28 = 256'h0, parameter INIT_29 = 256'h0, parameter INIT_2A = 256'h0, parameter INIT_2B = 256'h0,
    parameter INIT_2C = 256'h0, parameter INIT_2D = 256'h0, parameter INIT_2E = 256'h0, parameter INIT_2F = 256'h0,
    parameter INIT_30 = 256'h0, parameter INIT_31 = 256'h0, parameter INIT_32 = 256'h0, parameter INIT_33 = 256'h0,
    parameter INIT_34 = 256'h0, parameter INIT_35 = 256'h0, parameter INIT_36 = 256'h0, parameter INIT_37 = 256'h0,
    parameter INIT_38 = 256'h0, parameter INIT_39 = 256'h0, parameter INIT_3A = 256'h0, parameter INIT_3B = 256'h0,
    parameter INIT_3C = 256'h0, parameter INIT_3D = 256'h0, parameter INIT_3E = 256'h0, parameter INIT_3F = 256'h0,
    parameter INITP_00 = 256'h0, parameter INITP_01 = 256'h0, parameter INITP_02 = 256'h0, parameter INITP_03 = 256'h0,
    parameter INITP_04 = 256'h0, parameter INITP_05 = 256'h0, parameter INITP_06 = 256'h0, parameter INITP_07 = 256'h0
) (
    input  wire        CLKARDCLK,
    input  wire        CLKBWRCLK,
    input  wire        ENARDEN,
    input  wire        ENBWREN,
    input  wire        REGCEAREGCE,
    input  wire        REGCEB,
    input  wire        RSTRAMARSTRAM,
    input  wire        RSTRAMB,
    input  wire        RSTREGARSTREG,
    input  wire        RSTREGB,
    input  wire [13:0] ADDRARDADDR,
    input  wire [13:0] ADDRBWRADDR,
    input  wire [15:0] DIADI,
    input  wire [15:0] DIBDI,
    input  wire [1:0]  DIPADIP,
    input  wire [1:0]  DIPBDIP,
    input  wire [1:0]  WEA,
    input  wire [3:0]  WEBWE,
    output wire [15:0] DOADO,
    output wire [15:0] DOBDO,
    output wire [1:0]  DOPADOP,
    output wire [1:0]  DOPBDOP
);

    localparam SDP = (RAM_MODE == "SDP");
    localparam integer WA = SDP ? 36 : (READ_WIDTH_A > WRITE_WIDTH_A ? READ_WIDTH_A : WRITE_WIDTH_A);
    localparam integer WB = SDP ? 36 : (READ_WIDTH_B > WRITE_WIDTH_B ? READ_WIDTH_B : WRITE_WIDTH_B);

    // 1024 entries of 18 bits: {parity[1:0], data[15:0]}; byte b is {parity[b], data[8b+7:8b]}.
    reg [17:0] mem [0:1023];
    reg [17:0] lat_a, lat_b;       // the output latches (port A, port B; in SDP: low, high half)
    reg [17:0] reg_a, reg_b;       // the optional output registers

    function width_ok(input integer r, input integer w);
        width_ok = (r == 0 || w == 0 || r == w) &&
                   (r == 0 || r == 1 || r == 2 || r == 4 || r == 9 || r == 18) &&
                   (w == 0 || w == 1 || w == 2 || w == 4 || w == 9 || w == 18);
    endfunction

    initial begin : check
        integer i;
        if (IS_CLKARDCLK_INVERTED != 0 || IS_CLKBWRCLK_INVERTED != 0 || IS_ENARDEN_INVERTED != 0 ||
            IS_ENBWREN_INVERTED != 0 || IS_RSTRAMARSTRAM_INVERTED != 0 || IS_RSTRAMB_INVERTED != 0 ||
            IS_RSTREGARSTREG_INVERTED != 0 || IS_RSTREGB_INVERTED != 0) begin
            $display("RAMB18E1 model (%m): inverted pins are not modelled"); $finish;
        end
        if (SDP && (DOA_REG != 0 || DOB_REG != 0)) begin
            $display("RAMB18E1 model (%m): SDP with output registers is not modelled"); $finish;
        end
        if (SDP && !(READ_WIDTH_A == 36 && WRITE_WIDTH_B == 36 && READ_WIDTH_B == 0 && WRITE_WIDTH_A == 0)) begin
            $display("RAMB18E1 model (%m): SDP is modelled at 36 bits only (read A, write B)"); $finish;
        end
        if (!SDP && !(RAM_MODE == "TDP" && width_ok(READ_WIDTH_A, WRITE_WIDTH_A) &&
                      width_ok(READ_WIDTH_B, WRITE_WIDTH_B))) begin
            $display("RAMB18E1 model (%m): RAM_MODE %0s with widths A %0d/%0d, B %0d/%0d is not modelled",
                     RAM_MODE, READ_WIDTH_A, WRITE_WIDTH_A, READ_WIDTH_B, WRITE_WIDTH_B); $finish;
        end
        for (i = 0; i < 1024; i = i + 1) mem[i] = 18'bx;
        lat_a = INIT_A[17:0]; reg_a = INIT_A[17:0];
        lat_b = INIT_B[17:0]; reg_b = INIT_B[17:0];
    end

    // A port of width w (TDP) at address `addr`: the entry, and the position of its bits in it.
    function [9:0] entry(input [13:0] addr, input integer w);
        entry = addr[13:4];
    endfunction

    // The port's word read out of an entry (width w, low bits of the result), and an entry with
    // the port's word written into it under its byte enables.
    function [17:0] read_word(input [17:0] e, input [13:0] addr, input integer w);
        case (w)
            18: read_word = e;
            9:  read_word = {9'b0, e[16 + addr[3]], e[8 * addr[3] +: 8]};
            4:  read_word = {14'b0, e[4 * addr[3:2] +: 4]};
            2:  read_word = {16'b0, e[2 * addr[3:1] +: 2]};
            default: read_word = {17'b0, e[addr[3:0]]};
        endcase
    endfunction

    function [17:0] write_word(input [17:0] e, input [13:0] addr, input integer w, input [15:0] d,
                               input [1:0] p, input [1:0] we);
        begin
            write_word = e;
            case (w)
                18: begin
                    if (we[0]) begin write_word[7:0]  = d[7:0];  write_word[16] = p[0]; end
                    if (we[1]) begin write_word[15:8] = d[15:8]; write_word[17] = p[1]; end
                end
                9: if (we[0]) begin
                    write_word[8 * addr[3] +: 8] = d[7:0];
                    write_word[16 + addr[3]] = p[0];
                end
                4: if (we[0]) write_word[4 * addr[3:2] +: 4] = d[3:0];
                2: if (we[0]) write_word[2 * addr[3:1] +: 2] = d[1:0];
                default: if (we[0]) write_word[addr[3:0]] = d[0];
            endcase
        end
    endfunction

    // One edge of a shared clock (yosys maps the design's single-clock memories; both clocks are
    // the same net): both ports read the contents before the edge, then write.
    wire same_clock = (CLKARDCLK === CLKBWRCLK);
    always @(posedge CLKARDCLK or posedge CLKBWRCLK) begin : edge_
        reg [17:0] lo, hi, ea, eb, na, nb;
        reg        wr_a, wr_b;
        if (!same_clock) begin
            $display("RAMB18E1 model (%m): the two ports on different clocks are not modelled"); $finish;
        end
        if (SDP) begin
            lo = mem[{ADDRARDADDR[13:5], 1'b0}];
            hi = mem[{ADDRARDADDR[13:5], 1'b1}];
            wr_b = ENBWREN && (|WEBWE);
            if (wr_b && ADDRARDADDR[13:5] == ADDRBWRADDR[13:5] && WRITE_MODE_A != "READ_FIRST") begin
                lo = 18'bx; hi = 18'bx;                   // SDP collision: undefined unless READ_FIRST
            end
            if (ENARDEN) begin
                lat_a <= RSTRAMARSTRAM ? SRVAL_A[17:0] : lo;
                lat_b <= RSTRAMARSTRAM ? SRVAL_B[17:0] : hi;
            end
            if (ENBWREN) begin
                mem[{ADDRBWRADDR[13:5], 1'b0}] <= write_word(mem[{ADDRBWRADDR[13:5], 1'b0}], 14'd0, 18,
                                                             DIADI, DIPADIP, WEBWE[1:0]);
                mem[{ADDRBWRADDR[13:5], 1'b1}] <= write_word(mem[{ADDRBWRADDR[13:5], 1'b1}], 14'd0, 18,
                                                             DIBDI, DIPBDIP, WEBWE[3:2]);
            end
        end else begin
            ea = mem[entry(ADDRARDADDR, WA)];
            eb = mem[entry(ADDRBWRADDR, WB)];
            wr_a = ENARDEN && WRITE_WIDTH_A != 0 && (|WEA);
            wr_b = ENBWREN && WRITE_WIDTH_B != 0 && (|WEBWE[1:0]);
            na = wr_a ? write_word(ea, ADDRARDADDR, WA, DIADI, DIPADIP, WA == 18 ? WEA : {2{WEA[0]}}) : ea;
            nb = wr_b ? write_word(eb, ADDRBWRADDR, WB, DIBDI, DIPBDIP, WB == 18 ? WEBWE[1:0] : {2{WEBWE[0]}}) : eb;
            if (ENARDEN) begin
                if (RSTRAMARSTRAM) lat_a <= SRVAL_A[17:0];
                else if (wr_a && WRITE_MODE_A == "NO_CHANGE") lat_a <= lat_a;
                else if (wr_b && entry(ADDRARDADDR, WA) == entry(ADDRBWRADDR, WB) && WRITE_MODE_B != "READ_FIRST")
                    lat_a <= 18'bx;                       // the other port writes this entry now
                else lat_a <= read_word((wr_a && WRITE_MODE_A == "WRITE_FIRST") ? na : ea, ADDRARDADDR, WA);
            end
            if (ENBWREN) begin
                if (RSTRAMB) lat_b <= SRVAL_B[17:0];
                else if (wr_b && WRITE_MODE_B == "NO_CHANGE") lat_b <= lat_b;
                else if (wr_a && entry(ADDRARDADDR, WA) == entry(ADDRBWRADDR, WB) && WRITE_MODE_A != "READ_FIRST")
                    lat_b <= 18'bx;
                else lat_b <= read_word((wr_b && WRITE_MODE_B == "WRITE_FIRST") ? nb : eb, ADDRBWRADDR, WB);
            end
            if (wr_a && wr_b && entry(ADDRARDADDR, WA) == entry(ADDRBWRADDR, WB))
                mem[entry(ADDRARDADDR, WA)] <= 18'bx;     // both ports write one entry: undefined
            else begin
                if (wr_a) mem[entry(ADDRARDADDR, WA)] <= na;
                if (wr_b) mem[entry(ADDRBWRADDR, WB)] <= nb;
            end
        end
        if (REGCEAREGCE || RSTREGARSTREG) reg_a <= RSTREGARSTREG ? SRVAL_A[17:0] : lat_a;
        if (REGCEB || RSTREGB) reg_b <= RSTREGB ? SRVAL_B[17:0] : lat_b;
    end

    wire [17:0] out_a = DOA_REG ? reg_a : lat_a;
    wire [17:0] out_b = DOB_REG ? reg_b : lat_b;
    assign DOADO   = out_a[15:0];
    assign DOPADOP = out_a[17:16];
    assign DOBDO   = out_b[15:0];
    assign DOPBDOP = out_b[17:16];

endmodule

`resetall
