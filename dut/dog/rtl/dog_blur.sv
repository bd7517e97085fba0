// One blur of the pyramid (REQ-DOG-4): the vertical pass on line buffers,
// the horizontal pass on a shift register, no rounding between them, the
// final rounding, border replicated on all four edges.  Beside each output
// value comes the input value at the same position (the centre), from which
// the octave forms the DoG layer (REQ-DOG-2) without a line buffer of its
// own.
module dog_blur #(
  parameter int unsigned W = 2048,
  parameter int unsigned H = 1088,
  parameter int unsigned R = 3,
  parameter int unsigned InW = 8,
  parameter int unsigned TapW = 10,
  parameter logic [TapW*(R+1)-1:0] Taps = '0,
  parameter int unsigned Shift = 16,
  parameter int unsigned OutW = 12,
  localparam int unsigned ColW = $clog2(W),
  localparam int unsigned RowW = $clog2(H)
) (
  input  logic            clk_i,
  input  logic            rst_ni,
  input  logic            s_valid_i,
  input  logic [InW-1:0]  s_data_i,
  input  logic            s_sof_i,
  output logic            m_valid_o,
  output logic [OutW-1:0] m_data_o,
  output logic [InW-1:0]  m_centre_o,
  output logic [RowW-1:0] m_row_o,
  output logic [ColW-1:0] m_col_o,
  output logic            err_sof_o
);

  localparam int unsigned VSumW = InW + TapW;

  logic             v_valid;
  logic [VSumW-1:0] v_sum;
  logic [InW-1:0]   v_centre;
  logic [RowW-1:0]  v_row;
  logic [ColW-1:0]  v_col;

  dog_vpass #(
    .W   (W),
    .H   (H),
    .R   (R),
    .InW (InW),
    .TapW(TapW),
    .Taps(Taps)
  ) u_vpass (
    .clk_i,
    .rst_ni,
    .s_valid_i,
    .s_data_i,
    .s_sof_i,
    .m_valid_o (v_valid),
    .m_sum_o   (v_sum),
    .m_centre_o(v_centre),
    .m_row_o   (v_row),
    .m_col_o   (v_col),
    .err_sof_o
  );

  dog_hpass #(
    .W    (W),
    .H    (H),
    .R    (R),
    .InW  (VSumW),
    .CW   (InW),
    .TapW (TapW),
    .Taps (Taps),
    .Shift(Shift),
    .OutW (OutW)
  ) u_hpass (
    .clk_i,
    .rst_ni,
    .s_valid_i (v_valid),
    .s_sum_i   (v_sum),
    .s_centre_i(v_centre),
    .s_row_i   (v_row),
    .s_col_i   (v_col),
    .m_valid_o,
    .m_data_o,
    .m_centre_o,
    .m_row_o,
    .m_col_o
  );

endmodule
