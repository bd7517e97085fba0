// atan2q(y, x) of REQ-ORI-2, pipelined: the angle of (x, y) in 1/256 turn.
//
// t = (mn << 16) // mx is never formed: t >= T[n] holds exactly when
// (mn << 16) >= T[n] * mx (T[n] is an integer), so the 32 threshold compares
// are constant multiplications and compares, and j is the count of the ones
// (the thresholds increase, so the compares are a thermometer code).
// Stage 1: magnitudes and octant; stage 2: the 32 compares; stage 3: j, the
// octant fold and the quadrant.  A new operand every clock, theta_o three
// clocks later (sift_pkg::AtanLat).
module sift_atan2q #(
  parameter int unsigned W = 13  // signed operand bits
) (
  input  logic                clk_i,
  input  logic signed [W-1:0] y_i,
  input  logic signed [W-1:0] x_i,
  output logic [7:0]          theta_o
);

  import sift_pkg::*;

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

  // Stage 2.
  localparam int unsigned PW = W + 16;
  logic [31:0] ge;
  for (genvar n = 0; n < 32; n++) begin : g_cmp
    assign ge[n] = (PW'(mn_q) << 16) >= PW'(AtanT[n]) * PW'(mx_q);
  end

  logic [31:0] ge_q;
  logic swap2_q, xneg2_q, yneg2_q, zero2_q;
  always_ff @(posedge clk_i) begin
    ge_q    <= ge;
    swap2_q <= swap_q;
    xneg2_q <= xneg_q;
    yneg2_q <= yneg_q;
    zero2_q <= zero_q;
  end

  // Stage 3.
  logic [7:0] j, q, theta;
  always_comb begin
    j = '0;
    for (int n = 0; n < 32; n++) j = j + 8'(ge_q[n]);
    q = swap2_q ? 8'd64 - j : j;
    unique case ({
      xneg2_q, yneg2_q
    })
      2'b00:   theta = q;
      2'b10:   theta = 8'd128 - q;
      2'b11:   theta = 8'd128 + q;
      default: theta = 8'd0 - q;  // x >= 0, y < 0: 256 - q
    endcase
  end

  always_ff @(posedge clk_i) begin
    theta_o <= zero2_q ? 8'd0 : theta;
  end

endmodule
