// Constants of the keypoint core: the credit rule (dut/sift/README.md, "The
// credit rule") and the record fields (dut/SPEC.md REQ-REC-1, REQ-KP-6).
//
// The costs are siftqual/model/engine_budget.py's keypoint_cost and the
// other numbers siftqual/model/constants.py's; dut/sift/dv/test_sift_core.py
// checks the two against each other.
package sift_core_pkg;

  // REQ-KP-6: the emission line E = (r + EmitLag) << k.
  localparam int unsigned EmitLag = 80;
  localparam int unsigned KeyW = 12;  // E < 2^12 for H <= 2048

  // c(i, t): an engine's cycles for a keypoint of layer i, step t, at most:
  // its orientation disc, two descriptor discs and 512 (ENGINE_FIXED_CYCLES).
  localparam int unsigned CostW = 12;
  function automatic logic [CostW-1:0] cost(input logic [1:0] layer, input logic [1:0] step1);
    // step1 = t + 1
    unique case ({
      layer, step1
    })
      {2'd1, 2'd0}: return CostW'(1215);
      {2'd1, 2'd1}: return CostW'(1399);
      {2'd1, 2'd2}: return CostW'(1583);
      {2'd2, 2'd0}: return CostW'(1711);
      {2'd2, 2'd1}: return CostW'(1947);
      {2'd2, 2'd2}: return CostW'(2179);
      {2'd3, 2'd0}: return CostW'(2459);
      {2'd3, 2'd1}: return CostW'(2719);
      default:      return CostW'(3023);
    endcase
  endfunction

  // R_k = NE_k * (W << k) * CopyShareQ3 / 8 and B_k = DepthRows * R_k.
  localparam int unsigned CopyShareQ3 = 7;
  localparam int unsigned DepthRows = 4;
  localparam int unsigned CreditW = 24;

  // REQ-RX-14: the frame flag the core raises when it dropped keypoints.
  localparam int unsigned KpOverflowBit = 5;

  // Patch rows and columns on each side of a keypoint (R = 17 plus the gradient).
  localparam int unsigned Half = 18;
  localparam int unsigned Patch = 2 * Half + 1;

  // Keypoint stream kinds (REQ-KPS-1, dut/match/README.md).
  localparam logic [1:0] KindKp = 2'd0;
  localparam logic [1:0] KindSof = 2'd1;
  localparam logic [1:0] KindEof = 2'd2;

endpackage
