// One octave of the pyramid (REQ-DOG-1..4): from its base layer G[k][0] the
// cascade of blurs K_1..K_5 gives G[k][1..5]; each blur's centre value is
// G[k][i-1] at the position of G[k][i], so D[k][i-1] = G[k][i] - G[k][i-1]
// (REQ-DOG-2) comes with G[k][i], without a line buffer of its own.
//
// Every layer leaves as a stream of its own: layer i's valid, value, row
// and column (registered), D[k][i-1] with G[k][i] (i >= 1).
module dog_octave #(
  parameter int unsigned W = 2048,  // of this octave
  parameter int unsigned H = 1088,
  localparam int unsigned NG = dog_pkg::NGauss,
  localparam int unsigned ND = dog_pkg::NDog,
  localparam int unsigned GW = dog_pkg::GW,
  localparam int unsigned DW = dog_pkg::DW,
  localparam int unsigned ColW = $clog2(W),
  localparam int unsigned RowW = $clog2(H)
) (
  input  logic                     clk_i,
  input  logic                     rst_ni,
  // G[k][0], raster order, at most one value per clock
  input  logic                     s_valid_i,
  input  logic [GW-1:0]            s_data_i,
  input  logic [RowW-1:0]          s_row_i,
  input  logic [ColW-1:0]          s_col_i,
  // G[k][i] and, for i >= 1, D[k][i-1] (index i-1 of m_dog_o)
  output logic [NG-1:0]            m_valid_o,
  output logic [NG-1:0][GW-1:0]    m_gauss_o,
  output logic [ND-1:0][DW-1:0]    m_dog_o,
  output logic [NG-1:0][RowW-1:0]  m_row_o,
  output logic [NG-1:0][ColW-1:0]  m_col_o
);

  logic [NG-1:0] valid;
  logic [NG-1:0][GW-1:0] data, centre;
  logic [NG-1:0][RowW-1:0] row;
  logic [NG-1:0][ColW-1:0] col;

  assign valid[0]  = s_valid_i;
  assign data[0]   = s_data_i;
  assign centre[0] = '0;
  assign row[0]    = s_row_i;
  assign col[0]    = s_col_i;

  for (genvar i = 1; i < NG; i++) begin : g_layer
    localparam int unsigned R = dog_pkg::RLayer[i];
    logic unused_err_sof;  // follows from an abandoned input frame

    dog_blur #(
      .W    (W),
      .H    (H),
      .R    (R),
      .InW  (GW),
      .TapW (dog_pkg::TapW),
      .Taps (dog_pkg::KLayer[i][dog_pkg::TapW*(R+1)-1:0]),
      .Shift(dog_pkg::ShiftLayer),
      .OutW (GW)
    ) u_blur (
      .clk_i,
      .rst_ni,
      .s_valid_i (valid[i-1]),
      .s_data_i  (data[i-1]),
      .s_sof_i   (row[i-1] == '0 && col[i-1] == '0),
      .m_valid_o (valid[i]),
      .m_data_o  (data[i]),
      .m_centre_o(centre[i]),
      .m_row_o   (row[i]),
      .m_col_o   (col[i]),
      .err_sof_o (unused_err_sof)
    );
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      m_valid_o <= '0;
    end else begin
      m_valid_o <= valid;
    end
  end

  always_ff @(posedge clk_i) begin
    for (int i = 0; i < NG; i++) begin
      if (valid[i]) begin
        m_gauss_o[i] <= data[i];
        m_row_o[i]   <= row[i];
        m_col_o[i]   <= col[i];
        if (i > 0) begin
          m_dog_o[i-1] <= DW'({1'b0, data[i]}) - DW'({1'b0, centre[i]});
        end
      end
    end
  end

  logic unused_centre;
  assign unused_centre = ^centre[0];

endmodule
