// One sub-filter: sampling and routing, importance, resampling, and the
// weight memory between them (docs/spec.md section 13).  K of these sit in a
// ring inside pf_bank, all driven by the bank's controller in lockstep.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module subfilter #(
    parameter M     = 32,
    parameter MERGE = 1,            // the resampler's merge steps a cycle (pf_resample)
    parameter DIMS  = 2             // 2, or 3 (spec 17: the h coordinate, 16 sectors, two words a slot)
) (
    input  wire                clk,
    input  wire                rst,
    // controller (shared by all sub-filters)
    input  wire                a_valid,
    input  wire                a_first,     // the cycle after slot 0's issue: the iteration's sums clear
    input  wire [$clog2(M)-1:0] a_slot,
    input  wire [$clog2(M)-1:0] a_next,      // the slot issued in the next cycle (0 while none is)
    input  wire                a_last,
    input  wire                init,
    input  wire [15:0]         init_x,
    input  wire [15:0]         init_y,
    input  wire [15:0]         init_h,      // DIMS = 3
    input  wire [15:0]         scale,
    input  wire [15:0]         word,        // this sub-filter's LFSR word
    input  wire [15:0]         word_hi,     // DIMS = 3: the slot's second word
    input  wire                word_valid,  // a pulse: `word` is a new draw's
    input  wire                word_u0,     // its tag: the U0 draw (after the last slot), else a slot's noise
    input  wire                rs_start,
    // measurement and weight values
    input  wire [15:0]         ugv_x,
    input  wire [15:0]         ugv_y,
    input  wire [15:0]         ugv_h,       // DIMS = 3
    input  wire [11:0]         heading,
    input  wire [8*(DIMS-1)-1:0] z,         // 8 sensors, 16 in 3D
    input  wire [15:0]         w0,
    input  wire [15:0]         w1,
    input  wire [8*(DIMS-1)-1:0] distrust,  // sensor trust (pf_trust): held for the step, as z
    input  wire [15:0]         wn,
    // ring
    output wire [15:0]         route_out_x,
    output wire [15:0]         route_out_y,
    input  wire [15:0]         route_in_x,
    input  wire [15:0]         route_in_y,
    output wire [15:0]         route_out_h, // DIMS = 3 (0 otherwise)
    input  wire [15:0]         route_in_h,
    // results
    output wire [$clog2(M)+15:0] sum_x,
    output wire [$clog2(M)+15:0] sum_y,
    output wire [$clog2(M)+15:0] sum_h,     // DIMS = 3 (0 otherwise)
    output wire [8*(DIMS-1)*($clog2(M)+1)-1:0] counts,
    output wire                imp_done,    // pulse: the last weight is written
    output wire                rs_done,     // level: resampling finished
    // debug read while idle: the weight at dbg_addr one cycle later, the particle two (pf_sampling's pram_q)
    input  wire                dbg_sel,
    input  wire [$clog2(M)-1:0] dbg_addr,
    output wire [15:0]         dbg_x,
    output wire [15:0]         dbg_y,
    output wire [15:0]         dbg_h,       // DIMS = 3 (0 otherwise)
    output wire [15:0]         dbg_w
);

    localparam AW = $clog2(M);

    wire [AW-1:0] ir_raddr, ir_rdata;
    wire          s_valid, s_last;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [15:0]   s_x, s_y;                 // the sampled X, Y: the importance unit takes its own copy, i_x, i_y
    /* verilator lint_on UNUSEDSIGNAL */
    wire [15:0]   s_h, i_x, i_y;
    wire [AW-1:0] s_waddr;

    pf_sampling #(.M(M), .DIMS(DIMS)) u_sampling (
        .clk(clk), .rst(rst),
        .a_valid(a_valid), .a_first(a_first), .a_slot(a_slot), .a_next(a_next), .a_last(a_last),
        .init(init), .init_x(init_x), .init_y(init_y), .init_h(init_h), .scale(scale), .word(word),
        .word_hi(word_hi), .word_valid(word_valid && !word_u0),
        .ir_raddr(ir_raddr), .ir_rdata(ir_rdata),
        .route_out_x(route_out_x), .route_out_y(route_out_y), .route_out_h(route_out_h),
        .route_in_x(route_in_x), .route_in_y(route_in_y), .route_in_h(route_in_h),
        .out_valid(s_valid), .out_last(s_last), .out_x(s_x), .out_y(s_y), .out_h(s_h), .out_waddr(s_waddr),
        .imp_x(i_x), .imp_y(i_y),
        .sum_x(sum_x), .sum_y(sum_y), .sum_h(sum_h),
        .dbg_sel(dbg_sel), .dbg_addr(dbg_addr), .dbg_x(dbg_x), .dbg_y(dbg_y), .dbg_h(dbg_h)
    );

    // The step's measurement, copied next to this sub-filter's importance unit (the bank's registers
    // reach every sub-filter; `keep`: yosys would merge the K copies back into one).  The bank takes
    // them with the step and holds them for the iteration; the copy follows a cycle later, and the first
    // particle reaches the importance unit five cycles after the step is taken, so it always sees them.
    reg  [15:0]   ugv_x_q, ugv_y_q, ugv_h_q;
    reg  [11:0]   heading_q;
    reg  [8*(DIMS-1)-1:0] z_q, distrust_q;   // the trust's word: set two edges after the step is taken
    (* keep *) always @(posedge clk) begin
        ugv_x_q    <= ugv_x;
        ugv_y_q    <= ugv_y;
        ugv_h_q    <= ugv_h;
        heading_q  <= heading;
        z_q        <= z;
        distrust_q <= distrust;
    end

    wire          w_we;
    wire [AW-1:0] w_waddr;
    wire [15:0]   w_wdata;
    wire [AW+15:0] sum_w;

    pf_importance #(.M(M), .DIMS(DIMS)) u_importance (
        .clk(clk), .rst(rst),
        .clear(a_first),
        .in_valid(s_valid), .in_last(s_last), .in_x(i_x), .in_y(i_y), .in_h(s_h), .in_waddr(s_waddr),
        .ugv_x(ugv_x_q), .ugv_y(ugv_y_q), .ugv_h(ugv_h_q), .heading(heading_q), .z(z_q), .w0(w0), .w1(w1),
        .distrust(distrust_q), .wn(wn),
        .w_we(w_we), .w_waddr(w_waddr), .w_wdata(w_wdata),
        .sum_w(sum_w), .counts(counts), .done(imp_done)
    );

    // Weight memory: written by the importance unit, read by the resampler (MERGE read ports), and
    // through read port 0 by the debug port while idle; read port 1 is the resampler's alone (no debug
    // select on its address: it was the two-step merge's critical path).
    wire [MERGE*AW-1:0] rs_raddr;
    wire [MERGE*AW-1:0] w_raddr;
    wire [MERGE*16-1:0] w_rdata;
    assign w_raddr[AW-1:0] = dbg_sel ? dbg_addr : rs_raddr[AW-1:0];
    generate
        if (MERGE == 2) begin : g_port1
            assign w_raddr[2*AW-1:AW] = rs_raddr[2*AW-1:AW];
        end
    endgenerate
    pf_wram #(.M(M), .NB(MERGE)) u_wram (
        .clk(clk), .we(w_we), .waddr(w_waddr), .wdata(w_wdata), .raddr(w_raddr), .rdata(w_rdata)
    );
    assign dbg_w = w_rdata[15:0];

    reg [15:0] u0;
    always @(posedge clk) begin
        if (word_valid && word_u0) begin
            u0 <= word;
        end
    end

    pf_resample #(.M(M), .MERGE(MERGE)) u_resample (
        .clk(clk), .rst(rst),
        .start(rs_start), .sum_w(sum_w), .u0(u0),
        .w_raddr(rs_raddr), .w_rdata(w_rdata),
        .ir_raddr(ir_raddr), .ir_rdata(ir_rdata),
        .done(rs_done)
    );

endmodule

`resetall
