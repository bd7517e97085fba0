// One pass of a symmetric integer kernel over a window of 2R+1 values:
// sum_u K[u] * win[u], u = -R..R (REQ-DOG-4), exact, in three pipeline
// stages, without a multiplier.
//
// Stage 1 folds the symmetric taps (win[-u] + win[u], REQ-DOG-3 kernels are
// symmetric), which halves the products.  Stage 2 forms each product as the
// sum of the folded value shifted to the set bits of its constant tap, a
// shift-add that costs a few adders and no DSP (the taps have at most six set
// bits).  Stage 3 adds the R+1 products.  The result needs InW+10 bits: the
// taps sum to 1024 (2^TapW), so the sum is at most (2^InW - 1) * 1024.
module dog_mac #(
  parameter int unsigned R = 3,
  parameter int unsigned InW = 12,
  parameter int unsigned TapW = 10,
  parameter logic [TapW*(R+1)-1:0] Taps = '0,  // centre first, tap u at [TapW*u +: TapW]
  localparam int unsigned OutW = InW + TapW
) (
  input  logic                    clk_i,
  input  logic                    rst_ni,
  input  logic                    valid_i,
  input  logic [2*R:0][InW-1:0]   win_i,    // win_i[R+u]: the value at offset u
  output logic                    valid_o,
  output logic [OutW-1:0]         sum_o
);

  localparam int unsigned FoldW = InW + 1;
  localparam int unsigned ProdW = FoldW + TapW;

  // x * c for a constant c as a sum of shifted copies of x.
  function automatic logic [ProdW-1:0] shift_add(logic [FoldW-1:0] x, logic [TapW-1:0] c);
    logic [ProdW-1:0] acc;
    acc = '0;
    for (int b = 0; b < TapW; b++) begin
      if (c[b]) begin
        acc = acc + (ProdW'(x) << b);
      end
    end
    return acc;
  endfunction

  logic [2:0] valid_q;
  logic [R:0][FoldW-1:0] fold_q;
  logic [R:0][ProdW-1:0] prod_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      valid_q <= '0;
    end else begin
      valid_q <= {valid_q[1:0], valid_i};
    end
  end

  always_ff @(posedge clk_i) begin
    fold_q[0] <= FoldW'(win_i[R]);
    for (int u = 1; u <= R; u++) begin
      fold_q[u] <= FoldW'(win_i[R-u]) + FoldW'(win_i[R+u]);
    end
    for (int u = 0; u <= R; u++) begin
      prod_q[u] <= shift_add(fold_q[u], Taps[TapW*u+:TapW]);
    end
  end

  // Stage 3: the adder tree of the products (the bound above makes the
  // truncation to OutW exact).
  logic [ProdW+3:0] total;
  always_comb begin
    total = '0;
    for (int u = 0; u <= R; u++) begin
      total = total + (ProdW + 4)'(prod_q[u]);
    end
  end

  always_ff @(posedge clk_i) begin
    sum_o <= OutW'(total);
  end

  assign valid_o = valid_q[2];

  logic unused_total;
  assign unused_total = ^total[ProdW+3:OutW];

endmodule
