// Constants of the keypoint detector, dut/SPEC.md REQ-KP-1..5.
//
// The same numbers are siftqual/model/constants.py's MARGIN, EDGE_R and the
// radii of K_1..K_5 (REQ-DOG-3); dut/sift/dv/test_sift_detect.py checks the
// two against each other.
package sift_kp_pkg;

  localparam int unsigned DW = 13;  // signed DoG values (REQ-DOG-2)

  // REQ-KP-1: the margin of detection layers 1, 2, 3.
  localparam int unsigned Margin1 = 12;
  localparam int unsigned Margin2 = 15;
  localparam int unsigned Margin3 = 18;

  // REQ-KP-4: the principal-curvature ratio r of the edge test.
  localparam int unsigned EdgeR = 10;
  localparam int unsigned EdgeLhs = 16 * EdgeR;  // 160: tr^2 * r, times 16
  localparam int unsigned EdgeRhs = (EdgeR + 1) * (EdgeR + 1);  // 121: (r+1)^2

  // Rows D[k][j] runs ahead of D[k][4] in the pyramid (REQ-DOG-6: a blur of
  // radius r delays by r rows): the radii of K_{j+2}..K_5.
  localparam int unsigned Lead0 = 3 + 4 + 5 + 6;
  localparam int unsigned Lead1 = 4 + 5 + 6;
  localparam int unsigned Lead2 = 5 + 6;
  localparam int unsigned Lead3 = 6;

  // Widths of the edge test and the refinement (|D| <= 4080, REQ-DOG-2):
  // a = D[n] - v and a - b, a + b (same sign) fit 15 bits; Dxx, Dyy, Dxy4
  // (four terms) 16; tr 17; 16 Dxx Dyy - Dxy4^2 and 121 det16 42.
  localparam int unsigned DiffW = 15;
  localparam int unsigned DerW = 16;
  localparam int unsigned EdgeW = 42;
  // The per-axis correction is at most 2^(k-1) <= 4 (REQ-KP-5): 4 signed bits.
  localparam int unsigned CorrW = 4;

  // Line-buffer rows of D[k][j] (dog_ring): rows r-1..r+1 for the
  // detection of row r while D[k][4] row r+1 arrives, the Lead rows in
  // between, and one row of slack for the column skew of the cascade.
  function automatic int unsigned ring_rows(int unsigned j);
    case (j)
      0: return Lead0 + 4;
      1: return Lead1 + 4;
      2: return Lead2 + 4;
      3: return Lead3 + 4;
      default: return 3;
    endcase
  endfunction

  function automatic int unsigned margin(int unsigned i);
    case (i)
      1: return Margin1;
      2: return Margin2;
      default: return Margin3;
    endcase
  endfunction

endpackage
