// Frame encoder (docs/protocol.md): FLAG, the body bytes with byte stuffing,
// the CRC-16 of the body (big-endian, stuffed too), FLAG.  The body arrives
// as a byte stream whose last byte carries s_last.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_frame_tx (
    input  wire       clk,
    input  wire       rst,
    input  wire       s_valid,
    output wire       s_ready,
    input  wire [7:0] s_data,
    input  wire       s_last,
    output reg        m_valid,
    input  wire       m_ready,
    output reg  [7:0] m_data
);

`include "pf_protocol.vh"
    localparam [2:0] S_IDLE = 3'd0, S_SOF = 3'd1, S_LOAD = 3'd2, S_BYTE = 3'd3, S_ESC2 = 3'd4, S_EOF = 3'd5;
    localparam [1:0] P_BODY = 2'd0, P_CRC_HI = 2'd1, P_CRC_LO = 2'd2, P_DONE = 2'd3;

    reg  [2:0]  st;
    reg  [1:0]  phase;                     // what follows the byte being sent
    reg  [7:0]  cur;
    reg  [15:0] crc_q;
    wire [15:0] crc_next;
    wire        special = (cur == FLAG) || (cur == ESC);

    pf_crc16 u_crc (.crc_in(crc_q), .data(s_data), .crc_out(crc_next));

    assign s_ready = (st == S_LOAD);

    always @* begin
        m_valid = 1'b1;
        case (st)
            S_SOF, S_EOF: m_data = FLAG;
            S_BYTE:       m_data = special ? ESC : cur;
            S_ESC2:       m_data = cur ^ ESC_XOR;
            default: begin
                m_valid = 1'b0;
                m_data  = 8'h00;
            end
        endcase
    end

    always @(posedge clk) begin
        if (rst) begin
            st    <= S_IDLE;
            crc_q <= CRC_INIT;
        end else begin
            case (st)
                S_IDLE: begin
                    if (s_valid) begin
                        st <= S_SOF;
                    end
                end
                S_SOF: begin
                    if (m_ready) begin
                        st <= S_LOAD;
                    end
                end
                S_LOAD: begin
                    if (s_valid) begin
                        cur   <= s_data;
                        crc_q <= crc_next;
                        phase <= s_last ? P_CRC_HI : P_BODY;
                        st    <= S_BYTE;
                    end
                end
                S_BYTE, S_ESC2: begin
                    if (m_ready) begin
                        if (st == S_BYTE && special) begin
                            st <= S_ESC2;
                        end else begin
                            case (phase)
                                P_BODY:   st <= S_LOAD;
                                P_CRC_HI: begin cur <= crc_q[15:8]; phase <= P_CRC_LO; st <= S_BYTE; end
                                P_CRC_LO: begin cur <= crc_q[7:0];  phase <= P_DONE;   st <= S_BYTE; end
                                default:  st <= S_EOF;
                            endcase
                        end
                    end
                end
                default: begin                     // S_EOF
                    if (m_ready) begin
                        crc_q <= CRC_INIT;
                        st    <= S_IDLE;
                    end
                end
            endcase
        end
    end

endmodule

`resetall
