// The pipeline top's registers outside the matching core (REQ-TOP-3): the
// receiver's window (0x100), the detector's (0x400) and the pipeline
// summary (0x600).  The matching core decodes its own window (0x000).
//
// * Configuration (RX_UDP_PORT, RX_MAX_PAYLOAD, CONTRAST_THRESHOLD) is
//   live: a write acts on the next Ethernet frame the receiver classifies
//   and on the detector's next candidate (REQ-TOP-3).  Writes saturate to
//   the REQ-SYS-3 range; clamp_o is one cycle high for a write that did
//   (the matching core counts it in CFG_CLAMPED).
// * The receiver's counters and the keypoint core's dropped, lost and
//   overflow counts are read as their blocks hold them; KP_DETECTED_Ok
//   counts the keypoint stream's KP beats of octave k here.
// * rdata_o is the register addressed in the previous cycle, as the
//   matching core's port; unmapped addresses read 0.
// * Tmr = 1: every flop is in a prim_tmr_reg, one per fault-site class
//   (configuration, the per-octave counts, the summary, the read port).
//
// The maps (addresses, ranges, resets, write, update and read functions)
// are rx_reg_pkg, detector_reg_pkg and pipeline_reg_pkg, generated from
// dut/regs/frontend.rdl; this module holds the flops and wires the events.
module siftqual_top_regs #(
  parameter bit Tmr = 1'b0
) (
  input  logic              clk_i,
  input  logic              rst_ni,
  // Register port: byte address in the pipeline map
  input  logic              reg_we_i,
  input  logic [10:0]       reg_addr_i,
  input  logic [31:0]       reg_wdata_i,
  output logic [31:0]       reg_rdata_o,
  output logic              clamp_o,
  // Configuration
  output logic [15:0]       rx_udp_port_o,
  output logic [13:0]       rx_max_payload_o,
  output logic [12:0]       contrast_o,
  // The receiver
  input  logic [17:0][31:0] rx_cnt_i,
  input  logic              rx_busy_i,
  input  logic              rx_block_open_i,
  // The front end's frames (REQ-BAYER-4 stream): a frame's last pixel
  input  logic              frame_in_i,
  input  logic [15:0]       frame_in_flags_i,
  // The keypoint core and its stream
  input  logic              kp_fire_i,      // a KP beat taken by the matching core
  input  logic [1:0]        kp_octave_i,
  input  logic              kp_eof_i,       // an EOF beat taken
  input  logic [15:0]       kp_eof_flags_i,
  input  logic              kp_frame_open_i,
  input  logic [3:0][31:0]  dropped_i,
  input  logic [3:0][31:0]  lost_i,
  input  logic [3:0][15:0]  det_overflow_i,
  input  logic [15:0]       kp_frames_i,
  input  logic              abandoned_i,    // the demosaic or the pyramid cut a frame
  output logic              tmr_err_o
);

  localparam logic [2:0] WinRx = 3'd1;
  localparam logic [2:0] WinDet = 3'd4;
  localparam logic [2:0] WinPipe = 3'd6;

  logic [2:0] win;
  logic [7:0] off;
  assign {win, off} = reg_addr_i;

  // ---- Configuration ---------------------------------------------------------

  typedef struct packed {
    rx_reg_pkg::cfg_t       rx;
    detector_reg_pkg::cfg_t det;
  } cfg_regs_t;

  localparam cfg_regs_t CfgReset = '{
      rx: rx_reg_pkg::cfg_reset(0),
      det: detector_reg_pkg::cfg_reset(0)
  };

  cfg_regs_t cfg_q, cfg_d;
  logic we_rx, we_det;
  assign we_rx  = reg_we_i && win == WinRx;
  assign we_det = reg_we_i && win == WinDet;

  always_comb begin
    cfg_d = cfg_q;
    if (we_rx) cfg_d.rx = rx_reg_pkg::cfg_write(cfg_q.rx, off, reg_wdata_i, 0);
    if (we_det) cfg_d.det = detector_reg_pkg::cfg_write(cfg_q.det, off, reg_wdata_i, 0);
  end
  assign clamp_o = (we_rx && rx_reg_pkg::cfg_clamp(off, reg_wdata_i, 0))
                 || (we_det && detector_reg_pkg::cfg_clamp(off, reg_wdata_i, 0));

  assign rx_udp_port_o    = cfg_q.rx.rx_udp_port;
  assign rx_max_payload_o = cfg_q.rx.rx_max_payload;
  assign contrast_o       = cfg_q.det.contrast_threshold;

  // ---- Events -----------------------------------------------------------------

  rx_reg_pkg::hw2reg_t       rx_hw;
  detector_reg_pkg::hw2reg_t det_hw;
  pipeline_reg_pkg::hw2reg_t pipe_hw;
  detector_reg_pkg::kp_t kp_q, kp_d;
  pipeline_reg_pkg::sum_t sum_q, sum_d;
  logic [15:0] last_flags_q, last_flags_d;

  // hw2reg_t lists the counters in RxCounters order from its MSB.
  logic [17:0][31:0] rx_rev;
  for (genvar i = 0; i < 18; i++) begin : g_rx
    assign rx_rev[17-i] = rx_cnt_i[i];
  end
  assign rx_hw = rx_rev;

  always_comb begin
    det_hw = '0;
    if (kp_fire_i) begin
      unique case (kp_octave_i)
        2'd0: det_hw.kp_detected_o0_incr = 32'd1;
        2'd1: det_hw.kp_detected_o1_incr = 32'd1;
        2'd2: det_hw.kp_detected_o2_incr = 32'd1;
        default: det_hw.kp_detected_o3_incr = 32'd1;
      endcase
    end
    det_hw.kp_dropped_o0 = dropped_i[0];
    det_hw.kp_dropped_o1 = dropped_i[1];
    det_hw.kp_dropped_o2 = dropped_i[2];
    det_hw.kp_dropped_o3 = dropped_i[3];
    det_hw.kp_lost_o0 = lost_i[0];
    det_hw.kp_lost_o1 = lost_i[1];
    det_hw.kp_lost_o2 = lost_i[2];
    det_hw.kp_lost_o3 = lost_i[3];
    det_hw.det_overflow_o01_o0 = det_overflow_i[0];
    det_hw.det_overflow_o01_o1 = det_overflow_i[1];
    det_hw.det_overflow_o23_o2 = det_overflow_i[2];
    det_hw.det_overflow_o23_o3 = det_overflow_i[3];
    det_hw.kp_frames = kp_frames_i;
  end

  always_comb begin
    pipe_hw = '0;
    pipe_hw.pipe_status_rx_busy          = rx_busy_i;
    pipe_hw.pipe_status_rx_block_open    = rx_block_open_i;
    pipe_hw.pipe_status_kp_frame_open    = kp_frame_open_i;
    pipe_hw.pipe_errors_rx_flagged_set   = frame_in_i && frame_in_flags_i != '0;
    pipe_hw.pipe_errors_kp_overflow_set  = kp_eof_i && kp_eof_flags_i[5];
    pipe_hw.pipe_errors_kp_lost_set      = lost_i != '0;
    pipe_hw.pipe_errors_det_overflow_set = det_overflow_i != '0;
    pipe_hw.pipe_errors_abandoned_set    = abandoned_i;
    pipe_hw.pipe_last_flags              = last_flags_q;
    pipe_hw.pipe_frames_flagged_incr     = 32'(kp_eof_i && kp_eof_flags_i != '0);
    pipe_hw.pipe_frames_in_incr          = 32'(frame_in_i);
  end

  assign kp_d = detector_reg_pkg::kp_next(kp_q, det_hw);
  assign sum_d = pipeline_reg_pkg::sum_next(sum_q, pipe_hw);
  assign last_flags_d = kp_eof_i ? kp_eof_flags_i : last_flags_q;

  // ---- Read port ------------------------------------------------------------------

  logic [31:0] rdata;
  always_comb begin
    unique case (win)
      WinRx:   rdata = rx_reg_pkg::reg_read(off, cfg_q.rx, rx_hw);
      WinDet:  rdata = detector_reg_pkg::reg_read(off, cfg_q.det, kp_q, det_hw);
      WinPipe: rdata = pipeline_reg_pkg::reg_read(off, sum_q, pipe_hw);
      default: rdata = '0;
    endcase
  end

  // ---- Flops (TMR at Tmr = 1) -------------------------------------------------------

  logic [4:0] mm;

  prim_tmr_reg #(
    .Width($bits(cfg_regs_t)),
    .ResetValue(CfgReset),
    .Tmr(Tmr)
  ) u_cfg_reg (
    .clk_i,
    .rst_ni,
    .d_i(cfg_d),
    .q_o(cfg_q),
    .mismatch_o(mm[0])
  );
  prim_tmr_reg #(
    .Width($bits(detector_reg_pkg::kp_t)),
    .Tmr(Tmr)
  ) u_kp_reg (
    .clk_i,
    .rst_ni,
    .d_i(kp_d),
    .q_o(kp_q),
    .mismatch_o(mm[1])
  );
  prim_tmr_reg #(
    .Width($bits(pipeline_reg_pkg::sum_t)),
    .Tmr(Tmr)
  ) u_sum_reg (
    .clk_i,
    .rst_ni,
    .d_i(sum_d),
    .q_o(sum_q),
    .mismatch_o(mm[2])
  );
  prim_tmr_reg #(
    .Width(16),
    .Tmr(Tmr)
  ) u_flags_reg (
    .clk_i,
    .rst_ni,
    .d_i(last_flags_d),
    .q_o(last_flags_q),
    .mismatch_o(mm[3])
  );
  prim_tmr_reg #(
    .Width(32),
    .Tmr(Tmr)
  ) u_rdata_reg (
    .clk_i,
    .rst_ni,
    .d_i(rdata),
    .q_o(reg_rdata_o),
    .mismatch_o(mm[4])
  );

  assign tmr_err_o = |mm;

endmodule
