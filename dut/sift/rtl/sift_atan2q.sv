// atan2q(y, x) of REQ-ORI-2, pipelined: the angle of (x, y) in 1/256 turn.
//
// t = (mn << 16) // mx is formed exactly by a pipelined restoring division
// (mn <= mx, so t has 17 bits), and j, the count of the thresholds T[n] <= t,
// by 32 compares with constants (the thresholds increase, so the compares are
// a thermometer code).  Dividing costs 17 compare-subtracts of W + 1 bits;
// the compares it replaces, (mn << 16) >= T[n] * mx, were 32 constant
// multiplications of W x 16 bits, a DSP each on the Kintex-7 and hundreds of
// LUTs each on NG-Ultra (Yosys infers no NX_DSP there).
// Stage 1: magnitudes and octant; stages 2 .. 1 + DivStages: two quotient
// bits a stage; then the 32 compares; then j, the octant fold and the
// quadrant.  A new operand every clock, theta_o AtanLat clocks later
// (sift_pkg::AtanLat = 3 + DivStages).
module sift_atan2q #(
  parameter int unsigned W = 13  // signed operand bits
) (
  input  logic                clk_i,
  input  logic signed [W-1:0] y_i,
  input  logic signed [W-1:0] x_i,
  output logic [7:0]          theta_o
);

  import sift_pkg::*;

  localparam int unsigned QBits = 17;  // t <= 2^16
  localparam int unsigned DivStages = (QBits + 1) / 2;
  localparam int unsigned RW = W + 1;  // the partial remainder, < 2 mx

  // Stage 1.
  logic [W-1:0] ax, ay;
  assign ax = x_i[W-1] ? W'(-x_i) : W'(x_i);
  assign ay = y_i[W-1] ? W'(-y_i) : W'(y_i);

  logic [W-1:0] mx_q, mn_q;
  logic swap_q, xneg_q, yneg_q, zero_q;
  always_ff @(posedge clk_i) begin
    swap_q <= ay > ax;
    mx_q   <= (ay > ax) ? ay : ax;
    mn_q   <= (ay > ax) ? ax : ay;
    xneg_q <= x_i[W-1];
    yneg_q <= y_i[W-1];
    zero_q <= (x_i == '0) && (y_i == '0);
  end

  // The division, quotient bit 16 first.  Bit 16 compares mn itself with mx
  // (the numerator's bits above it are mn's, which give quotient 0); each
  // later bit shifts a 0 into the remainder.  The divisor and the octant
  // travel alongside.  Only registers in the stage arrays (stage 1 reads the
  // magnitudes), so every element is a fault site of its own.
  logic [RW-1:0]    rem_q [1:DivStages-1];  // the last stage's are not kept
  logic [W-1:0]     den_q [1:DivStages-1];
  logic [QBits-1:0] quo_q [1:DivStages];
  logic [3:0]       oct_q [1:DivStages];  // {swap, xneg, yneg, zero}

  for (genvar s = 0; s < DivStages; s++) begin : g_div
    logic [RW-1:0] r_in, r;
    logic [QBits-1:0] q_in, q;
    logic [W-1:0] d;
    logic [3:0] oct_in;
    if (s == 0) begin : g_first
      assign r_in   = RW'(mn_q);
      assign q_in   = '0;
      assign d      = mx_q;
      assign oct_in = {swap_q, xneg_q, yneg_q, zero_q};
    end else begin : g_next
      assign r_in   = rem_q[s];
      assign q_in   = quo_q[s];
      assign d      = den_q[s];
      assign oct_in = oct_q[s];
    end
    always_comb begin
      r = r_in;
      q = q_in;
      for (int k = 2 * s; k < 2 * s + 2 && k < int'(QBits); k++) begin
        if (k != 0) r = r << 1;
        q[QBits-1-k] = r >= RW'(d);
        if (q[QBits-1-k]) r = r - RW'(d);
      end
    end
    if (s + 1 < DivStages) begin : g_rem
      always_ff @(posedge clk_i) begin
        rem_q[s+1] <= r;
        den_q[s+1] <= d;
      end
    end
    always_ff @(posedge clk_i) begin
      quo_q[s+1] <= q;
      oct_q[s+1] <= oct_in;
    end
  end

  // The 32 compares.
  logic [QBits-1:0] t;
  assign t = quo_q[DivStages];
  logic [31:0] ge_q;
  logic [3:0]  oct2_q;
  always_ff @(posedge clk_i) begin
    for (int n = 0; n < 32; n++) ge_q[n] <= t >= QBits'(AtanT[n]);
    oct2_q <= oct_q[DivStages];
  end

  // j, the fold, the quadrant.
  logic swap2, xneg2, yneg2, zero2;
  assign {swap2, xneg2, yneg2, zero2} = oct2_q;
  logic [7:0] j, q, theta;
  always_comb begin
    j = '0;
    for (int n = 0; n < 32; n++) j = j + 8'(ge_q[n]);
    q = swap2 ? 8'd64 - j : j;
    unique case ({
      xneg2, yneg2
    })
      2'b00:   theta = q;
      2'b10:   theta = 8'd128 - q;
      2'b11:   theta = 8'd128 + q;
      default: theta = 8'd0 - q;  // x >= 0, y < 0: 256 - q
    endcase
  end

  always_ff @(posedge clk_i) begin
    theta_o <= zero2 ? 8'd0 : theta;
  end

  initial begin
    if (AtanLat != 3 + DivStages) $fatal(1, "sift_atan2q: sift_pkg::AtanLat is 3 + DivStages");
  end

endmodule
