// Sensor trust (docs/spec.md section 18): per photodiode the length of its present run of 1s and of 0s,
// and the word of the photodiodes distrusted this step.
//
// A start sets every run of 1s to 0 and every run of 0s to 255, so that a photodiode is distrusted until it
// has read a 1.  Each step's word (`take`, once per step) lengthens sensor j's run of its bit (saturating at
// 255) and ends the other; sensor j is then distrusted while its run of 1s is cfg_on or longer, or its run
// of 0s cfg_off or longer, 0 turning a test off (both 0: the paper's filter, never a distrusted sensor).
// The two runs are held as one run length and the bit it counts (below).
// `distrust` is registered at the edge after `take` and holds until the next; the bank takes the word as
// its first slot issues, 20 edges before the first particle's weight reads `distrust` (the CORDIC's
// latency; pf_bank).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_trust #(
    parameter NS = 8                      // sensors: 8, or 16 in 3D
) (
    input  wire          clk,
    input  wire          rst,
    input  wire          start,           // a run starts: the counters' start values
    input  wire          take,            // one step's word, a pulse per step
    input  wire [NS-1:0] z,
    input  wire [7:0]    cfg_on,          // a run of 1s this long distrusts (0: never)
    input  wire [7:0]    cfg_off,         // a run of 0s this long distrusts (0: never)
    output reg  [NS-1:0] distrust         // bit j: sensor j is distrusted this step
);

    generate
        if (NS != 8 && NS != 16) begin : g_bad_ns
            pf_trust_parameter_error_NS_must_be_8_or_16 u_err ();
        end
    endgenerate

    // Sensor j's runs as one run length and the bit it is of: of the spec's two runs one is always 0 (a bit ends
    // the other's run), so run[8j +: 8] is the run of 1s when v[j] is 1 and the run of 0s when v[j] is 0.  A
    // start (0 1s, 255 0s) is v = 0, run = 255.
    reg  [8*NS-1:0] run, run_n;
    reg  [NS-1:0]   v;
    reg  [NS-1:0]   bad_n;
    reg  [7:0]      r, lim;
    /* verilator lint_off UNUSEDSIGNAL */
    reg  [8:0]      diff;                 // run_n - lim: only diff[8], the borrow (run_n < lim), is read
    /* verilator lint_on UNUSEDSIGNAL */

    integer j;
    always @* begin
        for (j = 0; j < NS; j = j + 1) begin
            r = run[8*j +: 8];
            if (z[j] != v[j])
                run_n[8*j +: 8] = 8'd1;
            else
                run_n[8*j +: 8] = (r == 8'hFF) ? 8'hFF : r + 8'd1;
            lim = z[j] ? cfg_on : cfg_off;
            diff = {1'b0, run_n[8*j +: 8]} - {1'b0, lim};
            bad_n[j] = (lim != 8'd0) && !diff[8];
        end
    end

    always @(posedge clk) begin
        if (rst || start) begin
            run      <= {(8*NS){1'b1}};
            v        <= {NS{1'b0}};
            distrust <= {NS{1'b0}};
        end else if (take) begin
            run      <= run_n;
            v        <= z;
            distrust <= bad_n;
        end
    end

`ifdef FORMAL_PF_TRUST
    // ------------------------------------------------------------------ formal properties
    // Checked by tb/formal/formal_pf_trust.v (make formal, which defines FORMAL_PF_TRUST): the spec's two runs
    // per sensor (section 18, as pfhost.model.blocks.trust_update keeps them) beside the one run above, and
    // the distrusted word as the spec computes it from them.  distrust is the spec's in every cycle after a
    // reset, for any words, starts and steps, and thresholds that change at any time, and the one run is the
    // spec's two.  Bounded (the job's depth from reset): an induction step over these runs took the solvers
    // minutes; runs past 255 are tb/cocotb/test_pf_trust.py's.
    reg [8*NS-1:0] fv_ones, fv_zeros;
    reg [NS-1:0]   fv_distrust, fv_bad;
    reg [8*NS-1:0] fv_ones_n, fv_zeros_n;
    reg            fv_reset = 1'b0;          // a reset has been seen
    integer        fv_j, fv_k;
    always @* begin
        for (fv_j = 0; fv_j < NS; fv_j = fv_j + 1) begin
            fv_ones_n[8*fv_j +: 8]  = !z[fv_j] ? 8'd0 :
                                      (fv_ones[8*fv_j +: 8] == 8'hFF) ? 8'hFF : fv_ones[8*fv_j +: 8] + 8'd1;
            fv_zeros_n[8*fv_j +: 8] = z[fv_j] ? 8'd0 :
                                      (fv_zeros[8*fv_j +: 8] == 8'hFF) ? 8'hFF : fv_zeros[8*fv_j +: 8] + 8'd1;
            fv_bad[fv_j] = (cfg_on != 8'd0 && fv_ones_n[8*fv_j +: 8] >= cfg_on) ||
                           (cfg_off != 8'd0 && fv_zeros_n[8*fv_j +: 8] >= cfg_off);
        end
    end
    always @(posedge clk) begin
        if (rst) fv_reset <= 1'b1;
        if (rst || start) begin
            fv_ones     <= {(8*NS){1'b0}};
            fv_zeros    <= {(8*NS){1'b1}};
            fv_distrust <= {NS{1'b0}};
        end else if (take) begin
            fv_ones     <= fv_ones_n;
            fv_zeros    <= fv_zeros_n;
            fv_distrust <= fv_bad;
        end
    end
    always @* begin
        if (fv_reset) begin
            assert (distrust == fv_distrust);
            for (fv_k = 0; fv_k < NS; fv_k = fv_k + 1) begin
                assert (fv_ones[8*fv_k +: 8]  == (v[fv_k] ? run[8*fv_k +: 8] : 8'd0));
                assert (fv_zeros[8*fv_k +: 8] == (v[fv_k] ? 8'd0 : run[8*fv_k +: 8]));
            end
        end
    end
`endif

endmodule

`resetall
