// SECDED encoder of the Hsiao (K + R, K) code of prim_secded_pkg
// (REQ-HARD-3): code_o = {check, data_i}, check[b] the parity of the data
// bits whose column has bit b set.  Purely combinational.
module prim_secded_enc
  import prim_secded_pkg::*;
#(
  parameter int unsigned K = 72,
  parameter int unsigned R = 8
) (
  input  logic [K-1:0]   data_i,
  output logic [K+R-1:0] code_o
);

  localparam col_table_t Cols = col_table(K, R);

  if (K > max_data(R) || K > 256 || R > 16) begin : g_too_wide
    $error("prim_secded_enc: %0d data bits need more than %0d check bits", K, R);
  end

  for (genvar b = 0; b < R; b++) begin : g_chk
    logic [K-1:0] mask;
    for (genvar i = 0; i < K; i++) begin : g_bit
      assign mask[i] = Cols[i][b];
    end
    assign code_o[K+b] = ^(data_i & mask);
  end

  assign code_o[K-1:0] = data_i;

endmodule
