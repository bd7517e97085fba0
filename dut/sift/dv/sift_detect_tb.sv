// Test wrapper of sift_detect: dog_pyramid feeding one sift_detect per
// octave, so the tests drive grey pixels and every layer's timing is the
// pyramid's own.  Positions are at the widths of octave 0, one lane per
// octave; kp_ready_i has a bit per octave.
module sift_detect_tb #(
  parameter int unsigned W = 128,
  parameter int unsigned H = 64,
  parameter int unsigned FifoDepth = 16,
  localparam int unsigned ColW = $clog2(W),
  localparam int unsigned RowW = $clog2(H)
) (
  input  logic                        clk_i,
  input  logic                        rst_ni,
  input  logic                        s_valid_i,
  input  logic [7:0]                  s_data_i,
  input  logic                        s_sof_i,
  input  logic [11:0]                 contrast_i,
  output logic [3:0]                  kp_valid_o,
  input  logic [3:0]                  kp_ready_i,
  output logic [3:0][1:0]             kp_layer_o,
  output logic [3:0][RowW-1:0]        kp_r_o,
  output logic [3:0][ColW-1:0]        kp_c_o,
  output logic [3:0][10:0]            kp_x_o,
  output logic [3:0][10:0]            kp_y_o,
  output logic [3:0][12:0]            kp_value_o,
  output logic [3:0]                  kp_polarity_o,
  output logic [3:0][1:0]             kp_step_o,
  output logic [3:0][RowW-1:0]        scan_row_o,
  output logic [3:0]                  frame_done_o,
  output logic [3:0][15:0]            overflow_o,
  output logic                        err_sof_o
);

  logic [3:0][5:0]            m_valid;
  logic [3:0][5:0][11:0]      m_gauss;
  logic [3:0][4:0][12:0]      m_dog;
  logic [3:0][5:0][RowW-1:0]  m_row;
  logic [3:0][5:0][ColW-1:0]  m_col;

  dog_pyramid #(
    .W(W),
    .H(H)
  ) u_pyramid (
    .clk_i,
    .rst_ni,
    .s_valid_i,
    .s_data_i,
    .s_sof_i,
    .m_valid_o(m_valid),
    .m_gauss_o(m_gauss),
    .m_dog_o  (m_dog),
    .m_row_o  (m_row),
    .m_col_o  (m_col),
    .err_sof_o
  );

  for (genvar k = 0; k < 4; k++) begin : g_oct
    localparam int unsigned ColWk = $clog2(W >> k);
    localparam int unsigned RowWk = $clog2(H >> k);
    logic [4:0][RowWk-1:0] row;
    logic [4:0][ColWk-1:0] col;
    logic [RowWk-1:0] r, scan;
    logic [ColWk-1:0] c;

    for (genvar j = 0; j < 5; j++) begin : g_pos
      assign row[j] = m_row[k][j+1][RowWk-1:0];
      assign col[j] = m_col[k][j+1][ColWk-1:0];
    end

    sift_detect #(
      .W(W),
      .H(H),
      .K(k),
      .FifoDepth(FifoDepth)
    ) u_detect (
      .clk_i,
      .rst_ni,
      .d_valid_i    (m_valid[k][5:1]),
      .d_data_i     (m_dog[k]),
      .d_row_i      (row),
      .d_col_i      (col),
      .contrast_i,
      .kp_valid_o   (kp_valid_o[k]),
      .kp_ready_i   (kp_ready_i[k]),
      .kp_layer_o   (kp_layer_o[k]),
      .kp_r_o       (r),
      .kp_c_o       (c),
      .kp_x_o       (kp_x_o[k]),
      .kp_y_o       (kp_y_o[k]),
      .kp_value_o   (kp_value_o[k]),
      .kp_polarity_o(kp_polarity_o[k]),
      .kp_step_o    (kp_step_o[k]),
      .scan_row_o   (scan),
      .frame_done_o (frame_done_o[k]),
      .overflow_o   (overflow_o[k])
    );
    assign kp_r_o[k] = RowW'(r);
    assign kp_c_o[k] = ColW'(c);
    assign scan_row_o[k] = RowW'(scan);
  end

  logic unused;
  assign unused = ^{m_gauss, m_valid[0][0], m_valid[1][0], m_valid[2][0], m_valid[3][0],
                    m_row[0][0], m_row[1][0], m_row[2][0], m_row[3][0],
                    m_col[0][0], m_col[1][0], m_col[2][0], m_col[3][0]};

endmodule
