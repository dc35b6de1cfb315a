// Resampling unit of one sub-filter: systematic resampling over un-normalised
// weights (docs/spec.md section 8), with the IndR memory.
//
//   A_w = Sum_w >> log2(M);  U = ((U0 * A_w) >> 16) + 1
//   merge: each step either adds the next weight to the running sum s or
//   emits IndR[i] and raises U by A_w; then the tail of weights never walked
//   past is counted out.  There are always 2M steps: M entries of IndR and
//   M weights added or left to the tail (a fixed schedule, whatever the data).
//
// MERGE = 1 takes one step a cycle, MERGE = 2 two (the second step from the
// first one's s, U and address), the same IndR in every case.  With
// MERGE = 2 the weight memory has two read ports (pf_wram) and IndR sits in
// two banks (entry a in bank a % 2, pf_ram_banked), so that two weights are
// read, and two neighbouring entries written, in a cycle.
// Cycles from start to done: 3 + 2M / MERGE (1 for U, 2 to prime
// the weight reads, then the 2M steps, MERGE a cycle; resample_cycles in
// host/pfhost/model/cycles.py).  The weight memory has a registered read
// port; the merge keeps the next MERGE weights w[pc..] in registers and the
// MERGE after them in flight, so it never waits for a read.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_resample #(
    parameter M     = 32,
    parameter MERGE = 1                  // merge steps a cycle: 1 or 2
) (
    input  wire                         clk,
    input  wire                         rst,
    input  wire                         start,     // pulse; sum_w and u0 stable from here to done
    input  wire [$clog2(M)+15:0]        sum_w,
    input  wire [15:0]                  u0,
    // weight memory read ports (pf_wram): port r's address at [AW*r +: AW]
    output wire [MERGE*$clog2(M)-1:0]   w_raddr,
    input  wire [MERGE*16-1:0]          w_rdata,
    // IndR read port for the sampling unit (registered)
    input  wire [$clog2(M)-1:0]         ir_raddr,
    output wire [$clog2(M)-1:0]         ir_rdata,
    output reg                          done       // high from the end of resampling to the next start
);

    localparam AW = $clog2(M);

    generate
        if (MERGE != 1 && MERGE != 2) begin : g_bad_merge
            pf_resample_parameter_error_MERGE_must_be_1_or_2 u_err ();
        end
    endgenerate

    localparam NB = MERGE;               // weight read ports, IndR banks
    localparam SW = AW + 16;             // Sum_w, A_w, s
    localparam EW = SW + 2;              // e = U - s - 1, signed: U can pass Sum_w by A_w after the last
                                         // entry (U < 2^(SW+1)), s < 2^SW, so -2^SW - 1 < e < 2^(SW+1)
    localparam TWO = (MERGE == 2);

    localparam [AW:0]   P_M   = M[AW:0];
    localparam [AW:0]   P_MM1 = P_M - 1'b1;
    localparam [AW:0]   P_NB  = NB[AW:0];
    localparam [AW:0]   P_TL  = P_M - P_NB;        // the last tail cycle starts here

    localparam [2:0] S_IDLE   = 3'd0,
                     S_U      = 3'd1,
                     S_PRIME0 = 3'd2,
                     S_PRIME1 = 3'd3,
                     S_MERGE  = 3'd4,
                     S_TAIL   = 3'd5;

    // p + q + r + 1 + two, modulo 2^EW: sv + 2 cy (the carry-save of p, q, r) plus 1 + two in one adder:
    // {sv, 1} + {2 cy + 1, two} = 2 (sv + 2 cy + 1 + two) + 1 - two, whose bit 0 is dropped.
    function [EW-1:0] add3;
        input [EW-1:0] p, q, r;
        input          two;                  // 1: + 2; 0: + 1
        reg   [EW-1:0] sv;
        reg   [EW-2:0] cy;                   // its top bit would shift out
        /* verilator lint_off UNUSEDSIGNAL */
        reg   [EW:0]   t;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            sv   = p ^ q ^ r;
            cy   = (p[EW-2:0] & q[EW-2:0]) | (p[EW-2:0] & r[EW-2:0]) | (q[EW-2:0] & r[EW-2:0]);
            t    = {sv, 1'b1} + {cy, 1'b1, two};
            add3 = t[EW:1];
        end
    endfunction

    reg  [2:0]       state;
    reg  [SW-1:0]    a_w;
    // The merge compares s < U; it keeps their difference instead, e = U - s - 1, so that s < U is e's sign
    // bit (a register, not a comparison) and a step is one add: taking weight w makes e - w, emitting an
    // entry e + A_w (timing; the same decisions as the spec's s and U).
    reg  signed [EW-1:0] e;
    reg  [AW:0]      pc;                 // address of the next weight, 0..M
    reg  [16*NB-1:0] rw;                 // w[pc], w[pc+1] (MERGE = 2)
    reg  [AW:0]      i;                  // IndR entries emitted

    wire [SW-1:0] a_w_in  = sum_w >> AW;
    // U = (U0 * A_w >> 16) + 1 over three cycles (timing): two multipliers (pf_mul, operands and product
    // registered) take U0 and A_w with start and give, at the end of S_U, the partial products
    // U0 * A_w[15:0] and U0 * A_w[SW-1:16]; S_PRIME0 takes them into flip-flops beside the adder and
    // S_PRIME1 adds them: (p_lo + (p_hi << 16)) >> 16 = p_hi + (p_lo >> 16), as p_hi << 16 has no
    // fraction bits.  U is first read in S_MERGE, so the cycle count does not change.
    wire take_u = (state == S_IDLE) && start;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [31:0]    p_lo;                          // the low 16 bits are the fraction U drops
    /* verilator lint_on UNUSEDSIGNAL */
    wire [AW+15:0] p_hi;
    reg  [15:0]    p_lo_q;
    reg  [AW+15:0] p_hi_q;
    pf_mul #(.AW(16), .BW(16), .PW(32), .SIGNED(0)) u_mul_lo (
        .clk(clk), .a_ce(take_u), .p_ce(state == S_U), .a(u0), .b(a_w_in[15:0]), .p(p_lo));
    pf_mul #(.AW(16), .BW(AW), .PW(AW + 16), .SIGNED(0)) u_mul_hi (
        .clk(clk), .a_ce(take_u), .p_ce(state == S_U), .a(u0), .b(a_w_in[SW-1:16]), .p(p_hi));

    // ------------------------------------------------------------ the weights ahead: w[pc] ... w[pc+3]
    wire [15:0] win0, win1, win2, win3;
    generate
        if (NB == 1) begin : g_win1
            assign win0 = rw;                                   // registered
            assign win1 = w_rdata;                              // in flight
            assign win2 = 16'd0;
            assign win3 = 16'd0;
        end else begin : g_win2
            assign win0 = rw[15:0];
            assign win1 = rw[31:16];
            assign win2 = w_rdata[15:0];                        // in flight on read port 0
            assign win3 = w_rdata[31:16];                       // and 1
        end
    endgenerate

    // ------------------------------------------------------------ the merge's steps in this cycle
    // Every candidate for the next e is a sum of registers, made in parallel; the steps' decisions only
    // choose among them.
    wire signed [EW-1:0] w0e  = {{(EW-16){1'b0}}, win0};
    wire signed [EW-1:0] w1e  = {{(EW-16){1'b0}}, win1};
    wire signed [EW-1:0] awe  = {{(EW-SW){1'b0}}, a_w};
    wire signed [EW-1:0] e_a  = e - w0e;                   // step 1 takes w[pc]
    wire signed [EW-1:0] e_b  = e + awe;                   // step 1 emits
    // Step 1, from the registers.
    wire          need1  = !e[EW-1];                    // s < U: take the next weight
    wire          emit1  = !need1;
    wire          last1  = emit1 && (i == P_MM1);       // the last IndR entry
    wire [AW-1:0] pc1    = pc[AW-1:0] + {{(AW-1){1'b0}}, need1};   // (the IndR entry of step 2)
    wire [AW:0]   i1     = i + {{AW{1'b0}}, emit1};
    wire signed [EW-1:0] e1 = need1 ? e_a : e_b;
    // Step 2 (MERGE = 2), from step 1's results: the next merge step, or, after the last IndR entry, the
    // first tail weight (there is one: M + pc steps are done after an even number of them).  Its weight is
    // w[pc1]: w[pc + 1] after a take, w[pc] after an emit.
    wire          step2  = TWO && !last1;
    wire          need2  = need1 ? !e_a[EW-1] : !e_b[EW-1];
    wire          add2   = step2 && need2;
    wire          emit2  = step2 && !need2;
    wire          tail2  = TWO && last1;
    wire          last2  = emit2 && (i1 == P_MM1);
    // pc_next = pc + adv, chosen among sums of registers (`keep`: not shared back into one adder after the
    // decisions), and whether it reaches M, chosen among compares of registers (timing).
    localparam [AW:0] P_1 = 1, P_2 = 2, P_MM2 = P_M - P_2;
    (* keep *) wire [AW:0] pc_p1 = pc + P_1;
    (* keep *) wire [AW:0] pc_p2 = pc + P_2;
    wire [AW:0]   pc_next = (adv == 2'd0) ? pc : (adv == 2'd1) ? pc_p1 : pc_p2;
    wire          end_next = (adv == 2'd0) ? (pc == P_M) : (adv == 2'd1) ? (pc == P_MM1) : (pc == P_MM2);
    wire          fin    = last1 || last2;              // the merge is over: the tail, or done
    wire [1:0]    adv    = {1'b0, need1} + {1'b0, add2 || tail2};   // weights taken: pc_next - pc
    // The two-step candidates are each one adder after one LUT level: a carry-save layer takes the three
    // operands to two, and -w = ~w + 1 puts the constant in the adder's free low bits (timing: not two
    // carry chains one after the other).
    wire signed [EW-1:0] e_aa = add3(e, ~w0e, ~w1e, 1'b1);    // take, take: e - w[pc] - w[pc+1]
    wire signed [EW-1:0] e_ab = add3(e, awe, ~w0e, 1'b0);     // take, emit = emit, take: e + A_w - w[pc]
    wire signed [EW-1:0] e_bb = e + {awe[EW-2:0], 1'b0};      // emit, emit: e + 2 A_w
    wire signed [EW-1:0] e2   = !step2       ? e1 :
                                need1 && add2 ? e_aa :
                                need1 || add2 ? e_ab : e_bb;

    // ------------------------------------------------------------ weight reads
    // The next MERGE weights past the registers are read for the next cycle: w[p] (and w[p+1]), p = pc_next + NB.
    // (Modulo M: an address past the last weight reads one that is never used.)  pc_next = pc + adv, adv the
    // weights this cycle's steps take (0 to MERGE), so p = pb[adv] with pb[j] = pc + NB + j (modulo 2^AW).
    // The four pb[j] are registers of their own, moved on with pc by the weights taken, and the steps'
    // late decisions only choose among them (timing: the memories' address is one select after
    // flip-flops, no carry chain).  Set with pc in S_PRIME1, read only in S_MERGE.
    localparam [AW-1:0] A1 = 1, A2 = 2, A3 = 3;
    reg  [AW-1:0] pb0, pb1, pb2, pb3;
    wire [AW-1:0] pb4 = pb3 + A1;
    wire [AW-1:0] pb5 = pb3 + A2;
    always @(posedge clk) begin
        if (state == S_PRIME1) begin
            pb0 <= P_NB[AW-1:0];
            pb1 <= P_NB[AW-1:0] + A1;
            pb2 <= P_NB[AW-1:0] + A2;
            pb3 <= P_NB[AW-1:0] + A3;
        end else if (state == S_MERGE) begin
            case (adv)
                2'd0:    begin pb0 <= pb0; pb1 <= pb1; pb2 <= pb2; pb3 <= pb3; end
                2'd1:    begin pb0 <= pb1; pb1 <= pb2; pb2 <= pb3; pb3 <= pb4; end
                default: begin pb0 <= pb2; pb1 <= pb3; pb2 <= pb4; pb3 <= pb5; end
            endcase
        end
    end
    reg  [AW-1:0] p_rd, p_rd1;                          // w[p] and w[p + 1]
    always @* begin
        case (state)
            S_PRIME1: begin
                p_rd  = P_NB[AW-1:0];
                p_rd1 = P_NB[AW-1:0] + A1;
            end
            S_MERGE: begin
                case (adv)
                    2'd0:    begin p_rd = pb0; p_rd1 = pb1; end
                    2'd1:    begin p_rd = pb1; p_rd1 = pb2; end
                    default: begin p_rd = pb2; p_rd1 = pb3; end
                endcase
            end
            default: begin                               // w[0] and w[1], for the first merge step
                p_rd  = {AW{1'b0}};
                p_rd1 = A1;
            end
        endcase
    end
    generate
        if (NB == 1) begin : g_rd1
            assign w_raddr = p_rd;
            wire unused_rd1 = &{1'b0, p_rd1};
        end else begin : g_rd2
            assign w_raddr = {p_rd1, p_rd};
        end
    endgenerate

    // ------------------------------------------------------------ IndR in NB banks
    // Up to NB writes a cycle (a, then b), to neighbouring entries, so never two to one bank.  An entry
    // lands NB cycles after it is emitted (pf_ram_banked), the last one at most two edges after done rises;
    // entry j is first read at slot j of the next iteration, which the bank starts two edges after done at
    // the earliest (docs/spec.md section 14), so every entry is in place before it is read.
    reg           ra_v, rb_v;
    reg  [AW-1:0] ra_a, rb_a, ra_d, rb_d;
    always @* begin
        ra_v = (state == S_MERGE) && emit1; ra_a = i[AW-1:0];  ra_d = pc[AW-1:0] - 1'b1;
        rb_v = (state == S_MERGE) && emit2; rb_a = i1[AW-1:0]; rb_d = pc1 - 1'b1;
    end

    pf_ram_banked #(.W(AW), .D(M), .NB(NB)) u_indr (
        .clk(clk), .a_we(ra_v), .a_addr(ra_a), .a_wdata(ra_d), .b_we(rb_v), .b_addr(rb_a), .b_wdata(rb_d),
        .raddr(ir_raddr), .rdata(ir_rdata));

    // ------------------------------------------------------------ control
    // The state and done have the reset; the datapath registers below follow the state without one (each
    // is set before it is read in every resampling), so the reset is not part of their enables (timing).
    always @(posedge clk) begin
        if (rst) begin
            state <= S_IDLE;
            done  <= 1'b0;
        end else begin
            case (state)
                S_IDLE: begin
                    if (start) begin
                        done  <= 1'b0;
                        state <= S_U;
                    end
                end
                S_U:      state <= S_PRIME0;
                S_PRIME0: state <= S_PRIME1;
                S_PRIME1: state <= S_MERGE;
                S_MERGE: begin
                    if (fin) begin
                        if (end_next) begin                  // pc_next == M
                            done  <= 1'b1;
                            state <= S_IDLE;
                        end else begin
                            state <= S_TAIL;
                        end
                    end
                end
                S_TAIL: begin
                    if (pc == P_TL) begin
                        done  <= 1'b1;
                        state <= S_IDLE;
                    end
                end
                default: state <= S_IDLE;
            endcase
        end
    end

    always @(posedge clk) begin
        case (state)
            S_IDLE: begin
                if (start) begin
                    a_w <= a_w_in;
                end
            end
            S_U: begin
                i    <= {(AW+1){1'b0}};
            end
            S_PRIME0: begin
                p_lo_q <= p_lo[31:16];
                p_hi_q <= p_hi;
            end
            S_PRIME1: begin
                e  <= {2'b00, p_hi_q} + {{(EW-16){1'b0}}, p_lo_q};      // U - 1 (s = 0)
                rw <= w_rdata;            // w[0] (and w[1], one from each bank)
                pc <= {(AW+1){1'b0}};
            end
            S_MERGE: begin
                e  <= e2;
                i  <= i1 + {{AW{1'b0}}, emit2};
                pc <= pc_next;
                // the window moves on by the weights taken
                rw[15:0] <= (adv == 2'd0) ? win0 : (adv == 2'd1) ? win1 : win2;
                if (NB == 2) begin
                    rw[16*NB-1 -: 16] <= (adv == 2'd0) ? win1 : (adv == 2'd1) ? win2 : win3;
                end
            end
            S_TAIL: begin
                pc <= pc + P_NB;
            end
            default: ;
        endcase
    end

endmodule

`resetall
