// UART receiver, 8N1, CLKS_PER_BIT clock cycles per bit.  The RX pin passes
// a two-flop synchroniser first.  A byte whose stop bit is low is not
// delivered: m_stop_err pulses instead, and the receiver waits for the line to
// return high before it looks for the next start bit (a line held low, a
// break, is one error, not a stream of zero bytes).  Each start bit's edge
// restarts the bit timing: the far end's rate may be off by up to +-3 % at
// CLKS_PER_BIT >= 16 (tb/formal/formal_uart_rate.v).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module uart_rx #(
    parameter CLKS_PER_BIT = 868           // 100 MHz / 115200 baud
) (
    input  wire       clk,
    input  wire       rst,
    input  wire       rxd,                 // the pin, asynchronous
    output reg        m_valid,             // one-cycle pulse with m_data
    output reg  [7:0] m_data,
    output reg        m_stop_err           // one-cycle pulse: a byte with a low stop bit was dropped
);

    generate
        if (CLKS_PER_BIT < 4) begin : g_bad
            uart_rx_parameter_error_CLKS_PER_BIT_must_be_at_least_4 u_err ();
        end
    endgenerate

    localparam CW = $clog2(CLKS_PER_BIT + 1);
    localparam integer  FULL_I = CLKS_PER_BIT - 1;
    localparam [CW-1:0] FULL = FULL_I[CW-1:0];
    localparam integer  HALF_I = CLKS_PER_BIT / 2 - 1;
    localparam [CW-1:0] HALF = HALF_I[CW-1:0];

    // The two-flop synchroniser: one always block drives both flops (a second driver is a
    // multiple-driver error in synthesis), and ASYNC_REG keeps them together in one slice, unretimed.
    (* ASYNC_REG = "TRUE" *) reg sync1;
    (* ASYNC_REG = "TRUE" *) reg sync2;
    reg  [2:0]  state;
    reg  [CW-1:0] cnt;
    reg  [2:0]  bitn;
    reg  [7:0]  sh;

    localparam [2:0] S_IDLE = 3'd0, S_START = 3'd1, S_DATA = 3'd2, S_STOP = 3'd3, S_BREAK = 3'd4;

    always @(posedge clk) begin
        if (rst) begin
            sync1 <= 1'b1;                  // the line's idle level: no start bit out of reset
            sync2 <= 1'b1;
        end else begin
            sync1 <= rxd;
            sync2 <= sync1;
        end
    end

    always @(posedge clk) begin
        m_valid    <= 1'b0;
        m_stop_err <= 1'b0;
        if (rst) begin
            state <= S_IDLE;
        end else begin
            case (state)
                S_IDLE: begin
                    if (!sync2) begin               // falling edge of the start bit
                        cnt   <= HALF;
                        state <= S_START;
                    end
                end
                S_START: begin
                    if (cnt != {CW{1'b0}}) begin
                        cnt <= cnt - 1'b1;
                    end else if (!sync2) begin      // still low at mid-bit: a genuine start bit
                        cnt   <= FULL;
                        bitn  <= 3'd0;
                        state <= S_DATA;
                    end else begin
                        state <= S_IDLE;
                    end
                end
                S_DATA: begin
                    if (cnt != {CW{1'b0}}) begin
                        cnt <= cnt - 1'b1;
                    end else begin
                        sh  <= {sync2, sh[7:1]};    // LSB first
                        cnt <= FULL;
                        bitn <= bitn + 1'b1;
                        if (bitn == 3'd7) begin
                            state <= S_STOP;
                        end
                    end
                end
                S_STOP: begin
                    if (cnt != {CW{1'b0}}) begin
                        cnt <= cnt - 1'b1;
                    end else if (sync2) begin
                        m_valid <= 1'b1;
                        m_data  <= sh;
                        state   <= S_IDLE;
                    end else begin
                        m_stop_err <= 1'b1;
                        state      <= S_BREAK;
                    end
                end
                default: begin                      // S_BREAK: the line is low after a bad stop bit
                    if (sync2) begin
                        state <= S_IDLE;
                    end
                end
            endcase
        end
    end

`ifdef FORMAL_UART_RATE
    // ------------------------------------------------------------------ formal properties
    // make formal's uart_rate job (tb/formal/formal_uart_rate.v): the line on rxd is a far end whose bit
    // lasts 0.97 to 1.03 bit times.  Counting fv_t cycles from the start bit's first cycle on the line,
    // bit i (0 the start bit, 9 the stop bit) gives way to the next after the cycle fv_t = e - 1 for an e
    // the solver picks in [LO(i), HI(i)], each end on its own (any rate within the tolerance, any phase of
    // the start bit within its cycle, and any jitter inside the windows); bytes back to back or after any
    // idle time, any stop bit low (after which the line idles a bit time).  The receiver then sees every
    // bit inside its window: its state is the one fv_t implies, and it delivers each byte (or m_stop_err
    // for a low stop bit) exactly one cycle after sampling the stop bit, nothing else, for any run length.
    localparam integer SAMPLE_STOP = 3 + HALF_I + 9 * CLKS_PER_BIT;    // fv_t of the stop bit's sample
    wire [16*10-1:0] fv_lo, fv_hi;
    genvar g;
    generate
        for (g = 0; g < 10; g = g + 1) begin : g_win
            assign fv_lo[16*g +: 16] = ((g + 1) * 97 * CLKS_PER_BIT) / 100;
            assign fv_hi[16*g +: 16] = ((g + 1) * 103 * CLKS_PER_BIT + 99) / 100;
        end
    endgenerate
    (* anyseq *) reg       fv_go;          // a byte starts now, if the line may
    (* anyseq *) reg       fv_adv;         // the bit ends now, if its window allows
    (* anyseq *) reg [7:0] fv_new_data;
    (* anyseq *) reg       fv_new_bad;     // the byte starting now has a low stop bit
    reg  [3:0]  fv_bit;                    // 0 start, 1..8 data LSB first, 9 stop, 10 idle
    reg  [15:0] fv_t;
    reg  [15:0] fv_idle;                   // cycles idle, to CLKS_PER_BIT
    reg  [7:0]  fv_data;
    reg         fv_bad, fv_l1, fv_l2;      // fv_l1, fv_l2: the line one and two cycles ago
    reg         fv_exp_valid, fv_exp_err;  // what the receiver must say this cycle
    reg  [7:0]  fv_exp_data;
    reg         fv_line;
    wire        fv_frame = (fv_bit <= 4'd9);
    wire [15:0] fv_t1    = fv_t + 16'd1;
    wire        fv_end   = fv_frame && ((fv_t1 == fv_hi[16*fv_bit +: 16]) || (fv_adv && fv_t1 >= fv_lo[16*fv_bit +: 16]));
    wire        fv_chain = (fv_bit == 4'd9) && fv_end && fv_go && !fv_bad;
    wire        fv_fresh = (fv_bit == 4'd10) && fv_go && (!fv_bad || fv_idle >= CLKS_PER_BIT);
    always @* begin
        case (fv_bit)
            4'd0:    fv_line = 1'b0;
            4'd9:    fv_line = !fv_bad;
            4'd10:   fv_line = 1'b1;
            default: fv_line = fv_data[fv_bit - 4'd1];
        endcase
    end
    always @* assume(rxd == fv_line);
    always @(posedge clk) begin
        fv_l1        <= rst ? 1'b1 : fv_line;
        fv_l2        <= rst ? 1'b1 : fv_l1;
        fv_exp_valid <= !rst && fv_frame && (fv_t == SAMPLE_STOP) && !fv_bad;
        fv_exp_err   <= !rst && fv_frame && (fv_t == SAMPLE_STOP) && fv_bad;
        fv_exp_data  <= fv_data;
        if (rst) begin
            fv_bit  <= 4'd10;
            fv_bad  <= 1'b0;
            fv_idle <= 16'd0;
        end else if (fv_fresh || fv_chain) begin
            fv_bit  <= 4'd0;
            fv_t    <= 16'd0;
            fv_data <= fv_new_data;
            fv_bad  <= fv_new_bad;
        end else if (fv_frame) begin
            fv_t <= fv_t1;
            if (fv_end) begin
                fv_bit  <= fv_bit + 4'd1;  // after the stop bit: idle
                fv_idle <= 16'd0;
            end
        end else if (fv_idle < CLKS_PER_BIT) begin
            fv_idle <= fv_idle + 16'd1;
        end
    end
    // where the receiver must be at fv_t: detecting the start bit (its first two cycles pass the
    // synchroniser), at the count fv_t implies, or done with the byte and waiting for the next
    wire [15:0] fv_cnt_at = (state == S_START) ? 16'd3 + HALF - cnt
                          : (state == S_STOP) ? SAMPLE_STOP - cnt
                          : 16'd3 + HALF + CLKS_PER_BIT * ({13'd0, bitn} + 16'd1) - cnt;
    wire        fv_busy   = (state == S_START) || (state == S_DATA) || (state == S_STOP);
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* begin
        if (!init && !rst) begin
            assert(m_valid == fv_exp_valid && m_stop_err == fv_exp_err);
            assert(!m_valid || m_data == fv_exp_data);
            assert(sync1 == fv_l1 && sync2 == fv_l2);
            if (fv_frame) begin                                 // the line's own bounds
                assert(fv_t < fv_hi[16*fv_bit +: 16]);
                assert(fv_bit == 4'd0 || fv_t >= fv_lo[16*(fv_bit - 4'd1) +: 16]);
            end
            if (fv_frame && fv_t <= 16'd2) begin
                assert(state == S_IDLE);
            end else if (fv_frame && fv_t <= SAMPLE_STOP) begin
                assert(fv_busy && fv_t == fv_cnt_at && cnt <= ((state == S_START) ? HALF : FULL));
                if (state == S_DATA) begin
                    assert((sh >> (4'd8 - bitn)) == (fv_data & ~(8'hFF << bitn)));
                end
                if (state == S_STOP) begin
                    assert(sh == fv_data);
                end
            end else if (fv_frame) begin
                assert(state == (fv_bad ? S_BREAK : S_IDLE));
            end else begin
                assert(state == S_IDLE || state == S_BREAK);
                assert(state == S_IDLE || (fv_bad && fv_idle < 16'd3));
                assert(fv_l2 || state == S_BREAK);
            end
        end
    end
`endif

endmodule

`resetall
