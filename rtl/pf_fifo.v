// Synchronous FIFO, valid/ready on both sides, with a registered output.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_fifo #(
    parameter W  = 9,
    parameter D  = 64                      // a power of two
) (
    input  wire         clk,
    input  wire         rst,
    input  wire         s_valid,
    output wire         s_ready,
    input  wire [W-1:0] s_data,
    output wire         m_valid,
    input  wire         m_ready,
    output wire [W-1:0] m_data
);

    localparam AW = $clog2(D);

    generate
        if ((D & (D - 1)) != 0 || D < 2) begin : g_bad
            pf_fifo_parameter_error_D_must_be_a_power_of_two u_err ();
        end
    endgenerate

    // The memory is read without a clock (distributed RAM on every vendor; the block RAMs stay the
    // bank's: a 256-deep receive FIFO would otherwise take one on the ECP5), into an output register: the
    // consumer sees a flip-flop, not the read multiplexer of a deep memory (timing).  The word in the
    // output register is one of the D held, so the FIFO holds exactly D words as before; a word written
    // into an empty FIFO is offered one cycle later.
    (* ram_style = "distributed" *) reg [W-1:0] mem [0:D-1];
    reg [AW:0]  wp, rp;                    // rp: the next word to move into the output register
    reg         out_v;
    reg [W-1:0] out_d;

    wire [AW:0] in_mem = wp - rp;          // words in the memory, not counting the output register
    wire        full   = (in_mem == D[AW:0]) || (in_mem == D[AW:0] - 1'b1 && out_v);
    wire        load   = (wp != rp) && (!out_v || m_ready);

    assign s_ready = !full;
    assign m_valid = out_v;
    assign m_data  = out_d;

    always @(posedge clk) begin
        if (s_valid && !full) begin
            mem[wp[AW-1:0]] <= s_data;
        end
        if (load) begin
            out_d <= mem[rp[AW-1:0]];
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            wp    <= {(AW+1){1'b0}};
            rp    <= {(AW+1){1'b0}};
            out_v <= 1'b0;
        end else begin
            if (s_valid && !full) begin
                wp <= wp + 1'b1;
            end
            if (load) begin
                rp <= rp + 1'b1;
                out_v <= 1'b1;
            end else if (m_ready) begin
                out_v <= 1'b0;
            end
        end
    end

`ifdef FORMAL
    // ------------------------------------------------------------------ formal properties
    // Checked by tb/formal/formal_pf_fifo.v (make formal), which drives both sides freely.  The solver
    // picks any position fv_pick in the stream of accepted writes (counted modulo 2D, as the pointers
    // are): the word written there is the word read there, so none is lost, duplicated or reordered;
    // valid/ready say exactly what is held.  The invariants after them make the proof inductive: any
    // length of traffic, not only the bounded depth.
    (* anyconst *) reg [AW:0] fv_pick;
    reg  [AW:0]  fv_nw, fv_nr;               // words accepted and taken
    reg  [W-1:0] fv_pdata;                   // the word written at fv_pick
    reg          fv_pwritten;
    wire [AW:0]  fv_fill = fv_nw - fv_nr;
    reg          fv_held_unoffered;          // last cycle a word was held and none offered
    always @(posedge clk) begin
        fv_held_unoffered <= !rst && fv_fill != {(AW+1){1'b0}} && !m_valid;
        if (rst) begin
            fv_nw       <= {(AW+1){1'b0}};
            fv_nr       <= {(AW+1){1'b0}};
            fv_pwritten <= 1'b0;
        end else begin
            if (s_valid && s_ready) begin
                fv_nw <= fv_nw + 1'b1;
                if (fv_nw == fv_pick) begin
                    fv_pdata    <= s_data;
                    fv_pwritten <= 1'b1;
                end
            end
            if (m_valid && m_ready) begin
                fv_nr <= fv_nr + 1'b1;
            end
        end
    end
    localparam [AW:0] FV_D = D;
    always @* begin
        if (!rst) begin
            // the properties
            assert(fv_fill <= FV_D);                          // never more than D held
            if (m_valid) begin
                assert(fv_fill != {(AW+1){1'b0}});            // a word is offered only when one is held,
            end
            if (fv_held_unoffered) begin
                assert(m_valid);                              // and at the latest a cycle after it is held
            end
            assert(s_ready == (fv_fill != FV_D));             // one is taken exactly when there is room
            if (m_valid && fv_nr == fv_pick) begin
                assert(fv_pwritten && m_data == fv_pdata);    // the pick-th word out is the pick-th word in
            end
            // the induction invariants
            assert(wp == fv_nw && rp == fv_nr + {{AW{1'b0}}, out_v});
            if (out_v && fv_nr == fv_pick) begin
                assert(fv_pwritten && out_d == fv_pdata);
            end
            if (fv_pick - rp < wp - rp) begin
                assert(fv_pwritten && mem[fv_pick[AW-1:0]] == fv_pdata);
            end
        end
    end
`endif

endmodule

`resetall
