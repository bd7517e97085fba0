// The Gaussian and Difference-of-Gaussian pyramid, dut/SPEC.md REQ-DOG-1..5,
// at one pixel per clock (REQ-SYS-2); dut/dog/README.md has the interface,
// the timing, the memory budget and the error reaction.
//
// K_init takes the grey stream to G[0][0]; each octave cascades K_1..K_5;
// the even rows and columns of G[k][3] are G[k+1][0].  Every octave has
// hardware of its own: octave k runs at a quarter of octave k-1's rate on a
// quarter of its line-buffer bits, and a time-shared datapath would save
// only the adders (dut/dog/README.md, "Octaves").
//
// Every layer of every octave leaves as a stream: m_valid_o[k][i] with
// G[k][i] (m_gauss_o[k][i]) at (m_row_o[k][i], m_col_o[k][i]), in raster
// order; D[k][i-1] (m_dog_o[k][i-1]) comes with G[k][i].  Positions are in
// octave pixels, zero-extended to the widths of octave 0.
module dog_pyramid #(
  parameter int unsigned W = 2048,
  parameter int unsigned H = 1088,
  localparam int unsigned NOct = dog_pkg::NOct,
  localparam int unsigned NG = dog_pkg::NGauss,
  localparam int unsigned ND = dog_pkg::NDog,
  localparam int unsigned GW = dog_pkg::GW,
  localparam int unsigned DW = dog_pkg::DW,
  localparam int unsigned ColW = $clog2(W),
  localparam int unsigned RowW = $clog2(H)
) (
  input  logic                               clk_i,
  input  logic                               rst_ni,
  // Grey stream, raster order, at most one pixel per clock, no back-pressure
  input  logic                               s_valid_i,
  input  logic [7:0]                         s_data_i,
  input  logic                               s_sof_i,
  // Layer streams
  output logic [NOct-1:0][NG-1:0]            m_valid_o,
  output logic [NOct-1:0][NG-1:0][GW-1:0]    m_gauss_o,
  output logic [NOct-1:0][ND-1:0][DW-1:0]    m_dog_o,
  output logic [NOct-1:0][NG-1:0][RowW-1:0]  m_row_o,
  output logic [NOct-1:0][NG-1:0][ColW-1:0]  m_col_o,
  // A frame was abandoned: s_sof_i came before its last pixel
  output logic                               err_sof_o
);

  // G[k][0] of every octave, at the widths of octave 0.
  logic [NOct-1:0]           base_valid;
  logic [NOct-1:0][GW-1:0]   base_data;
  logic [NOct-1:0][RowW-1:0] base_row;
  logic [NOct-1:0][ColW-1:0] base_col;
  logic [7:0]                unused_init_centre;

  dog_blur #(
    .W    (W),
    .H    (H),
    .R    (dog_pkg::RInit),
    .InW  (8),
    .TapW (dog_pkg::TapW),
    .Taps (dog_pkg::KInit[dog_pkg::TapW*(dog_pkg::RInit+1)-1:0]),
    .Shift(dog_pkg::ShiftInit),
    .OutW (GW)
  ) u_init (
    .clk_i,
    .rst_ni,
    .s_valid_i,
    .s_data_i,
    .s_sof_i,
    .m_valid_o (base_valid[0]),
    .m_data_o  (base_data[0]),
    .m_centre_o(unused_init_centre),
    .m_row_o   (base_row[0]),
    .m_col_o   (base_col[0]),
    .err_sof_o
  );

  for (genvar k = 0; k < NOct; k++) begin : g_oct
    localparam int unsigned Wk = W >> k;
    localparam int unsigned Hk = H >> k;
    localparam int unsigned ColWk = $clog2(Wk);
    localparam int unsigned RowWk = $clog2(Hk);

    logic [NG-1:0][RowWk-1:0] row;
    logic [NG-1:0][ColWk-1:0] col;

    dog_octave #(
      .W(Wk),
      .H(Hk)
    ) u_octave (
      .clk_i,
      .rst_ni,
      .s_valid_i(base_valid[k]),
      .s_data_i (base_data[k]),
      .s_row_i  (base_row[k][RowWk-1:0]),
      .s_col_i  (base_col[k][ColWk-1:0]),
      .m_valid_o(m_valid_o[k]),
      .m_gauss_o(m_gauss_o[k]),
      .m_dog_o  (m_dog_o[k]),
      .m_row_o  (row),
      .m_col_o  (col)
    );

    for (genvar i = 0; i < NG; i++) begin : g_pos
      assign m_row_o[k][i] = RowW'(row[i]);
      assign m_col_o[k][i] = ColW'(col[i]);
    end

    if (k + 1 < NOct) begin : g_next
      logic [RowWk-2:0] next_row;
      logic [ColWk-2:0] next_col;

      dog_decimate #(
        .W    (Wk),
        .H    (Hk),
        .DataW(GW)
      ) u_decimate (
        .clk_i,
        .rst_ni,
        .s_valid_i(m_valid_o[k][3]),
        .s_data_i (m_gauss_o[k][3]),
        .s_row_i  (row[3]),
        .s_col_i  (col[3]),
        .m_valid_o(base_valid[k+1]),
        .m_data_o (base_data[k+1]),
        .m_row_o  (next_row),
        .m_col_o  (next_col)
      );
      assign base_row[k+1] = RowW'(next_row);
      assign base_col[k+1] = ColW'(next_col);
    end
  end

  logic unused_centre;
  assign unused_centre = ^unused_init_centre;

  if (W % 16 != 0 || W < 128 || W > 2048) begin : g_bad_w
    $fatal(1, "dog_pyramid: W %0d is not a multiple of 16 in 128..2048 (REQ-SYS-1)", W);
  end
  if (H % 16 != 0 || H < 64 || H > 2048) begin : g_bad_h
    $fatal(1, "dog_pyramid: H %0d is not a multiple of 16 in 64..2048 (REQ-SYS-1)", H);
  end

endmodule
