// READ's sequencer for pf_cmd (docs/protocol.md, READ): takes a READ's sub-filter, first address and count,
// reads eight particles from there through the bank's debug handshake (one at a time: the bank answers
// each once its resampling is done), and offers them whole, the first in the top bits, zeros past the
// count.  m_particles holds still until the next READ is taken.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_read_seq #(
    parameter K  = 8,
    parameter M  = 32,                     // particles per sub-filter
    parameter PB = 6                       // bytes per particle: X, Y (, Z), weight
) (
    input  wire                clk,
    input  wire                rst,
    input  wire                s_valid,
    output wire                s_ready,
    input  wire [((K > 1) ? $clog2(K) : 1)-1:0] s_k,
    input  wire [((M > 1) ? $clog2(M) : 1)-1:0] s_addr,
    input  wire [7:0]          s_count,    // 1 to 8: the particles sent; the others read as zeros
    output wire                dbg_valid,  // valid/ready: read sub-filter dbg_k at dbg_addr
    input  wire                dbg_ready,
    output reg  [((K > 1) ? $clog2(K) : 1)-1:0] dbg_k,
    output reg  [((M > 1) ? $clog2(M) : 1)-1:0] dbg_addr,
    input  wire                dbg_rvalid, // the answer, a cycle or more after the read is taken
    input  wire [8*PB-1:0]     dbg_word,
    output wire                m_valid,
    input  wire                m_ready,
    output reg  [64*PB-1:0]    m_particles
);

    localparam [1:0] S_IDLE = 2'd0, S_READ = 2'd1, S_DONE = 2'd2;
    reg [1:0] st;
    reg [3:0] i;                            // the particle being read
    reg       pend;                         // a debug read taken, its answer not yet back
    reg [7:0] count;

    assign s_ready   = (st == S_IDLE);
    assign dbg_valid = (st == S_READ) && !pend;
    assign m_valid   = (st == S_DONE);

    // They shift in from the bottom, eight in all, so that the first read ends at the top; eight shifts
    // fill it, so it needs no clearing.
    always @(posedge clk) begin
        if (st == S_READ && pend && dbg_rvalid) begin
            m_particles <= {m_particles[56*PB-1:0], ({4'd0, i} < count) ? dbg_word : {(8*PB){1'b0}}};
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            st <= S_IDLE;
        end else begin
            case (st)
                S_IDLE: begin
                    if (s_valid) begin
                        i        <= 4'd0;
                        pend     <= 1'b0;
                        count    <= s_count;
                        dbg_k    <= s_k;
                        dbg_addr <= s_addr;
                        st       <= S_READ;
                    end
                end
                S_READ: begin
                    if (!pend) begin
                        pend <= dbg_ready;              // dbg_valid is high: taken in this cycle
                    end else if (dbg_rvalid) begin      // m_particles takes the particle (above)
                        pend     <= 1'b0;
                        i        <= i + 1'b1;
                        dbg_addr <= dbg_addr + 1'b1;
                        if (i == 4'd7) begin
                            st <= S_DONE;
                        end
                    end
                end
                default: begin                          // S_DONE
                    if (m_ready) begin
                        st <= S_IDLE;
                    end
                end
            endcase
        end
    end

endmodule

`resetall
