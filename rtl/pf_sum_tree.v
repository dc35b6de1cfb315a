// Pipelined adder tree: the sum of K inputs in log2(K) register levels.
// Used by the mean estimation block (signed positions) and the sector check
// (unsigned counts).  Level l holds K >> l partial sums of OW bits.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_sum_tree #(
    parameter K      = 8,              // inputs, a power of two
    parameter IW     = 16,             // input width
    parameter OW     = 19,             // output width, at least IW + log2(K)
    parameter SIGNED = 1
) (
    input  wire          clk,
    input  wire          rst,
    input  wire          in_valid,
    input  wire [K*IW-1:0] in_data,    // input j in in_data[j*IW +: IW]
    output wire          out_valid,     // LK + 1 cycles after in_valid
    output wire [OW-1:0] out_sum
);

    localparam LK = $clog2(K);

    generate
        if ((K & (K - 1)) != 0 || K < 1) begin : g_bad_k
            pf_sum_tree_parameter_error_K_must_be_a_power_of_two u_err ();
        end
        if (OW < IW + LK) begin : g_bad_ow
            pf_sum_tree_parameter_error_OW_too_narrow u_err ();
        end
    endgenerate

    // Node e of the tree: leaves 0..K-1 (the registered inputs), then level 1,
    // level 2, ...; level l starts at node 2K - 2(K >> l).  The root is node 2K - 2.
    // A node of level l holds IW + l bits (no sum can need more), extended to OW
    // on the node wires.
    localparam NODES = 2 * K - 1;
    wire [OW-1:0] node [0:NODES-1];
    reg  [LK:0]   v_q;

    genvar j, l;
    generate
        for (j = 0; j < K; j = j + 1) begin : g_leaf
            reg [IW-1:0] q;
            always @(posedge clk) begin
                if (in_valid) begin             // data moves only with valid inputs
                    q <= in_data[j*IW +: IW];
                end
            end
            if (OW == IW) begin : g_w
                assign node[j] = q;
            end else if (SIGNED != 0) begin : g_s
                assign node[j] = {{(OW-IW){q[IW-1]}}, q};
            end else begin : g_u
                assign node[j] = {{(OW-IW){1'b0}}, q};
            end
        end
        for (l = 1; l <= LK; l = l + 1) begin : g_level
            for (j = 0; j < (K >> l); j = j + 1) begin : g_node
                localparam SRC = 2 * K - 2 * (K >> (l - 1)) + 2 * j;
                localparam DST = 2 * K - 2 * (K >> l) + j;
                localparam LW  = IW + l;
                // The sources are level l - 1 nodes: their bits above LW - 1 are extension.
                /* verilator lint_off UNUSEDSIGNAL */
                wire [OW-1:0] na = node[SRC];
                wire [OW-1:0] nb = node[SRC + 1];
                /* verilator lint_on UNUSEDSIGNAL */
                reg  [LW-1:0] q;
                always @(posedge clk) begin
                    if (v_q[l-1]) begin
                        q <= na[LW-1:0] + nb[LW-1:0];
                    end
                end
                if (OW == LW) begin : g_w
                    assign node[DST] = q;
                end else if (SIGNED != 0) begin : g_s
                    assign node[DST] = {{(OW-LW){q[LW-1]}}, q};
                end else begin : g_u
                    assign node[DST] = {{(OW-LW){1'b0}}, q};
                end
            end
        end
        if (LK == 0) begin : g_v1
            always @(posedge clk) begin
                v_q <= rst ? 1'b0 : in_valid;
            end
        end else begin : g_vn
            always @(posedge clk) begin
                v_q <= rst ? {(LK+1){1'b0}} : {v_q[LK-1:0], in_valid};
            end
        end
    endgenerate

    assign out_sum   = node[NODES-1];
    assign out_valid = v_q[LK];

endmodule

`resetall
