// REQ-DOG-5: the next octave's base layer, G[k+1][0][y, x] = G[k][3][2y, 2x],
// the even rows and columns of a layer stream, with their halved position.
module dog_decimate #(
  parameter int unsigned W = 2048,  // of the input octave
  parameter int unsigned H = 1088,
  parameter int unsigned DataW = 12,
  localparam int unsigned ColW = $clog2(W),
  localparam int unsigned RowW = $clog2(H)
) (
  input  logic              clk_i,
  input  logic              rst_ni,
  input  logic              s_valid_i,
  input  logic [DataW-1:0]  s_data_i,
  input  logic [RowW-1:0]   s_row_i,
  input  logic [ColW-1:0]   s_col_i,
  output logic              m_valid_o,
  output logic [DataW-1:0]  m_data_o,
  output logic [RowW-2:0]   m_row_o,
  output logic [ColW-2:0]   m_col_o
);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      m_valid_o <= 1'b0;
    end else begin
      m_valid_o <= s_valid_i && !s_row_i[0] && !s_col_i[0];
    end
  end

  always_ff @(posedge clk_i) begin
    if (s_valid_i) begin
      m_data_o <= s_data_i;
      m_row_o  <= s_row_i[RowW-1:1];
      m_col_o  <= s_col_i[ColW-1:1];
    end
  end

endmodule
