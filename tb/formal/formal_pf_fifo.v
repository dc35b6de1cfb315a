// Formal harness (yosys-smtbmc): pf_fifo loses no word, duplicates none and keeps their order, whatever
// the traffic on either side.  The solver picks any position `pick` in the stream of accepted writes; the
// word written there must be the word read at that position, and reads never run ahead of writes.
`default_nettype none
module formal_pf_fifo (
    input wire       clk,
    input wire       rst,
    input wire       s_valid,
    input wire [7:0] s_data,
    input wire       m_ready
);
    localparam D = 4;
    wire       s_ready, m_valid;
    wire [7:0] m_data;
    pf_fifo #(.W(8), .D(D)) dut (.clk(clk), .rst(rst), .s_valid(s_valid), .s_ready(s_ready), .s_data(s_data),
                                 .m_valid(m_valid), .m_ready(m_ready), .m_data(m_data));
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);

    (* anyconst *) reg [5:0] pick;
    reg [5:0] nw, nr;                      // words accepted and taken (the proof's depth stays below 64)
    reg [7:0] pdata;
    reg       pwritten;
    always @(posedge clk) begin
        if (rst) begin
            nw <= 6'd0;
            nr <= 6'd0;
            pwritten <= 1'b0;
        end else begin
            if (s_valid && s_ready) begin
                nw <= nw + 1'b1;
                if (nw == pick) begin
                    pdata    <= s_data;
                    pwritten <= 1'b1;
                end
            end
            if (m_valid && m_ready) begin
                nr <= nr + 1'b1;
            end
        end
    end
    wire [5:0] fill = nw - nr;
    always @* begin
        if (!init && !rst) begin
            assert(fill <= D);                         // never more than D held
            assert(m_valid == (fill != 6'd0));         // a word is offered exactly when one is held
            assert(s_ready == (fill != D));            // and taken exactly when there is room
            if (m_valid && nr == pick) begin
                assert(pwritten && m_data == pdata);   // the pick-th word out is the pick-th word in
            end
        end
    end
endmodule
