// Constants and types of the GigE Vision stream receiver (dut/SPEC.md
// section 2): counter indices, frame flags, packet formats and the
// descriptor the ingress parser hands the block engine.
package gvsp_rx_pkg;

  // Data bytes of one packet that can ever reach the image: P is at most
  // rx_max_payload (REQ-RX-9, 1..16383) and a packet delivers at most P
  // bytes (REQ-RX-11), so the receiver stores no more than this per frame.
  localparam int unsigned StoreMax = 16383;
  // One buffer of the ring (NumBufs of them).
  localparam int unsigned BufBytes = 16384;

  localparam int unsigned NumCnt = 18;

  // Counter indices: the order of RxCounters (siftqual/model/types.py).
  typedef enum logic [4:0] {
    CntPackets         = 5'd0,
    CntAccepted        = 5'd1,
    CntNotUdpIpv4      = 5'd2,
    CntBadLength       = 5'd3,
    CntWrongPort       = 5'd4,
    CntBadIpChecksum   = 5'd5,
    CntBadUdpChecksum  = 5'd6,
    CntNotGvsp         = 5'd7,
    CntBadLeader       = 5'd8,
    CntNoLeader        = 5'd9,
    CntPacketIdGap     = 5'd10,
    CntPacketIdDup     = 5'd11,
    CntOversize        = 5'd12,
    CntMissingTrailer  = 5'd13,
    CntTruncated       = 5'd14,
    CntFrames          = 5'd15,
    CntFramesFlagged   = 5'd16,
    CntMacError        = 5'd17
  } cnt_e;

  // Frame flags (REQ-RX-14).
  localparam int unsigned FlagW = 5;
  localparam logic [FlagW-1:0] FlMissingData = 5'b00001;
  localparam logic [FlagW-1:0] FlTruncated = 5'b00010;
  localparam logic [FlagW-1:0] FlNoTrailer = 5'b00100;
  localparam logic [FlagW-1:0] FlOversize = 5'b01000;
  localparam logic [FlagW-1:0] FlDuplicate = 5'b10000;

  // GVSP packet_format (REQ-RX-6).
  localparam logic [6:0] FmtLeader = 7'd1;
  localparam logic [6:0] FmtTrailer = 7'd2;
  localparam logic [6:0] FmtPayload = 7'd3;

  // Offsets inside the Ethernet frame and after the UDP header.
  localparam int unsigned EthHdr = 14;
  localparam int unsigned MinIpv4Frame = 34;  // Ethernet + the fixed IPv4 header
  localparam int unsigned DataRel = 16;  // first data byte, from the UDP header
  localparam int unsigned LeaderLen = 36;
  localparam int unsigned TrailerLen = 8;

  // Frame byte counter: up to 65535 + 14 bytes are meaningful, longer
  // frames saturate (every length check only needs "at least").
  localparam int unsigned LenW = 17;

  // An accepted GVSP packet, in the order it arrived (REQ-RX-13 order).
  typedef struct packed {
    logic [1:0]  fmt;       // 1 leader, 2 trailer, 3 payload
    logic [15:0] block_id;
    logic [23:0] packet_id;
    logic [15:0] ndata;     // data bytes after the GVSP header
    logic        lead_ok;   // the REQ-RX-7 leader fields match the sensor
    logic [13:0] max_pay;   // rx_max_payload sampled with the packet
    logic        eos;       // the end of stream follows this packet
  } desc_t;

endpackage
