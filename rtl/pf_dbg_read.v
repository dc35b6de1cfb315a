// The bank's debug read (pf_bank, READ): a read of sub-filter k at addr, taken while the bank is idle (no
// step can start until it has been answered).  The address is registered for the K sub-filters' memories
// (the weight is out a cycle later, the particle two: pf_sampling keeps its memory's word in flip-flops),
// every sub-filter's word is registered as it is out (a block RAM's read leaves no time for the K-way
// select in its cycle), then the chosen one is registered for the answer, a pulse on rvalid, so its
// latency is nobody's assumption.  pend says which of the four stages hold a read.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_dbg_read #(
    parameter K    = 8,
    parameter M    = 32,
    parameter DIMS = 2
) (
    input  wire                  clk,
    input  wire                  rst,
    input  wire                  take,          // a read is taken in this cycle
    input  wire [((K > 1) ? $clog2(K) : 1)-1:0] k,
    input  wire [$clog2(M)-1:0]  addr,
    output reg  [$clog2(M)-1:0]  addr_q,        // to the sub-filters' memories
    input  wire [K*16-1:0]       dx,            // the K sub-filters' words at addr_q
    input  wire [K*16-1:0]       dy,
    /* verilator lint_off UNUSEDSIGNAL */
    input  wire [K*16-1:0]       dh,            // DIMS = 3 only
    /* verilator lint_on UNUSEDSIGNAL */
    input  wire [K*16-1:0]       dw,
    output reg  [3:0]            pend,          // reads in flight: the RAM reads, the K words, the answer
    output reg                   rvalid,
    output reg  [15:0]           x,
    output reg  [15:0]           y,
    output wire [15:0]           h,             // DIMS = 3 (0 otherwise)
    output reg  [15:0]           w
);

    localparam KW = (K > 1) ? $clog2(K) : 1;

    reg [KW-1:0]   k_q, k_qq, k_q3, k_q4;
    reg [K*16-1:0] dx_q, dy_q, dw_q;
    always @(posedge clk) begin
        pend   <= rst ? 4'b0000 : {pend[2:0], take};
        rvalid <= rst ? 1'b0 : pend[3];
        if (take) begin
            k_q    <= k;
            addr_q <= addr;
        end
        k_qq <= k_q;
        k_q3 <= k_qq;
        k_q4 <= k_q3;
        if (pend[1]) begin
            dw_q <= dw;
        end
        if (pend[2]) begin
            dx_q <= dx;
            dy_q <= dy;
        end
        if (pend[3]) begin
            x <= dx_q[16*k_q4 +: 16];
            y <= dy_q[16*k_q4 +: 16];
            w <= dw_q[16*k_q4 +: 16];
        end
    end

    generate
        if (DIMS == 3) begin : g_h
            reg [K*16-1:0] dh_q;
            reg [15:0]     h_q;
            always @(posedge clk) begin
                if (pend[2]) begin
                    dh_q <= dh;
                end
                if (pend[3]) begin
                    h_q <= dh_q[16*k_q4 +: 16];
                end
            end
            assign h = h_q;
        end else begin : g_flat
            assign h = 16'd0;
        end
    endgenerate

endmodule

`resetall
