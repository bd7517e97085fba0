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

  // Stage k's result registers are rem_q[k+1], root_q[k+1]; stage 0 reads the
  // operand.  The arrays hold registers only (no wire element), so each of their
  // elements is a flop an upset can strike (fault_injection/sites.py).
  logic [EW-1:0]   rem_q  [1:OutW];
  logic [OutW-1:0] root_q [1:OutW];

  for (genvar k = 0; k < OutW; k++) begin : g_stage
    localparam int unsigned B = OutW - 1 - k;  // the root bit this stage decides
    logic [EW-1:0]   rem;
    logic [OutW-1:0] root;
    logic [EW-1:0]   trial;
    if (k == 0) begin : g_first
      assign rem  = EW'(n_i);
      assign root = '0;
    end else begin : g_next
      assign rem  = rem_q[k];
      assign root = root_q[k];
    end
    assign trial = (EW'(root) << (B + 1)) + (EW'(1) << (2 * B));
    // Datapath only: no reset, the engine tracks which stages are valid.
    always_ff @(posedge clk_i) begin
      if (rem >= trial) begin
        rem_q[k+1]  <= rem - trial;
        root_q[k+1] <= root | (OutW'(1) << B);
      end else begin
        rem_q[k+1]  <= rem;
        root_q[k+1] <= root;
      end
    end
  end

  assign root_o = root_q[OutW];

  initial begin
    if (InW % 2 != 0) $fatal(1, "sift_isqrt: InW must be even");
  end

endmodule
