// Sensor trust (docs/spec.md section 18): per photodiode the length of its present run of 1s and of 0s,
// and the word of the photodiodes distrusted this step.
//
// A start sets every run of 1s to 0 and every run of 0s to 255, so that a photodiode is distrusted until it
// has read a 1.  Each step's word (`take`, once per step) lengthens sensor j's run of its bit (saturating at
// 255) and ends the other; sensor j is then distrusted while its run of 1s is cfg_on or longer, or its run
// of 0s cfg_off or longer, 0 turning a test off (both 0: the paper's filter, never a distrusted sensor).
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

    reg  [8*NS-1:0] ones, zeros;          // sensor j's runs in bits [8j +: 8]
    reg  [8*NS-1:0] ones_n, zeros_n;      // after this step's word
    reg  [NS-1:0]   bad_n;

    integer j;
    always @* begin
        for (j = 0; j < NS; j = j + 1) begin
            if (z[j]) begin
                ones_n[8*j +: 8]  = (ones[8*j +: 8] == 8'hFF) ? 8'hFF : ones[8*j +: 8] + 8'd1;
                zeros_n[8*j +: 8] = 8'd0;
            end else begin
                ones_n[8*j +: 8]  = 8'd0;
                zeros_n[8*j +: 8] = (zeros[8*j +: 8] == 8'hFF) ? 8'hFF : zeros[8*j +: 8] + 8'd1;
            end
            bad_n[j] = ((cfg_on != 8'd0) && (ones_n[8*j +: 8] >= cfg_on)) ||
                       ((cfg_off != 8'd0) && (zeros_n[8*j +: 8] >= cfg_off));
        end
    end

    always @(posedge clk) begin
        if (rst || start) begin
            ones     <= {(8*NS){1'b0}};
            zeros    <= {(8*NS){1'b1}};
            distrust <= {NS{1'b0}};
        end else if (take) begin
            ones     <= ones_n;
            zeros    <= zeros_n;
            distrust <= bad_n;
        end
    end

endmodule

`resetall
