// Pipelined integer square root, root_o = floor(sqrt(n_i)) exactly
// (REQ-ORI-1: the gradient magnitude m = isqrt(gx^2 + gy^2)).
//
// One root bit a stage, most significant first: with the root so far r and
// the remainder e = n - r^2, setting bit b gives (r + 2^b)^2 - r^2 =
// (r << (b + 1)) + 2^(2b), so a stage is a compare and a subtraction of a
// shifted value, no multiplier.  A new operand every clock; root_o is the
// root of the n_i of OutW clocks earlier.
module sift_isqrt #(
  parameter int unsigned InW = 26,  // even
  localparam int unsigned OutW = InW / 2
) (
  input  logic            clk_i,
  input  logic [InW-1:0]  n_i,
  output logic [OutW-1:0] root_o
);

  // The remainder stays below 2r + 1 <= 2^(OutW+1); one bit over InW covers
  // every trial value.
  localparam int unsigned EW = InW + 1;

  logic [EW-1:0]   rem_q  [OutW+1];
  logic [OutW-1:0] root_q [OutW+1];

  assign rem_q[0]  = EW'(n_i);
  assign root_q[0] = '0;

  for (genvar k = 0; k < OutW; k++) begin : g_stage
    localparam int unsigned B = OutW - 1 - k;  // the root bit this stage decides
    logic [EW-1:0] trial;
    assign trial = (EW'(root_q[k]) << (B + 1)) + (EW'(1) << (2 * B));
    // Datapath only: no reset, the engine tracks which stages are valid.
    always_ff @(posedge clk_i) begin
      if (rem_q[k] >= trial) begin
        rem_q[k+1]  <= rem_q[k] - trial;
        root_q[k+1] <= root_q[k] | (OutW'(1) << B);
      end else begin
        rem_q[k+1]  <= rem_q[k];
        root_q[k+1] <= root_q[k];
      end
    end
  end

  assign root_o = root_q[OutW];

  initial begin
    if (InW % 2 != 0) $fatal(1, "sift_isqrt: InW must be even");
  end

endmodule
