// Response transmitter (docs/protocol.md): takes one whole response (type, SEQ, payload length and the
// payload, first byte in the top bits of s_payload) and sends its body as the byte stream pf_frame_tx
// frames: type, SEQ, length, then the length's payload bytes; the last carries m_last.  One response at a
// time: s_ready is high while none is being sent.  The bytes come from flip-flops: the head in registers
// of its own, the payload from the top of a register shifted a byte per byte sent.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_resp_tx #(
    parameter PLW = 8 * 51                  // the longest payload, in bits (a whole number of bytes)
) (
    input  wire           clk,
    input  wire           rst,
    input  wire           s_valid,
    output wire           s_ready,
    input  wire [7:0]     s_type,
    input  wire [7:0]     s_seq,
    input  wire [7:0]     s_len,          // payload bytes, at most PLW / 8
    input  wire [PLW-1:0] s_payload,
    output wire           m_valid,
    input  wire           m_ready,
    output reg  [7:0]     m_data,
    output wire           m_last
);

    generate
        if (PLW < 8 || PLW % 8 != 0 || PLW > 8 * 255) begin : g_bad_plw
            pf_resp_tx_parameter_error_PLW_must_be_8_to_2040_bits_in_bytes u_err ();
        end
    endgenerate

`include "pf_protocol.vh"

    reg            busy;
    reg  [7:0]     r_type, r_seq, r_len;
    reg  [PLW-1:0] r_pl;
    reg  [7:0]     j;                       // body byte being sent
    // What j says, kept in flip-flops beside it (timing: no compare on j before the payload's enables):
    reg            body_q;                  // j >= HEAD_BYTES: a payload byte
    reg  [7:0]     left;                    // body bytes after byte j
    reg            last_q;                  // left == 0: byte j is the last

    assign s_ready = !busy;
    assign m_valid = busy;
    assign m_last  = last_q;

    always @* begin
        if (body_q) begin
            m_data = r_pl[PLW-1 -: 8];
        end else begin
            case (j[1:0])
                2'd0:    m_data = r_type;
                2'd1:    m_data = r_seq;
                default: m_data = r_len;
            endcase
        end
    end

    always @(posedge clk) begin
        if (s_valid && !busy) begin
            r_pl <= s_payload;
        end else if (busy && m_ready && body_q) begin
            r_pl <= {r_pl[PLW-9:0], 8'h00};
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            busy <= 1'b0;
        end else if (!busy) begin
            if (s_valid) begin
                busy   <= 1'b1;
                r_type <= s_type;
                r_seq  <= s_seq;
                r_len  <= s_len;
                j      <= 8'd0;
                body_q <= 1'b0;
                left   <= s_len + HEAD_BYTES - 8'd1;   // bytes after the first: the head's others, payload
                last_q <= 1'b0;
            end
        end else if (m_ready) begin
            j      <= j + 1'b1;
            body_q <= (j >= HEAD_BYTES - 8'd1);
            left   <= left - 1'b1;
            last_q <= (left == 8'd1);
            if (last_q) begin
                busy <= 1'b0;
            end
        end
    end

`ifdef FORMAL_PF_RESP_TX
    // ------------------------------------------------------------------ formal properties
    // Proved by tb/formal/formal_pf_resp_tx.v (make formal, which defines FORMAL_PF_RESP_TX; a
    // proof of a block that holds this one leaves them out: they cost it time and it does not need them).  The solver
    // picks any byte position fv_pick of the body: the byte sent there is the response's byte there (the
    // head, then the payload from its top), and the last byte of a response is byte HEAD_BYTES + length -
    // 1, so a response is sent whole, once, nothing before or after it.  The invariants after them tie
    // the counters to one another so that the proof closes by induction.
    localparam [7:0] FV_MAXLEN = PLW / 8;
    (* anyconst *) reg [7:0] fv_pick;
    reg [7:0]     fv_type, fv_seq, fv_len;
    reg [PLW-1:0] fv_pl;
    wire [15:0]   fv_pos = {8'd0, fv_pick} - HEAD_BYTES;   // the picked byte's place in the payload
    reg  [7:0]    fv_want;
    always @* begin
        if (fv_pick == 8'd0) begin
            fv_want = fv_type;
        end else if (fv_pick == 8'd1) begin
            fv_want = fv_seq;
        end else if (fv_pick < HEAD_BYTES) begin
            fv_want = fv_len;
        end else begin
            fv_want = fv_pl[PLW - 1 - 8 * fv_pos[7:0] -: 8];
        end
    end
    always @(posedge clk) begin
        if (s_valid && s_ready) begin
            fv_type <= s_type;
            fv_seq  <= s_seq;
            fv_len  <= s_len;
            fv_pl   <= s_payload;
        end
    end
    always @* begin
        if (!rst && busy && fv_len <= FV_MAXLEN) begin
            // the properties
            if (j == fv_pick && fv_pick < fv_len + HEAD_BYTES) begin
                assert(m_data == fv_want);                  // every byte is the response's byte there
            end
            assert(m_last == (j == fv_len + HEAD_BYTES - 8'd1));   // the last byte is the last one
            // the induction invariants
            assert(j < fv_len + HEAD_BYTES && j + left == fv_len + HEAD_BYTES - 8'd1);
            assert(body_q == (j >= HEAD_BYTES) && last_q == (left == 8'd0));
            assert(r_type == fv_type && r_seq == fv_seq && r_len == fv_len);
            if (body_q) begin
                assert(r_pl == (fv_pl << (8 * (j - HEAD_BYTES))));
            end else begin
                assert(r_pl == fv_pl);
            end
        end
    end
`endif

endmodule

`resetall
