// Synchronous first-word-fall-through FIFO, valid/ready on both sides.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_fifo #(
    parameter W  = 9,
    parameter D  = 64,                     // a power of two
    parameter AW = $clog2(D)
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

    generate
        if ((D & (D - 1)) != 0 || D < 2) begin : g_bad
            pf_fifo_parameter_error_D_must_be_a_power_of_two u_err ();
        end
    endgenerate

    // Read without a clock (first word falls through): distributed RAM on every vendor, the block RAMs
    // stay the bank's (a 256-deep receive FIFO would otherwise take one on the ECP5).
    (* ram_style = "distributed" *) reg [W-1:0] mem [0:D-1];
    reg [AW:0]  wp, rp;

    wire empty = (wp == rp);
    wire full  = (wp[AW-1:0] == rp[AW-1:0]) && (wp[AW] != rp[AW]);

    assign s_ready = !full;
    assign m_valid = !empty;
    assign m_data  = mem[rp[AW-1:0]];

    always @(posedge clk) begin
        if (s_valid && !full) begin
            mem[wp[AW-1:0]] <= s_data;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            wp <= {(AW+1){1'b0}};
            rp <= {(AW+1){1'b0}};
        end else begin
            if (s_valid && !full) begin
                wp <= wp + 1'b1;
            end
            if (m_ready && !empty) begin
                rp <= rp + 1'b1;
            end
        end
    end

endmodule

`resetall
