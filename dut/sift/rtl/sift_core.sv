// The keypoint core: the layer streams of dog_pyramid in, the keypoint
// stream of REQ-KPS out (dut/SPEC.md sections 5 to 9; dut/sift/README.md).
//
// Four sift_octave (detector, credit rule, window rings, NE_k engines,
// collector) and sift_merge (REQ-KP-6 order, SOF/EOF).  The frame's
// metadata arrive apart: frame_count and block_id with the frame's first
// pixel (sof_i), the flags with its end (eof_i), as the front end finalises
// them (REQ-KPS-4).  err_sof_i is the pyramid's: when it abandons a frame,
// the octaves are reset (the registered pulse flush_q on their reset: a
// frame's windows, queues and engines never outlive it) and the merger ends
// the frame it is sending with KP_OVERFLOW; the next frame is exact.
module sift_core #(
  parameter int unsigned W = 2048,
  parameter int unsigned H = 1088,
  parameter int unsigned NE0 = 12,
  parameter int unsigned NE1 = 8,
  parameter int unsigned NE2 = 4,
  parameter int unsigned NE3 = 2,
  parameter int unsigned NR = 44,
  parameter int unsigned QDepth = 128,
  parameter int unsigned ResDepth = 512,
  localparam int unsigned ColW = $clog2(W),
  localparam int unsigned RowW = $clog2(H),
  localparam int unsigned KeyW = sift_core_pkg::KeyW,
  localparam int unsigned ResW = 2 + KeyW + 12 + 1800
) (
  input  logic                          clk_i,
  input  logic                          rst_ni,
  // dog_pyramid's layer streams
  input  logic [3:0][5:0]               l_valid_i,
  input  logic [3:0][5:0][11:0]         l_gauss_i,
  input  logic [3:0][4:0][12:0]         l_dog_i,
  input  logic [3:0][5:0][RowW-1:0]     l_row_i,
  input  logic [3:0][5:0][ColW-1:0]     l_col_i,
  input  logic                          err_sof_i,
  // frame metadata
  input  logic                          sof_i,
  input  logic [15:0]                   sof_frame_count_i,
  input  logic [15:0]                   sof_block_id_i,
  input  logic                          eof_i,
  input  logic [15:0]                   eof_flags_i,
  // configuration (REQ-KP-2)
  input  logic [11:0]                   contrast_i,
  // the keypoint stream to match_top
  output logic                          kp_valid_o,
  input  logic                          kp_ready_i,
  output logic [1:0]                    kp_kind_o,
  output logic [1799:0]                 kp_data_o,
  output logic [11:0]                   kp_score_o,
  // status
  output logic [3:0][31:0]              dropped_o,
  output logic [3:0][31:0]              lost_o,
  output logic [3:0][15:0]              det_overflow_o,
  output logic [3:0][31:0]              busy_o,
  output logic [15:0]                   frames_o
);

  // The octaves' reset: rst_ni, or one cycle after the pyramid abandoned a frame.
  logic flush_q, oct_rst_n;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) flush_q <= 1'b0;
    else flush_q <= err_sof_i;
  end
  assign oct_rst_n = rst_ni && !flush_q;

  logic [3:0] res_valid, res_pop;
  logic [3:0][ResW-1:0]  res_data;
  logic [3:0][KeyW-1:0]  lb;

  for (genvar k = 0; k < 4; k++) begin : g_oct
    localparam int unsigned Wk = W >> k;
    localparam int unsigned Hk = H >> k;
    localparam int unsigned ColWk = $clog2(Wk);
    localparam int unsigned RowWk = $clog2(Hk);
    localparam int unsigned NEk = (k == 0) ? NE0 : (k == 1) ? NE1 : (k == 2) ? NE2 : NE3;

    logic [5:0][RowWk-1:0] row;
    logic [5:0][ColWk-1:0] col;
    for (genvar i = 0; i < 6; i++) begin : g_pos
      assign row[i] = RowWk'(l_row_i[k][i]);
      assign col[i] = ColWk'(l_col_i[k][i]);
    end
    logic unused_pos;
    assign unused_pos = ^{l_row_i[k], l_col_i[k],
                          l_gauss_i[k][0], l_gauss_i[k][4], l_gauss_i[k][5]};

    sift_octave #(
      .W(W),
      .H(H),
      .K(k),
      .NE(NEk),
      .NR(NR),
      .QDepth(QDepth),
      .ResDepth(ResDepth)
    ) u_octave (
      .clk_i,
      .rst_ni        (oct_rst_n),
      .l_valid_i     (l_valid_i[k]),
      .l_gauss_i     (l_gauss_i[k]),
      .l_dog_i       (l_dog_i[k]),
      .l_row_i       (row),
      .l_col_i       (col),
      .contrast_i,
      .res_valid_o   (res_valid[k]),
      .res_pop_i     (res_pop[k]),
      .res_data_o    (res_data[k]),
      .lb_o          (lb[k]),
      .dropped_o     (dropped_o[k]),
      .lost_o        (lost_o[k]),
      .det_overflow_o(det_overflow_o[k]),
      .busy_o        (busy_o[k])
    );
  end

  sift_merge #(
    .H(H),
    .ResW(ResW)
  ) u_merge (
    .clk_i,
    .rst_ni,
    .res_valid_i      (res_valid),
    .res_data_i       (res_data),
    .res_pop_o        (res_pop),
    .lb_i             (lb),
    .flush_i          (flush_q),
    .sof_i,
    .sof_frame_count_i,
    .sof_block_id_i,
    .eof_i,
    .eof_flags_i,
    .kp_valid_o,
    .kp_ready_i,
    .kp_kind_o,
    .kp_data_o,
    .kp_score_o,
    .frames_o
  );

endmodule
