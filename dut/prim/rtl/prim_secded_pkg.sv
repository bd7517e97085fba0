// Hsiao SECDED codes by construction (dut/SPEC.md REQ-HARD-3), shared by
// prim_secded_enc and prim_secded_dec and mirrored bit for bit by the model
// siftqual/model/secded.py.
//
// A (K + R, K) code: codeword = {check[R-1:0], data[K-1:0]}.  The parity
// check matrix H has one R-bit column per codeword bit; the R check-bit
// columns are the unit vectors, and data bit i gets the i-th odd-weight
// column of weight >= 3, counting weight 3 first, then 5, 7, ..., each
// weight in increasing numeric order (Hsiao's minimum odd-weight-column
// code).  All columns are distinct and odd, so
//   syndrome 0                         no error
//   syndrome = a column                single error in that bit (corrected)
//   any other syndrome (even weight,   two or more errors (detected,
//   or an odd one that is no column)   not corrected)
// (72, 64) and (80, 72) both need R = 8: C(8,3) = 56 weight-3 columns,
// then 8 and 16 of the 56 weight-5 ones.
//
// Constant functions rather than a generated table: the construction is
// four lines, works for any (K, R) an instance asks for, and the model
// repeats it, so there is no generator output to keep in step.
package prim_secded_pkg;

  function automatic int unsigned popcount(int unsigned v, int unsigned bits);
    int unsigned n = 0;
    for (int unsigned b = 0; b < bits; b++) begin
      n += (v >> b) & 1;
    end
    return n;
  endfunction

  // The columns of the k data bits of a (k + r, k) code (k <= 256, r <= 16):
  // entry i is data bit i's column.  One table per instance, computed in one
  // pass (a function per bit made elaboration of 25 lanes slow).
  typedef logic [255:0][15:0] col_table_t;

  function automatic col_table_t col_table(int unsigned k, int unsigned r);
    col_table_t t = '0;
    int unsigned i = 0;
    for (int unsigned w = 3; w <= r; w += 2) begin
      for (int unsigned v = 0; v < (1 << r); v++) begin
        if (popcount(v, r) == w && i < k) begin
          t[i] = 16'(v);
          i++;
        end
      end
    end
    return t;
  endfunction

  // Data bits a code with r check bits can carry: sum of C(r, w), w odd >= 3.
  function automatic int unsigned max_data(int unsigned r);
    int unsigned k = 0;
    for (int unsigned v = 0; v < (1 << r); v++) begin
      if (popcount(v, r) >= 3 && popcount(v, r) % 2 == 1) k++;
    end
    return k;
  endfunction

endpackage
