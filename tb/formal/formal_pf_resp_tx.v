// Formal harness (yosys-smtbmc): pf_resp_tx sends each response it takes whole and once.  The properties
// and the invariants that make them inductive live in rtl/pf_resp_tx.v (`ifdef FORMAL, from its ports
// alone); this file is their environment: a payload of 6 bytes, a reset first, then any responses (a
// length within the payload) and any stalls of the sink.  make formal checks it to depth 16 from reset and
// by induction.
`default_nettype none
module formal_pf_resp_tx (
    input wire        clk,
    input wire        rst,
    input wire        s_valid,
    input wire [7:0]  s_type,
    input wire [7:0]  s_seq,
    input wire [7:0]  s_len,
    input wire [47:0] s_payload,
    input wire        m_ready
);
    wire       s_ready, m_valid, m_last;
    wire [7:0] m_data;
    pf_resp_tx #(.PLW(48)) dut (.clk(clk), .rst(rst), .s_valid(s_valid), .s_ready(s_ready), .s_type(s_type),
                                .s_seq(s_seq), .s_len(s_len), .s_payload(s_payload), .m_valid(m_valid),
                                .m_ready(m_ready), .m_data(m_data), .m_last(m_last));
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
    always @* assume(s_len <= 8'd6);
endmodule
