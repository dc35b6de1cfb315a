// pf_protocol.vh: docs/protocol.md version 6's constants for the RTL, included in a
// module's body. Generated from host/pfhost/link/protocol.py by `make protocol-include`
// (python -m pfhost.link.rtl_include): do not edit; tests/test_protocol_include.py fails on a stale copy.
// The receive FIFO's rule (pf_link): WINDOW * MAX_STUFFED_REQUEST bytes, to a power of two.
/* verilator lint_off UNUSEDPARAM */
// versions: IDENTIFY's first two bytes
localparam [7:0]  PROTOCOL_VERSION    = 8'd6;
localparam [7:0]  SPEC_VERSION        = 8'd5;
// framing: byte stuffing between FLAGs, CRC-16/CCITT-FALSE over TYPE, SEQ, LEN, PAYLOAD
localparam [7:0]  FLAG                = 8'h7E;
localparam [7:0]  ESC                 = 8'h7D;
localparam [7:0]  ESC_XOR             = 8'h20;
localparam [15:0] CRC_INIT            = 16'hFFFF;
localparam [15:0] CRC_POLY            = 16'h1021;
localparam [15:0] CRC_RESIDUE         = 16'h0000;
localparam [7:0]  HEAD_BYTES          = 8'd3;
localparam [7:0]  FRAME_OVERHEAD      = 8'd5;
localparam        MAX_REQUEST_PAYLOAD = 16;
localparam        MAX_STUFFED_REQUEST = 44;
// frame types; a response's type is its request's | T_RESPONSE
localparam [7:0]  T_IDENTIFY          = 8'h01;
localparam [7:0]  T_CONFIGURE         = 8'h02;
localparam [7:0]  T_START             = 8'h03;
localparam [7:0]  T_STEP              = 8'h04;
localparam [7:0]  T_READ              = 8'h05;
localparam [7:0]  T_STATS             = 8'h06;
localparam [7:0]  T_RESET             = 8'h07;
localparam [7:0]  T_NACK              = 8'h7F;
localparam [7:0]  T_RESPONSE          = 8'h80;
// NACK codes
localparam [7:0]  E_BAD_CRC           = 8'h01;
localparam [7:0]  E_UNKNOWN_TYPE      = 8'h02;
localparam [7:0]  E_BAD_LENGTH        = 8'h03;
localparam [7:0]  E_NOT_STARTED       = 8'h04;
localparam [7:0]  E_RX_OVERFLOW       = 8'h05;
localparam [7:0]  E_STALE_STEP        = 8'h06;
localparam [7:0]  E_BAD_ARGUMENT      = 8'h07;
localparam [7:0]  E_STEP_MISMATCH     = 8'h08;
localparam [7:0]  E_OUT_OF_ORDER      = 8'h09;
// request payload lengths (2D, and 3D where they differ)
localparam [7:0]  L_IDENTIFY          = 8'd0;
localparam [7:0]  L_CONFIGURE         = 8'd16;
localparam [7:0]  L_START_2D          = 8'd8;
localparam [7:0]  L_START_3D          = 8'd10;
localparam [7:0]  L_STEP_2D           = 8'd11;
localparam [7:0]  L_STEP_3D           = 8'd14;
localparam [7:0]  L_READ              = 8'd3;
localparam [7:0]  L_STATS             = 8'd0;
localparam [7:0]  L_RESET             = 8'd0;
// response payload lengths
localparam [7:0]  L_IDENTIFY_RSP      = 8'd22;
localparam [7:0]  L_STATS_RSP         = 8'd32;
localparam [7:0]  L_STEP_RSP_2D       = 8'd30;
localparam [7:0]  L_STEP_RSP_3D       = 8'd48;
localparam [7:0]  L_NACK_RSP          = 8'd2;
localparam [7:0]  L_READ_RSP_HEAD     = 8'd3;
localparam [7:0]  READ_MAX            = 8'd8;
localparam [7:0]  STATUS_INIT         = 8'h01;
// IDENTIFY's fixed fields: the golden model's number formats (docs/spec.md)
localparam [7:0]  ID_POS_W            = 8'd16;
localparam [7:0]  ID_POS_FRAC         = 8'd7;
localparam [7:0]  ID_ANGLE_W          = 8'd12;
localparam [7:0]  ID_WEIGHT_W         = 8'd16;
// the frame kinds pf_frame_rx hands pf_cmd (rq_kind)
localparam [1:0]  K_GOOD              = 2'd0;
localparam [1:0]  K_CRC               = 2'd1;
localparam [1:0]  K_FRAMING           = 2'd2;
localparam [1:0]  K_OVERFLOW          = 2'd3;
/* verilator lint_on UNUSEDPARAM */
