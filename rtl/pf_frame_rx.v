// Frame decoder (docs/protocol.md): removes the byte stuffing, checks the
// CRC-16 and hands one frame at a time to the command handler (which tells a
// frame longer than 3 + MAXP + 2 body bytes by rq_nbytes).  It
// resynchronises at every FLAG byte.  A byte marked `poison` (bytes were lost
// before it in the receive FIFO) spoils the frame it belongs to.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_frame_rx #(
    parameter MAXP = 16                    // longest request payload kept
) (
    input  wire            clk,
    input  wire            rst,
    input  wire            s_valid,
    output wire            s_ready,
    input  wire [7:0]      s_data,
    input  wire            s_poison,
    // one frame, held until rq_ready
    output reg             rq_valid,
    input  wire            rq_ready,
    output reg  [1:0]      rq_kind,         // K_GOOD, K_CRC, K_FRAMING or K_OVERFLOW (pf_protocol.vh)
    output wire [7:0]      rq_type,
    output wire [7:0]      rq_seq,
    output wire [7:0]      rq_len,
    output reg  [7:0]      rq_nbytes,       // body bytes received (type .. CRC), saturating at 255
    output wire [8*MAXP-1:0] rq_payload     // payload byte i in rq_payload[8*i +: 8]
);

`include "pf_protocol.vh"
    localparam MAXB = HEAD_BYTES + MAXP;   // bytes kept: type, seq, len, payload (not the CRC)

    reg  [8*MAXB-1:0] buf_q;               // body byte i in buf_q[8*i +: 8]
    reg  [7:0]        n_q;
    reg  [MAXB-1:0]   wsel_q;              // one-hot: the byte n_q is written to (0 once n_q >= MAXB), so a
                                           // byte's write enable is a register, not a decode of n_q (timing)
    reg               esc_q, ovf_q;
    reg  [15:0]       crc_q;
    wire [7:0]        b = esc_q ? (s_data ^ ESC_XOR) : s_data;
    wire [15:0]       crc_next;

    pf_crc16 u_crc (.crc_in(crc_q), .data(b), .crc_out(crc_next));

    assign s_ready   = !rq_valid;
    assign rq_type    = buf_q[0 +: 8];
    assign rq_seq     = buf_q[8 +: 8];
    assign rq_len     = buf_q[16 +: 8];
    assign rq_payload = buf_q[24 +: 8*MAXP];

    wire take = s_valid && !rq_valid;
    integer i;

    always @(posedge clk) begin
        if (rst) begin
            rq_valid <= 1'b0;
            n_q     <= 8'd0;
            wsel_q  <= {{(MAXB-1){1'b0}}, 1'b1};
            esc_q   <= 1'b0;
            ovf_q   <= 1'b0;
            crc_q   <= CRC_INIT;
            buf_q   <= {(8*MAXB){1'b0}};
        end else begin
            if (rq_valid && rq_ready) begin
                // The next frame starts from a clean buffer: a field it does not bring reads 0, never
                // the previous frame's (a NACK for a fragment carries no stale TYPE or SEQ).
                rq_valid <= 1'b0;
                buf_q   <= {(8*MAXB){1'b0}};
                n_q     <= 8'd0;
                wsel_q  <= {{(MAXB-1){1'b0}}, 1'b1};
                esc_q   <= 1'b0;
                ovf_q   <= 1'b0;
                crc_q   <= CRC_INIT;
            end
            if (take) begin
                if (s_data == FLAG) begin
                    if (n_q != 8'd0 || esc_q) begin
                        // End of a frame: classify it and hold it for the handler.
                        rq_valid  <= 1'b1;
                        rq_nbytes <= n_q;
                        if (ovf_q || s_poison) begin
                            rq_kind <= K_OVERFLOW;
                        end else if (esc_q || n_q < FRAME_OVERHEAD) begin
                            rq_kind <= K_FRAMING;
                        end else if (crc_q != CRC_RESIDUE) begin
                            rq_kind <= K_CRC;
                        end else begin
                            rq_kind <= K_GOOD;
                        end
                    end else begin
                        ovf_q <= 1'b0;             // bytes lost between frames spoil nothing
                    end
                end else begin
                    if (s_poison) begin
                        ovf_q <= 1'b1;
                    end
                    if (s_data == ESC && !esc_q) begin
                        esc_q <= 1'b1;
                    end else begin
                        esc_q <= 1'b0;
                        crc_q <= crc_next;
                        for (i = 0; i < MAXB; i = i + 1) begin
                            if (wsel_q[i]) begin
                                buf_q[8*i +: 8] <= b;
                            end
                        end
                        wsel_q <= wsel_q << 1;
                        if (n_q != 8'hFF) begin
                            n_q <= n_q + 1'b1;
                        end
                    end
                end
            end
        end
    end

endmodule

`resetall
