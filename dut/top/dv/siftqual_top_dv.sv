// siftqual_top with its observation ports: the grey stream, the keypoint
// stream between the keypoint core and the matching core, and whether the
// pipeline still holds work.  A DV wrapper, like sift_core_tb: the design's
// ports stay those of REQ-TOP-1, the harness and the environment see the
// stages inside through these.
//
// busy_o: the receiver holds or delivers a frame, a frame that left the
// front end has not yet closed in the keypoint stream (the pyramid and the
// keypoint core work on it), the matching core has a frame open or is
// closing one, or an output byte waits.  A harness that has sent its last
// input is done once busy_o has stayed low a few clocks.
module siftqual_top_dv #(
  parameter int unsigned W        = 128,
  parameter int unsigned H        = 64,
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
  input  logic          clk_i,
  input  logic          rst_ni,
  input  logic [7:0]    s_tdata_i,
  input  logic          s_tvalid_i,
  output logic          s_tready_o,
  input  logic          s_tlast_i,
  input  logic          s_tuser_i,
  input  logic          eos_i,
  output logic [7:0]    m_tdata_o,
  output logic          m_tvalid_o,
  input  logic          m_tready_i,
  output logic          m_tlast_o,
  output logic          rgb_valid_o,
  output logic [7:0]    rgb_r_o,
  output logic [7:0]    rgb_g_o,
  output logic [7:0]    rgb_b_o,
  output logic          rgb_sof_o,
  output logic          rgb_eol_o,
  output logic          rgb_eof_o,
  input  logic          reg_we_i,
  input  logic [10:0]   reg_addr_i,
  input  logic [31:0]   reg_wdata_i,
  output logic [31:0]   reg_rdata_o,
  // observation
  output logic [7:0]    grey_o,
  output logic [15:0]   frame_count_o,   // the front end's frame, with rgb_eof_o
  output logic [15:0]   block_id_o,
  output logic [15:0]   flags_o,
  output logic          kp_fire_o,       // a keypoint-stream beat taken
  output logic [1:0]    kp_kind_o,
  output logic [1799:0] kp_data_o,
  output logic [11:0]   kp_score_o,
  output logic          busy_o
);

  siftqual_top #(
    .W(W), .H(H), .NumBufs(NumBufs), .NE0(NE0), .NE1(NE1), .NE2(NE2), .NE3(NE3), .NR(NR),
    .LimitMax(LimitMax), .P(P), .Tmr(Tmr), .Ecc(Ecc)
  ) u_top (
    .clk_i, .rst_ni,
    .s_tdata_i, .s_tvalid_i, .s_tready_o, .s_tlast_i, .s_tuser_i, .eos_i,
    .m_tdata_o, .m_tvalid_o, .m_tready_i, .m_tlast_o,
    .rgb_valid_o, .rgb_r_o, .rgb_g_o, .rgb_b_o, .rgb_sof_o, .rgb_eol_o, .rgb_eof_o,
    .reg_we_i, .reg_addr_i, .reg_wdata_i, .reg_rdata_o
  );

  assign grey_o        = u_top.grey;
  assign frame_count_o = u_top.front_frame_count;
  assign block_id_o    = u_top.front_block_id;
  assign flags_o       = u_top.front_flags;
  assign kp_fire_o     = u_top.kp_fire;
  assign kp_kind_o     = u_top.kp_kind;
  assign kp_data_o     = u_top.kp_data;
  assign kp_score_o    = u_top.kp_score;

  // Frames out of the front end and frames closed in the keypoint stream.
  logic [15:0] front_eofs_q, kp_eofs_q;
  logic [15:0] rx_sofs_q;  // frames the receiver started
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      front_eofs_q <= '0;
      kp_eofs_q    <= '0;
      rx_sofs_q    <= '0;
    end else begin
      if (u_top.bayer_valid && u_top.bayer_sof) rx_sofs_q <= rx_sofs_q + 1'b1;
      if (rgb_valid_o && rgb_eof_o) front_eofs_q <= front_eofs_q + 1'b1;
      if (kp_fire_o && kp_kind_o == match_pkg::KindEof) kp_eofs_q <= kp_eofs_q + 1'b1;
    end
  end

  assign busy_o = u_top.rx_busy || rx_sofs_q != front_eofs_q || front_eofs_q != kp_eofs_q || u_top.u_match.frame_open
               || u_top.u_match.frame_closing || m_tvalid_o;

endmodule
