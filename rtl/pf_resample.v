// Resampling unit of one sub-filter: systematic resampling over un-normalised
// weights (docs/spec.md section 8), with the IndR and IndD memories.
//
//   A_w = Sum_w >> log2(M);  U = ((U0 * A_w) >> 16) + 1
//   merge: each cycle either adds the next weight to the running sum s
//   (recording a discard when s stays below U) or emits IndR[i] and raises
//   U by A_w; then the tail addresses that were never walked past go to IndD.
//
// Cycles from start to done: 3 + 2M at most (1 for U, 2 to prime the weight
// read, one per weight added, one per IndR entry, one per tail discard).
// The weight memory has a registered read port; the merge keeps w[p+1] in a
// register and w[p+2] in flight, so a weight can be added every cycle.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_resample #(
    parameter M  = 32,
    parameter AW = $clog2(M)
) (
    input  wire            clk,
    input  wire            rst,
    input  wire            start,        // pulse; sum_w and u0 stable from here to done
    input  wire [AW+15:0]  sum_w,
    input  wire [15:0]     u0,
    // weight memory read port
    output reg  [AW-1:0]   w_raddr,
    input  wire [15:0]     w_rdata,
    // IndR / IndD read ports for the sampling unit (registered)
    input  wire [AW-1:0]   ir_raddr,
    output wire [AW-1:0]   ir_rdata,
    input  wire [AW-1:0]   id_raddr,
    output wire [AW-1:0]   id_rdata,
    output reg             done          // high from the end of resampling to the next start
);

    localparam SW = AW + 16;             // Sum_w, A_w, s
    localparam UW = SW + 1;              // U can pass Sum_w by A_w after the last entry

    localparam [AW-1:0] A_ONE = 1;
    localparam [AW-1:0] A_TWO = 2;
    localparam [AW:0]   P_M   = M[AW:0];
    localparam [AW:0]   P_MM1 = P_M - 1'b1;

    localparam [2:0] S_IDLE   = 3'd0,
                     S_U      = 3'd1,
                     S_PRIME0 = 3'd2,
                     S_PRIME1 = 3'd3,
                     S_MERGE  = 3'd4,
                     S_TAIL   = 3'd5;

    reg  [2:0]    state;
    reg  [SW-1:0] a_w;
    reg  [UW-1:0] u;
    reg  [SW-1:0] s;
    reg  [AW:0]   pc;                    // address of w_next, 0..M
    reg  [15:0]   w_next;                // w[pc]
    reg  [AW:0]   i;                     // IndR entries emitted
    reg  [AW-1:0] m;                     // IndD entries written

    wire [SW-1:0] a_w_in  = sum_w >> AW;
    // U = (U0 * A_w >> 16) + 1 over two cycles (timing): S_U registers the two partial products
    // U0 * A_w[15:0] and U0 * A_w[SW-1:16] (each one multiplier), S_PRIME0 adds them:
    // (p_lo + (p_hi << 16)) >> 16 = p_hi + (p_lo >> 16), as p_hi << 16 has no fraction bits.
    // U is first read in S_MERGE, so the cycle count does not change.
    reg  [15:0]    p_lo;                        // U0 * A_w[15:0] >> 16
    reg  [AW+15:0] p_hi;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [31:0]    p_lo_in = u0 * a_w[15:0];      // the low 16 bits are the fraction U drops
    /* verilator lint_on UNUSEDSIGNAL */
    wire [AW+15:0] p_hi_in = u0 * a_w[SW-1:16];
    // s + w never passes Sum_w < 2^SW, so SW bits hold it.
    wire [SW-1:0] s_add   = s + {{(SW-16){1'b0}}, w_next};
    wire          need    = ({1'b0, s} < u);          // s < U: take the next weight
    wire          discard = ({1'b0, s_add} < u);

    // IndR / IndD memories
    reg           ir_we, id_we;
    reg  [AW-1:0] ir_waddr, id_waddr;
    reg  [AW-1:0] ir_wdata, id_wdata;

    pf_ram_dp #(.W(AW), .D(M), .AW(AW)) u_indr (
        .clk(clk), .we(ir_we), .waddr(ir_waddr), .wdata(ir_wdata),
        .re(1'b1), .raddr(ir_raddr), .rdata(ir_rdata));
    pf_ram_dp #(.W(AW), .D(M), .AW(AW)) u_indd (
        .clk(clk), .we(id_we), .waddr(id_waddr), .wdata(id_wdata),
        .re(1'b1), .raddr(id_raddr), .rdata(id_rdata));

    // Weight read address: hold w[pc+1] on the RAM output, or move to w[pc+2].
    always @* begin
        case (state)
            S_PRIME0: w_raddr = {AW{1'b0}};
            S_PRIME1: w_raddr = A_ONE;
            S_MERGE:  w_raddr = need ? pc[AW-1:0] + A_TWO : pc[AW-1:0] + A_ONE;
            default:  w_raddr = {AW{1'b0}};
        endcase
    end

    always @(posedge clk) begin
        ir_we <= 1'b0;
        id_we <= 1'b0;
        if (rst) begin
            state <= S_IDLE;
            done  <= 1'b0;
        end else begin
            case (state)
                S_IDLE: begin
                    if (start) begin
                        done  <= 1'b0;
                        a_w   <= a_w_in;
                        state <= S_U;
                    end
                end
                S_U: begin
                    p_lo  <= p_lo_in[31:16];
                    p_hi  <= p_hi_in;
                    s     <= {SW{1'b0}};
                    i     <= {(AW+1){1'b0}};
                    m     <= {AW{1'b0}};
                    state <= S_PRIME0;
                end
                S_PRIME0: begin
                    u     <= {1'b0, p_hi} + {{(UW-16){1'b0}}, p_lo} + 1'b1;
                    state <= S_PRIME1;
                end
                S_PRIME1: begin
                    w_next <= w_rdata;           // w[0]
                    pc     <= {(AW+1){1'b0}};
                    state  <= S_MERGE;
                end
                S_MERGE: begin
                    if (need) begin
                        s      <= s_add;
                        w_next <= w_rdata;       // w[pc+1]
                        pc     <= pc + 1'b1;
                        if (discard) begin
                            id_we    <= 1'b1;
                            id_waddr <= m;
                            id_wdata <= pc[AW-1:0];
                            m        <= m + 1'b1;
                        end
                    end else begin
                        ir_we    <= 1'b1;
                        ir_waddr <= i[AW-1:0];
                        ir_wdata <= pc[AW-1:0] - 1'b1;
                        u        <= u + {1'b0, a_w};
                        i        <= i + 1'b1;
                        if (i == P_MM1) begin
                            if (pc == P_M) begin
                                done  <= 1'b1;
                                state <= S_IDLE;
                            end else begin
                                state <= S_TAIL;
                            end
                        end
                    end
                end
                S_TAIL: begin
                    id_we    <= 1'b1;
                    id_waddr <= m;
                    id_wdata <= pc[AW-1:0];
                    m        <= m + 1'b1;
                    pc       <= pc + 1'b1;
                    if (pc == P_MM1) begin
                        done  <= 1'b1;
                        state <= S_IDLE;
                    end
                end
                default: state <= S_IDLE;
            endcase
        end
    end

endmodule

`resetall
