// SECDED decoder of the Hsiao (K + R, K) code of prim_secded_pkg
// (REQ-HARD-3).  Purely combinational.
//
//   single_o  one bit of code_i was wrong: data_o and code_o are corrected
//   double_o  two (or more) bits were wrong: detected, not corrected; data_o
//             and code_o are code_i unchanged
// code_o is the corrected codeword (for write-back); with a single error in
// a check bit, data_o = data bits of code_i and only code_o differs.
module prim_secded_dec
  import prim_secded_pkg::*;
#(
  parameter int unsigned K = 72,
  parameter int unsigned R = 8
) (
  input  logic [K+R-1:0] code_i,
  output logic [K-1:0]   data_o,
  output logic [K+R-1:0] code_o,
  output logic           single_o,
  output logic           double_o
);

  localparam col_table_t Cols = col_table(K, R);

  if (K > max_data(R) || K > 256 || R > 16) begin : g_too_wide
    $error("prim_secded_dec: %0d data bits need more than %0d check bits", K, R);
  end

  logic [R-1:0] syn;
  for (genvar b = 0; b < R; b++) begin : g_syn
    logic [K-1:0] mask;
    for (genvar i = 0; i < K; i++) begin : g_bit
      assign mask[i] = Cols[i][b];
    end
    assign syn[b] = ^(code_i[K-1:0] & mask) ^ code_i[K+b];
  end

  // Which codeword bit the syndrome names (at most one: columns differ).
  logic [K+R-1:0] flip;
  for (genvar i = 0; i < K; i++) begin : g_flip_data
    assign flip[i] = (syn == Cols[i][R-1:0]);
  end
  for (genvar b = 0; b < R; b++) begin : g_flip_chk
    assign flip[K+b] = (syn == R'(1 << b));
  end

  assign single_o = |flip;
  assign double_o = (syn != '0) & ~single_o;
  assign code_o   = code_i ^ flip;
  assign data_o   = code_o[K-1:0];

endmodule
