// Link statistics (docs/protocol.md, STATS): eight 32-bit counters, each raised by one in a cycle its
// strobe is high, all cleared by rst (a reset or a RESET frame), read as STATS's payload in its order.
// They wrap at 2^32 as the protocol's u32 fields do.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_link_stats (
    input  wire         clk,
    input  wire         rst,
    input  wire         good,           // a frame with a good CRC was taken
    input  wire         crc,            // a frame with a bad CRC
    input  wire         framing,        // bytes between flags that were no frame
    input  wire         overrun,        // a received byte was lost (the receive FIFO was full)
    input  wire         nack,           // a NACK was sent
    input  wire         step,           // the bank ran a step
    input  wire         replay,         // a STEP was answered from the cache
    input  wire         stop_err,       // the UART dropped a byte with a low stop bit
    output wire [255:0] counts          // n_good, n_crc, n_framing, n_overrun, n_nack, n_steps, n_replay, n_stop
);

    localparam NC = 8;
    wire [NC-1:0] inc = {good, crc, framing, overrun, nack, step, replay, stop_err};
    reg  [32*NC-1:0] n;                 // counter i at 32i, n_stop at 0
    integer i;
    always @(posedge clk) begin
        for (i = 0; i < NC; i = i + 1) begin
            if (rst) begin
                n[32*i +: 32] <= 32'd0;
            end else if (inc[i]) begin
                n[32*i +: 32] <= n[32*i +: 32] + 32'd1;
            end
        end
    end
    assign counts = n;

`ifdef FORMAL
    // ------------------------------------------------------------------ formal properties
    // Checked inside pf_cmd's proof (make formal): after a reset each counter is the number of cycles its
    // strobe was high since, modulo 2^32; the solver picks the counter fv_pick and follows it.
    (* anyconst *) reg [3:0] fv_pick;
    reg        fv_init;                  // a reset has been seen
    reg [31:0] fv_count;
    always @(posedge clk) begin
        if (rst) begin
            fv_init  <= 1'b1;
            fv_count <= 32'd0;
        end else if (fv_pick < NC && inc[fv_pick]) begin
            fv_count <= fv_count + 32'd1;
        end
    end
    always @* begin
        if (fv_init && !rst && fv_pick < NC) begin
            assert(n[32*fv_pick +: 32] == fv_count);
        end
    end
`endif

endmodule

`resetall
