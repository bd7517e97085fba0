// L1 distance of two descriptors, REQ-MATCH-4: sum_j |a_j - b_j| over
// DescN = 136 values of DescW = 13 bits (exact, at most 136 * 8191 < 2^21).
//
// Pipelined binary adder tree padded to 256 leaves (the zero leaves and the
// adders they feed are constants and vanish in synthesis).  Tree level e = 0
// is the absolute difference, levels 1..8 the adders; level e holds
// 256 >> e sums of DescW + e bits, so no sum can overflow.  A register
// follows every StageLevels levels and always the root:
//
//   Latency = ceil(9 / StageLevels) cycles from valid_i to valid_o
//   (StageLevels 1: 9, 2: 5, 3: 3 (default), 9: 1).
//
// valid_i and side_i travel with the operands so that a caller can tag each
// distance (slot, coordinates) without knowing the latency.  Only the valid
// and side pipelines are reset; the adder-tree registers need none.
//
// Tmr = 1 (REQ-HARD-1): the valid and side pipelines are prim_tmr_reg
// (triplicated, voted); the adder-tree sums are datapath and stay single
// (REQ-HARD-2).
module match_l1_dist import match_pkg::*; #(
  parameter int unsigned StageLevels = 3,
  parameter int unsigned SideW = 1,
  parameter bit          Tmr = 1'b0,
  localparam int unsigned Levels = 8,  // log2 of the padded leaf count
  localparam int unsigned Leaves = 1 << Levels,
  localparam int unsigned DescBits = DescN * DescW
) (
  input  logic                clk_i,
  input  logic                rst_ni,
  input  logic                valid_i,
  input  logic [DescBits-1:0] a_i,
  input  logic [DescBits-1:0] b_i,
  input  logic [SideW-1:0]    side_i,
  output logic                valid_o,
  output logic [DistW-1:0]    dist_o,
  output logic [SideW-1:0]    side_o,
  output logic                tmr_err_o
);

  function automatic bit is_reg(int unsigned e);
    return ((e + 1) % StageLevels == 0) || (e == Levels);
  endfunction

  function automatic int unsigned latency();
    int unsigned n = 0;
    for (int unsigned e = 0; e <= Levels; e++) begin
      if (is_reg(e)) n++;
    end
    return n;
  endfunction

  localparam int unsigned Latency = latency();

  for (genvar e = 0; e <= Levels; e++) begin : g_lvl
    localparam int unsigned N = Leaves >> e;
    localparam int unsigned W = DescW + e;
    logic [W-1:0] sum_d [N];  // this level's combinational result
    logic [W-1:0] sum   [N];  // what the next level reads (registered or not)

    for (genvar k = 0; k < N; k++) begin : g_node
      if (e == 0) begin : g_leaf
        if (k < DescN) begin : g_abs
          logic [DescW-1:0] a, b;
          assign a = a_i[k*DescW +: DescW];
          assign b = b_i[k*DescW +: DescW];
          assign sum_d[k] = (a > b) ? a - b : b - a;
        end else begin : g_pad
          assign sum_d[k] = '0;
        end
      end else begin : g_add
        assign sum_d[k] = W'(g_lvl[e-1].sum[2*k]) + W'(g_lvl[e-1].sum[2*k+1]);
      end
    end

    if (is_reg(e)) begin : g_reg
      always_ff @(posedge clk_i) begin
        sum <= sum_d;
      end
    end else begin : g_comb
      assign sum = sum_d;
    end
  end

  assign dist_o = g_lvl[Levels].sum[0];

  logic [Latency-1:0] valid_q, valid_d;
  logic [Latency-1:0][SideW-1:0] side_q, side_d;

  always_comb begin
    valid_d[0] = valid_i;
    side_d[0]  = side_i;
    for (int unsigned i = 1; i < Latency; i++) begin
      valid_d[i] = valid_q[i-1];
      side_d[i]  = side_q[i-1];
    end
  end

  // The valid and side pipelines: one register, TMR'd at Tmr = 1.
  typedef struct packed {
    logic [Latency-1:0][SideW-1:0] side;
    logic [Latency-1:0]            valid;
  } ctrl_t;

  ctrl_t ctrl_d, ctrl_q;
  logic ctrl_mm;

  assign ctrl_d.side  = side_d;
  assign ctrl_d.valid = valid_d;

  prim_tmr_reg #(
    .Width($bits(ctrl_t)),
    .Tmr  (Tmr)
  ) u_ctrl_reg (
    .clk_i,
    .rst_ni,
    .d_i       (ctrl_d),
    .q_o       (ctrl_q),
    .mismatch_o(ctrl_mm)
  );

  assign side_q  = ctrl_q.side;
  assign valid_q = ctrl_q.valid;

  assign tmr_err_o = ctrl_mm;

  assign valid_o = valid_q[Latency-1];
  assign side_o  = side_q[Latency-1];

  // ---- Checks ---------------------------------------------------------------

  if (StageLevels < 1 || SideW < 1) begin : g_bad_param
    $fatal(1, "match_l1_dist: StageLevels %0d, SideW %0d (at least 1)", StageLevels, SideW);
  end
  if (DescN > Leaves) begin : g_bad_leaves
    $fatal(1, "match_l1_dist: %0d descriptor elements exceed %0d leaves", DescN, Leaves);
  end

endmodule
