// dog_pyramid feeding sift_core: grey pixels in, the keypoint stream out, so
// the core sees the pyramid's real layer timing.  Each frame's metadata
// are made here: frame_count counts s_sof_i since reset, block_id is
// frame_count + 1, and the flags (flags_i) arrive with the frame's last
// pixel, as the front end gives them.
module sift_core_tb #(
  parameter int unsigned W = 128,
  parameter int unsigned H = 64,
  parameter int unsigned NE0 = 12,
  parameter int unsigned NE1 = 8,
  parameter int unsigned NE2 = 4,
  parameter int unsigned NE3 = 2,
  parameter int unsigned NR = 44,
  parameter int unsigned ResDepth = 512,
  localparam int unsigned EMax = NE0 > NE1 ? (NE0 > NE2 ? (NE0 > NE3 ? NE0 : NE3)
                                                       : (NE2 > NE3 ? NE2 : NE3))
                                           : (NE1 > NE2 ? (NE1 > NE3 ? NE1 : NE3)
                                                       : (NE2 > NE3 ? NE2 : NE3))
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  input  logic             s_valid_i,
  input  logic [7:0]       s_data_i,
  input  logic             s_sof_i,
  input  logic [15:0]      flags_i,
  input  logic [11:0]      contrast_i,
  output logic             kp_valid_o,
  input  logic             kp_ready_i,
  output logic [1:0]       kp_kind_o,
  output logic [1799:0]    kp_data_o,
  output logic [11:0]      kp_score_o,
  output logic [3:0][31:0] dropped_o,
  output logic [3:0][31:0] lost_o,
  output logic [3:0][15:0] det_overflow_o,
  output logic [3:0][31:0] busy_o,
  output logic [15:0]      frames_o,
  output logic             err_sof_o,
  // Each engine's busy cycles since reset (the bench's utilisation): a DV
  // count, read out of the octaves, not a port of the core.
  output logic [3:0][EMax-1:0][31:0] eng_busy_o,
  // Each octave's largest occupancy since the current frame's first pixel
  // (the bench's queue figures), DV like eng_busy_o: [0] the detector's
  // candidate FIFO, [1] the admission queue, [2] the reorder store's
  // sequence numbers posted and not yet read.
  output logic [3:0][2:0][15:0] occ_peak_o
);
  localparam int unsigned ColW = $clog2(W);
  localparam int unsigned RowW = $clog2(H);
  localparam int unsigned PixW = $clog2(W * H + 1);

  logic [3:0][5:0]           l_valid;
  logic [3:0][5:0][11:0]     l_gauss;
  logic [3:0][4:0][12:0]     l_dog;
  logic [3:0][5:0][RowW-1:0] l_row;
  logic [3:0][5:0][ColW-1:0] l_col;

  dog_pyramid #(.W(W), .H(H)) u_pyramid (
    .clk_i, .rst_ni, .s_valid_i, .s_data_i, .s_sof_i,
    .m_valid_o(l_valid), .m_gauss_o(l_gauss), .m_dog_o(l_dog),
    .m_row_o(l_row), .m_col_o(l_col), .err_sof_o
  );

  logic [15:0]     count_q;
  logic [PixW-1:0] pix_q;
  logic            sof, eof;
  assign sof = s_valid_i && s_sof_i;
  assign eof = s_valid_i && (sof ? PixW'(W * H) == PixW'(1) : pix_q == PixW'(W * H - 1));
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      count_q <= '0;
      pix_q   <= '0;
    end else begin
      if (sof) count_q <= count_q + 1'b1;
      if (s_valid_i) pix_q <= sof ? PixW'(1) : pix_q + 1'b1;
    end
  end

  sift_core #(
    .W(W), .H(H), .NE0(NE0), .NE1(NE1), .NE2(NE2), .NE3(NE3), .NR(NR), .ResDepth(ResDepth)
  ) u_core (
    .clk_i, .rst_ni,
    .l_valid_i(l_valid), .l_gauss_i(l_gauss), .l_dog_i(l_dog), .l_row_i(l_row), .l_col_i(l_col),
    .err_sof_i(err_sof_o),
    .sof_i(sof), .sof_frame_count_i(count_q), .sof_block_id_i(count_q + 16'd1),
    .eof_i(eof), .eof_flags_i(flags_i),
    .contrast_i,
    .kp_valid_o, .kp_ready_i, .kp_kind_o, .kp_data_o, .kp_score_o,
    .dropped_o, .lost_o, .det_overflow_o, .busy_o, .frames_o
  );

  logic [3:0][EMax-1:0] e_busy;
  for (genvar k = 0; k < 4; k++) begin : g_busy
    assign e_busy[k] = EMax'(u_core.g_oct[k].u_octave.e_busy);
  end
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) eng_busy_o <= '0;
    else
      for (int k = 0; k < 4; k++)
        for (int e = 0; e < int'(EMax); e++)
          eng_busy_o[k][e] <= eng_busy_o[k][e] + 32'(e_busy[k][e]);
  end

  // The reorder store's sequence numbers count modulo its ResDepth / 2 slots.
  localparam logic [15:0] SeqMask = 16'(ResDepth / 2 - 1);
  logic [3:0][2:0][15:0] occ;
  for (genvar k = 0; k < 4; k++) begin : g_occ
    assign occ[k] = {(16'(u_core.g_oct[k].u_octave.seq_q) - 16'(u_core.g_oct[k].u_octave.rd_seq))
                       & SeqMask,
                     16'(u_core.g_oct[k].u_octave.q_count),
                     16'(u_core.g_oct[k].u_octave.u_detect.count_q)};
  end
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) occ_peak_o <= '0;
    else
      for (int k = 0; k < 4; k++)
        for (int q = 0; q < 3; q++)
          if (sof) occ_peak_o[k][q] <= occ[k][q];
          else if (occ[k][q] > occ_peak_o[k][q]) occ_peak_o[k][q] <= occ[k][q];
  end
endmodule
