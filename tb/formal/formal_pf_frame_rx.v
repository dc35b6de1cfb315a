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
    input wire       f_ready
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
    wire       s_ready, f_valid;
    wire [1:0] f_kind;
    wire [7:0] f_type, f_seq, f_len, f_nbytes;
    wire [127:0] f_payload;
    pf_frame_rx #(.MAXP(16)) dut (.clk(clk), .rst(rst), .s_valid(s_valid), .s_ready(s_ready), .s_data(s_data),
                                  .s_poison(s_poison), .f_valid(f_valid), .f_ready(f_ready), .f_kind(f_kind),
                                  .f_type(f_type), .f_seq(f_seq), .f_len(f_len), .f_nbytes(f_nbytes),
                                  .f_payload(f_payload));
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
            assert(f_valid && f_kind == 2'd0);
            if (!which) begin
                assert(f_type == 8'h05 && f_seq == 8'h22 && f_len == 8'h03 && f_nbytes == 8'd8);
                assert(f_payload[23:0] == 24'h030201);
            end else begin
                assert(f_type == 8'h01 && f_seq == 8'h7D && f_len == 8'h00 && f_nbytes == 8'd5);
            end
        end
    end
endmodule
