// Formal harness: uart_rx at CLKS_PER_BIT = 16 with a far end up to 3 % off its rate.  The line's model,
// its assumption on rxd and the properties are uart_rx's own (its FORMAL_UART_RATE section); here only the
// reset at the start.
`default_nettype none
module formal_uart_rate (
    input wire clk,
    input wire rst,
    input wire rxd
);
    wire       m_valid, m_stop_err;
    wire [7:0] m_data;
    uart_rx #(.CLKS_PER_BIT(16)) u_rx (.clk(clk), .rst(rst), .rxd(rxd), .m_valid(m_valid), .m_data(m_data),
                                       .m_stop_err(m_stop_err));
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
    always @* if (!init) assume(!rst);
endmodule
