// The whole pipeline (REQ-TOP): camera packets in, match packets out.
//
//   Ethernet in ─► frontend_top ─► dog_pyramid ─► sift_core ─► match_top ─► Ethernet out
//   (AXI-S 8 bit)  receiver,        4 octaves of   detector,    matcher,
//                  demosaic, grey   G and DoG      engines      transmitter
//                      │
//                      └─► RGB stream (REQ-BAYER-4)
//
// Each stage is its block's top, unchanged; this module joins them, gives
// the keypoint stream its frame metadata and holds the one register port
// (dut/top/README.md).  The keypoint stream's SOF takes frame_count and
// block_id from the receiver's frame as the demosaic starts it (the
// receiver holds them from its SOF to its next one, and its next SOF comes
// at least W*H clocks after this one, later than the demosaic's latency),
// and its EOF the front end's final flags with the frame's last grey pixel
// (REQ-KPS-4).
//
// Register port: reg_addr_i is a byte address of the pipeline map
// (dut/regs/siftqual_regs.md); bits 10:8 choose the window: 0 the matching
// core (match_regs), 1 the receiver, 4 the detector, 6 the summary
// (siftqual_top_regs).  rdata_o is the register addressed in the previous
// cycle; other windows read 0 and ignore writes.
module siftqual_top #(
  parameter int unsigned W        = 2048,
  parameter int unsigned H        = 1088,
  parameter int unsigned NumBufs  = 2,
  parameter int unsigned NE0      = 12,
  parameter int unsigned NE1      = 8,
  parameter int unsigned NE2      = 4,
  parameter int unsigned NE3      = 2,
  parameter int unsigned NR       = 44,
  parameter int unsigned LimitMax = 512,
  parameter int unsigned P        = 1,
  parameter bit          Tmr      = 1'b0,
  parameter bit          Ecc      = 1'b0
) (
  input  logic        clk_i,
  input  logic        rst_ni,
  // Ethernet in: the MAC's receive stream (REQ-RX-16) and end of stream (REQ-RX-17)
  input  logic [7:0]  s_tdata_i,
  input  logic        s_tvalid_i,
  output logic        s_tready_o,
  input  logic        s_tlast_i,
  input  logic        s_tuser_i,
  input  logic        eos_i,
  // Ethernet out: the match packets (REQ-TX), AXI4-Stream 8 bit
  output logic [7:0]  m_tdata_o,
  output logic        m_tvalid_o,
  input  logic        m_tready_i,
  output logic        m_tlast_o,
  // RGB in raster order, one pixel a clock, no back-pressure (REQ-BAYER-4)
  output logic        rgb_valid_o,
  output logic [7:0]  rgb_r_o,
  output logic [7:0]  rgb_g_o,
  output logic [7:0]  rgb_b_o,
  output logic        rgb_sof_o,
  output logic        rgb_eol_o,
  output logic        rgb_eof_o,
  // Register port (REQ-TOP-3)
  input  logic        reg_we_i,
  input  logic [10:0] reg_addr_i,
  input  logic [31:0] reg_wdata_i,
  output logic [31:0] reg_rdata_o
);

  localparam int unsigned ColW = $clog2(W);
  localparam int unsigned RowW = $clog2(H);

  // ---- Registers ---------------------------------------------------------------

  logic [15:0] cfg_udp_port;
  logic [13:0] cfg_max_payload;
  logic [12:0] cfg_contrast;
  logic clamp, regs_tmr_err;
  logic [31:0] match_rdata, top_rdata;
  logic match_win_q;

  // ---- Front end -----------------------------------------------------------------

  logic bayer_valid, bayer_sof, bayer_eof;
  logic [7:0] bayer_data;
  logic [15:0] bayer_frame_count, bayer_block_id, bayer_flags;
  logic [15:0] front_frame_count, front_block_id;
  logic grey_valid, grey_sof, grey_eof;
  logic [7:0]        grey;
  logic [15:0]       front_flags;
  logic [17:0][31:0] rx_cnt;
  logic rx_busy, rx_block_open, front_err_sof;

  frontend_top #(
    .W      (W),
    .H      (H),
    .NumBufs(NumBufs)
  ) u_front (
    .clk_i,
    .rst_ni,
    .s_tdata_i,
    .s_tvalid_i,
    .s_tready_o,
    .s_tlast_i,
    .s_tuser_i,
    .eos_i,
    .cfg_udp_port_i     (cfg_udp_port),
    .cfg_max_payload_i  (cfg_max_payload),
    .bayer_valid_o      (bayer_valid),
    .bayer_data_o       (bayer_data),
    .bayer_sof_o        (bayer_sof),
    .bayer_eof_o        (bayer_eof),
    .bayer_frame_count_o(bayer_frame_count),
    .bayer_block_id_o   (bayer_block_id),
    .bayer_flags_o      (bayer_flags),
    .m_valid_o          (grey_valid),
    .m_r_o              (rgb_r_o),
    .m_g_o              (rgb_g_o),
    .m_b_o              (rgb_b_o),
    .m_grey_o           (grey),
    .m_sof_o            (grey_sof),
    .m_eol_o            (rgb_eol_o),
    .m_eof_o            (grey_eof),
    .m_frame_count_o    (front_frame_count),
    .m_block_id_o       (front_block_id),
    .m_flags_o          (front_flags),
    .rx_cnt_o           (rx_cnt),
    .rx_busy_o          (rx_busy),
    .rx_block_open_o    (rx_block_open),
    .err_sof_o          (front_err_sof)
  );

  assign rgb_valid_o = grey_valid;
  assign rgb_sof_o   = grey_sof;
  assign rgb_eof_o   = grey_eof;

  // ---- Pyramid -------------------------------------------------------------------

  logic [3:0][5:0]           l_valid;
  logic [3:0][5:0][11:0]     l_gauss;
  logic [3:0][4:0][12:0]     l_dog;
  logic [3:0][5:0][RowW-1:0] l_row;
  logic [3:0][5:0][ColW-1:0] l_col;
  logic                      pyr_err_sof;

  dog_pyramid #(
    .W(W),
    .H(H)
  ) u_pyramid (
    .clk_i,
    .rst_ni,
    .s_valid_i (grey_valid),
    .s_data_i  (grey),
    .s_sof_i   (grey_sof),
    .m_valid_o (l_valid),
    .m_gauss_o (l_gauss),
    .m_dog_o   (l_dog),
    .m_row_o   (l_row),
    .m_col_o   (l_col),
    .err_sof_o (pyr_err_sof)
  );

  // ---- Keypoint core -------------------------------------------------------------

  logic kp_valid, kp_ready;
  logic [1:0]        kp_kind;
  logic [1799:0]     kp_data;
  logic [11:0]       kp_score;
  logic [3:0][31:0] kp_dropped, kp_lost, kp_busy;
  logic [3:0][15:0]  det_overflow;
  logic [15:0]       kp_frames;
  logic [11:0]       contrast;

  // DoG magnitudes are at most 4080 (REQ-DOG-2): a threshold above 4095
  // keeps nothing, as 4095 does.
  assign contrast = cfg_contrast > 13'd4095 ? 12'd4095 : cfg_contrast[11:0];

  sift_core #(
    .W  (W),
    .H  (H),
    .NE0(NE0),
    .NE1(NE1),
    .NE2(NE2),
    .NE3(NE3),
    .NR (NR)
  ) u_core (
    .clk_i,
    .rst_ni,
    .l_valid_i        (l_valid),
    .l_gauss_i        (l_gauss),
    .l_dog_i          (l_dog),
    .l_row_i          (l_row),
    .l_col_i          (l_col),
    .err_sof_i        (pyr_err_sof),
    .sof_i            (grey_valid && grey_sof),
    .sof_frame_count_i(bayer_frame_count),
    .sof_block_id_i   (bayer_block_id),
    .eof_i            (grey_valid && grey_eof),
    .eof_flags_i      (front_flags),
    .contrast_i       (contrast),
    .kp_valid_o       (kp_valid),
    .kp_ready_i       (kp_ready),
    .kp_kind_o        (kp_kind),
    .kp_data_o        (kp_data),
    .kp_score_o       (kp_score),
    .dropped_o        (kp_dropped),
    .lost_o           (kp_lost),
    .det_overflow_o   (det_overflow),
    .busy_o           (kp_busy),
    .frames_o         (kp_frames)
  );

  // ---- Matching core and transmitter -------------------------------------------

  match_top #(
    .LimitMax(LimitMax),
    .P       (P),
    .Tmr     (Tmr),
    .Ecc     (Ecc)
  ) u_match (
    .clk_i,
    .rst_ni,
    .kp_valid_i  (kp_valid),
    .kp_ready_o  (kp_ready),
    .kp_kind_i   (kp_kind),
    .kp_data_i   (kp_data),
    .kp_score_i  (kp_score),
    .eth_tdata_o (m_tdata_o),
    .eth_tvalid_o(m_tvalid_o),
    .eth_tready_i(m_tready_i),
    .eth_tlast_o (m_tlast_o),
    .reg_we_i    (reg_we_i && reg_addr_i[10:8] == 3'd0),
    .reg_addr_i  (reg_addr_i[7:0]),
    .reg_wdata_i,
    .reg_rdata_o (match_rdata),
    .cfg_clamp_i (clamp),
    .tmr_err_i   (regs_tmr_err)
  );

  // ---- The stream's frame state, the registers ---------------------------------

  logic kp_fire, kp_open_q;
  assign kp_fire = kp_valid && kp_ready;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) kp_open_q <= 1'b0;
    else if (kp_fire && kp_kind == match_pkg::KindSof) kp_open_q <= 1'b1;
    else if (kp_fire && kp_kind == match_pkg::KindEof) kp_open_q <= 1'b0;
  end

  siftqual_top_regs #(
    .Tmr(Tmr)
  ) u_regs (
    .clk_i,
    .rst_ni,
    .reg_we_i,
    .reg_addr_i,
    .reg_wdata_i,
    .reg_rdata_o     (top_rdata),
    .clamp_o         (clamp),
    .rx_udp_port_o   (cfg_udp_port),
    .rx_max_payload_o(cfg_max_payload),
    .contrast_o      (cfg_contrast),
    .rx_cnt_i        (rx_cnt),
    .rx_busy_i       (rx_busy),
    .rx_block_open_i (rx_block_open),
    .frame_in_i      (grey_valid && grey_eof),
    .frame_in_flags_i(front_flags),
    .kp_fire_i       (kp_fire && kp_kind == match_pkg::KindKp),
    .kp_octave_i     (kp_data[1791:1790]),
    .kp_eof_i        (kp_fire && kp_kind == match_pkg::KindEof),
    .kp_eof_flags_i  (kp_data[15:0]),
    .kp_frame_open_i (kp_open_q),
    .dropped_i       (kp_dropped),
    .lost_i          (kp_lost),
    .det_overflow_i  (det_overflow),
    .kp_frames_i     (kp_frames),
    .abandoned_i     (front_err_sof || pyr_err_sof),
    .tmr_err_o       (regs_tmr_err)
  );

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) match_win_q <= 1'b1;
    else match_win_q <= reg_addr_i[10:8] == 3'd0;
  end
  assign reg_rdata_o = match_win_q ? match_rdata : top_rdata;

  // The engines' busy cycles are a DV figure (the bench reads them in the
  // octaves); the receiver's stage and the front end's metadata at EOF are
  // the front end's observation ports.
  logic unused;
  assign unused = ^{kp_busy, bayer_data, bayer_eof, bayer_flags, front_frame_count, front_block_id};

`ifndef SYNTHESIS
  // The SOF's metadata are the receiver's current frame's: the receiver
  // never starts a frame before the demosaic has started the one before.
  logic rx_ahead_q, chk_on_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      rx_ahead_q <= 1'b0;
      chk_on_q   <= 1'b0;
    end else begin
      chk_on_q <= 1'b1;
      if (bayer_valid && bayer_sof) rx_ahead_q <= 1'b1;
      else if (grey_valid && grey_sof) rx_ahead_q <= 1'b0;
    end
  end
  SofMetaCurrent_A :
  assert property (@(posedge clk_i) disable iff (!chk_on_q)
                   (bayer_valid && bayer_sof) |-> !rx_ahead_q || (grey_valid && grey_sof));
`endif

endmodule
