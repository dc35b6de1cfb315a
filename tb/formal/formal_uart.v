// Formal harness: uart_tx into uart_rx at the same CLKS_PER_BIT.  Every byte the transmitter accepts is the
// next byte the receiver delivers, with its value (the solver picks which byte to follow), the receiver
// delivers nothing the transmitter did not send, and the transmitter is ready again one frame
// (10 bit times) after it took a byte: no lock-up.
`default_nettype none
module formal_uart (
    input wire       clk,
    input wire       rst,
    input wire       s_valid,
    input wire [7:0] s_data
);
    localparam CPB = 4;
    wire       s_ready, txd, m_valid;
    wire [7:0] m_data;
    uart_tx #(.CLKS_PER_BIT(CPB)) u_tx (.clk(clk), .rst(rst), .s_valid(s_valid), .s_ready(s_ready),
                                        .s_data(s_data), .txd(txd));
    uart_rx #(.CLKS_PER_BIT(CPB)) u_rx (.clk(clk), .rst(rst), .rxd(txd), .m_valid(m_valid), .m_data(m_data));
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
    always @* if (!init) assume(!rst);

    (* anyconst *) reg [3:0] pick;
    reg [3:0] nsent, ngot;
    reg [7:0] pdata;
    reg       psent;
    reg [7:0] busy_for;                    // cycles since the transmitter last took a byte while busy
    always @(posedge clk) begin
        if (rst) begin
            nsent    <= 4'd0;
            ngot     <= 4'd0;
            psent    <= 1'b0;
            busy_for <= 8'd0;
        end else begin
            if (s_valid && s_ready) begin
                nsent <= nsent + 1'b1;
                if (nsent == pick) begin
                    pdata <= s_data;
                    psent <= 1'b1;
                end
            end
            if (m_valid) begin
                ngot <= ngot + 1'b1;
            end
            busy_for <= (s_valid && s_ready) ? 8'd1 : (!s_ready ? busy_for + 1'b1 : 8'd0);
        end
    end
    always @* begin
        if (!init) begin
            assert(ngot <= nsent);                              // nothing out that was not sent
            if (m_valid && ngot == pick) begin
                assert(psent && m_data == pdata);               // the pick-th byte out is the pick-th in
            end
            assert(busy_for <= 10 * CPB + 1);                   // ready again after one frame
        end
    end
endmodule
