// CRC-16/CCITT-FALSE (polynomial 0x1021, MSB first) over one byte, combinational.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module pf_crc16 (
    input  wire [15:0] crc_in,
    input  wire [7:0]  data,
    output reg  [15:0] crc_out
);

`include "pf_protocol.vh"
    integer i;
    always @* begin
        crc_out = crc_in ^ {data, 8'h00};
        for (i = 0; i < 8; i = i + 1) begin
            crc_out = crc_out[15] ? ({crc_out[14:0], 1'b0} ^ CRC_POLY) : {crc_out[14:0], 1'b0};
        end
    end

endmodule

`resetall
