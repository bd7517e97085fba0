// Test wrapper of dut/dog/dv/test_dog_blur.py: the six blurs of the pyramid,
// dog_blur with K_init (8-bit input, shift 16) and with K_1..K_5 (12-bit
// input, shift 20), side by side on one input stream, so one build and one
// simulation check every kernel (REQ-DOG-3, REQ-DOG-4).  Blur 0 takes the low
// 8 bits of the input; each blur's outputs are its own, unchanged.
module dog_blur_tb #(
  parameter int unsigned W = 16,
  parameter int unsigned H = 8,
  localparam int unsigned NB = 6,
  localparam int unsigned ColW = $clog2(W),
  localparam int unsigned RowW = $clog2(H)
) (
  input  logic                       clk_i,
  input  logic                       rst_ni,
  input  logic                       s_valid_i,
  input  logic [11:0]                s_data_i,
  input  logic                       s_sof_i,
  output logic [NB-1:0]              m_valid_o,
  output logic [NB-1:0][11:0]        m_data_o,
  output logic [NB-1:0][11:0]        m_centre_o,
  output logic [NB-1:0][RowW-1:0]    m_row_o,
  output logic [NB-1:0][ColW-1:0]    m_col_o,
  output logic [NB-1:0]              err_sof_o
);

  localparam int unsigned TapW = dog_pkg::TapW;
  localparam int unsigned RI = dog_pkg::RInit;
  logic [7:0] init_centre;

  dog_blur #(
    .W    (W),
    .H    (H),
    .R    (RI),
    .InW  (8),
    .TapW (TapW),
    .Taps (dog_pkg::KInit[TapW*(RI+1)-1:0]),
    .Shift(dog_pkg::ShiftInit),
    .OutW (12)
  ) u_init (
    .clk_i,
    .rst_ni,
    .s_valid_i,
    .s_data_i  (s_data_i[7:0]),
    .s_sof_i,
    .m_valid_o (m_valid_o[0]),
    .m_data_o  (m_data_o[0]),
    .m_centre_o(init_centre),
    .m_row_o   (m_row_o[0]),
    .m_col_o   (m_col_o[0]),
    .err_sof_o (err_sof_o[0])
  );
  assign m_centre_o[0] = {4'b0, init_centre};

  for (genvar i = 1; i < NB; i++) begin : g_layer
    localparam int unsigned R = dog_pkg::RLayer[i];

    dog_blur #(
      .W    (W),
      .H    (H),
      .R    (R),
      .InW  (12),
      .TapW (TapW),
      .Taps (dog_pkg::KLayer[i][TapW*(R+1)-1:0]),
      .Shift(dog_pkg::ShiftLayer),
      .OutW (12)
    ) u_blur (
      .clk_i,
      .rst_ni,
      .s_valid_i,
      .s_data_i,
      .s_sof_i,
      .m_valid_o (m_valid_o[i]),
      .m_data_o  (m_data_o[i]),
      .m_centre_o(m_centre_o[i]),
      .m_row_o   (m_row_o[i]),
      .m_col_o   (m_col_o[i]),
      .err_sof_o (err_sof_o[i])
    );
  end

endmodule
