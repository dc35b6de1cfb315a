// Formal harness (yosys-smtbmc): pf_fifo loses no word, duplicates none and keeps their order, whatever
// the traffic on either side.  The properties and the invariants that make them inductive live in
// rtl/pf_fifo.v (`ifdef FORMAL, from its ports alone); this file is their environment: D = 4, a reset
// first, then any traffic.  make formal checks it to depth 24 from reset and by induction.
`default_nettype none
module formal_pf_fifo (
    input wire       clk,
    input wire       rst,
    input wire       s_valid,
    input wire [7:0] s_data,
    input wire       m_ready
);
    wire       s_ready, m_valid;
    wire [7:0] m_data;
    pf_fifo #(.W(8), .D(4)) dut (.clk(clk), .rst(rst), .s_valid(s_valid), .s_ready(s_ready), .s_data(s_data),
                                 .m_valid(m_valid), .m_ready(m_ready), .m_data(m_data));
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
endmodule
