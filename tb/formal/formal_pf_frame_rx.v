// Formal harness: after any input whatever (bytes, poison marks, handler backpressure, frames left half
// way), the next complete frame is received intact.  The solver feeds arbitrary bytes until it raises `go`;
// then the harness sends `7e 05 22 03 01 02 03 fb cb 7e` (READ, SEQ 0x22, a good CRC; the codec's bytes)
// while the handler takes frames whenever the solver likes.  The frame the closing FLAG completes must be
// that READ, classified good, with every field.  A second harness frame (IDENTIFY, SEQ 0x7D, stuffed)
// is checked the same way.
`default_nettype none
module formal_pf_frame_rx (
    input wire       clk,
    input wire       rst,
    input wire       go,
    input wire       g_valid,
    input wire [7:0] g_data,
    input wire       g_poison,
    input wire       rq_ready
);
    (* anyconst *) reg which;              // which of the two frames the harness sends
    reg init = 1'b1;
    always @(posedge clk) init <= 1'b0;
    always @* if (init) assume(rst);
    always @* if (!init) assume(!rst);

    reg [3:0] idx;                         // 0: garbage, 1..10: the harness frame's bytes, 11: sent
    reg [7:0] hb;
    always @* begin
        if (!which) begin
            case (idx)
                4'd2: hb = 8'h05; 4'd3: hb = 8'h22; 4'd4: hb = 8'h03; 4'd5: hb = 8'h01; 4'd6: hb = 8'h02;
                4'd7: hb = 8'h03; 4'd8: hb = 8'hFB; 4'd9: hb = 8'hCB; default: hb = 8'h7E;
            endcase
        end else begin
            case (idx)
                4'd2: hb = 8'h01; 4'd3: hb = 8'h7D; 4'd4: hb = 8'h5D; 4'd5: hb = 8'h00; 4'd6: hb = 8'h85;
                4'd7: hb = 8'hA9; default: hb = 8'h7E;
            endcase
        end
    end
    wire [3:0] last = which ? 4'd8 : 4'd10;
    wire harness = (idx != 4'd0) && (idx <= last);
    wire       s_valid  = harness ? 1'b1 : g_valid;
    wire [7:0] s_data   = harness ? hb : g_data;
    wire       s_poison = harness ? 1'b0 : g_poison;
    wire       s_ready, rq_valid;
    wire [1:0] rq_kind;
    wire [7:0] rq_type, rq_seq, rq_len, rq_nbytes;
    wire [127:0] rq_payload;
    pf_frame_rx #(.MAXP(16)) dut (.clk(clk), .rst(rst), .s_valid(s_valid), .s_ready(s_ready), .s_data(s_data),
                                  .s_poison(s_poison), .rq_valid(rq_valid), .rq_ready(rq_ready), .rq_kind(rq_kind),
                                  .rq_type(rq_type), .rq_seq(rq_seq), .rq_len(rq_len), .rq_nbytes(rq_nbytes),
                                  .rq_payload(rq_payload));
    reg done;                              // the closing FLAG was taken in the last cycle
    always @(posedge clk) begin
        if (rst) begin
            idx  <= 4'd0;
            done <= 1'b0;
        end else begin
            done <= 1'b0;
            if (idx == 4'd0) begin
                if (go) idx <= 4'd1;
            end else if (idx <= last && s_ready) begin
                idx <= idx + 1'b1;
                done <= (idx == last);
            end
        end
    end
    always @* begin
        if (!init && done) begin
            assert(rq_valid && rq_kind == 2'd0);
            if (!which) begin
                assert(rq_type == 8'h05 && rq_seq == 8'h22 && rq_len == 8'h03 && rq_nbytes == 8'd8);
                assert(rq_payload[23:0] == 24'h030201);
            end else begin
                assert(rq_type == 8'h01 && rq_seq == 8'h7D && rq_len == 8'h00 && rq_nbytes == 8'd5);
            end
        end
    end
endmodule
