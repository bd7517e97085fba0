// Types and constants of the matching core (dut/SPEC.md sections 8-12).
package match_pkg;

  // Every module imports the whole package but uses a few of its constants.
  /* verilator lint_off UNUSEDPARAM */

  // Keypoint record, REQ-REC-1 (bit 0 = LSB).
  localparam int unsigned RecordW = 1800;
  localparam int unsigned DescN = 136;
  localparam int unsigned DescW = 13;
  localparam int unsigned CoordW = 11;
  localparam int unsigned XLsb = 1768;
  localparam int unsigned YLsb = 1779;
  localparam int unsigned SecondBit = 1799;  // REQ-REC-1: a second orientation
  localparam int unsigned FlaggedBit = 1798;  // REQ-REC-1: frame flagged (REQ-KPS-4)
  // L1 distance of two descriptors: at most 136 * 8191 < 2^21.
  localparam int unsigned DistW = 21;
  localparam int unsigned SuppDepth = 16;  // REQ-MATCH-2
  // Keypoint score |v| and the frame's rows, REQ-KPS-1 (|v| <= 4080, H <= 2048).
  localparam int unsigned ScoreW = 12;
  localparam int unsigned RowsW = 12;

  typedef logic [RecordW-1:0] record_t;

  // Beat kinds of the keypoint stream, REQ-KPS-1/2.
  typedef enum logic [1:0] {
    KindKp  = 2'd0,
    KindSof = 2'd1,
    KindEof = 2'd2,
    KindRsv = 2'd3
  } kind_e;

  // Frame metadata carried by SOF (kp_data_i[47:0]); the frame's rows follow
  // in kp_data_i[59:48].  EOF carries the frame's final flags in
  // kp_data_i[15:0], where SOF has its own; the frame's flags are the OR of
  // both (REQ-KPS-4).
  localparam int unsigned FlagsW = 16;
  typedef struct packed {
    logic [15:0]       frame_count;
    logic [15:0]       block_id;
    logic [FlagsW-1:0] flags;
  } frame_meta_t;
  localparam int unsigned RowsLsb = 48;

  // Configuration registers, REQ-SYS-3 / REQ-REG-1 (already saturated); the
  // layout is generated from dut/regs/match.rdl.
  typedef match_reg_pkg::cfg_t cfg_t;

  // One match, REQ-MATCH-8 / REQ-TX-7 field order.
  typedef struct packed {
    logic [15:0] slot;
    logic [15:0] prev_slot;
    logic [15:0] x;
    logic [15:0] y;
    logic [15:0] prev_x;
    logic [15:0] prev_y;
    logic [31:0] distance;
  } match_t;

  // FRAME_END counters of one frame, REQ-TX-8 (u16, saturating).
  typedef struct packed {
    logic [15:0] kp_in;
    logic [15:0] kp_suppressed;
    logic [15:0] kp_over_limit;
    logic [15:0] kp_stored;
    logic [15:0] n_matches;
    logic [15:0] prev_stored;
  } frame_end_t;

  // A record is passed whole; only its coordinate bits are read.
  /* verilator lint_off UNUSEDSIGNAL */
  function automatic logic [CoordW-1:0] rec_x(record_t r);
    return r[XLsb+:CoordW];
  endfunction

  function automatic logic [CoordW-1:0] rec_y(record_t r);
    return r[YLsb+:CoordW];
  endfunction

  function automatic logic rec_second(record_t r);
    return r[SecondBit];
  endfunction
  /* verilator lint_on UNUSEDSIGNAL */

  /* verilator lint_on UNUSEDPARAM */

endpackage
