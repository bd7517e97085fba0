// The SPEC's rounded quotient (REQ-KP-5, REQ-ORI-4):
// q = sign(a) * sign(b) * floor((2|a| + |b|) / (2|b|)), halves away from
// zero, saturated to QW signed bits.  One sift_div on the magnitudes; the
// timing is sift_div's (QW - 1 clocks of quotient bits plus one).
module sift_div_round #(
  parameter int unsigned AW = 24,
  parameter int unsigned BW = 24,
  parameter int unsigned QW = 8,
  localparam int unsigned NumW = ((AW > BW) ? AW : BW) + 1,
  localparam int unsigned DenW = BW + 1
) (
  input  logic                 clk_i,
  input  logic                 rst_ni,
  input  logic                 start_i,  // ignored while busy_o
  input  logic signed [AW-1:0] a_i,
  input  logic signed [BW-1:0] b_i,      // non-zero
  output logic                 busy_o,
  output logic                 done_o,   // one-cycle pulse
  output logic signed [QW-1:0] q_o       // held until the next start
);

  // Magnitudes one bit wider than the operands: |-2^(AW-1)| needs AW bits
  // unsigned, and 2|a| one more.
  logic [AW-1:0] mag_a;
  logic [BW-1:0] mag_b;
  assign mag_a = a_i[AW-1] ? AW'(-a_i) : AW'(a_i);
  assign mag_b = b_i[BW-1] ? BW'(-b_i) : BW'(b_i);

  logic [NumW-1:0] num;
  logic [DenW-1:0] den;
  assign num = (NumW'(mag_a) << 1) + NumW'(mag_b);
  assign den = DenW'(mag_b) << 1;

  logic neg_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      neg_q <= 1'b0;
    end else if (start_i && !busy_o) begin
      neg_q <= a_i[AW-1] ^ b_i[BW-1];
    end
  end

  logic [QW-2:0] mag_q;
  sift_div #(
    .NumW(NumW),
    .DenW(DenW),
    .QW  (QW - 1)
  ) u_div (
    .clk_i,
    .rst_ni,
    .start_i,
    .num_i (num),
    .den_i (den),
    .busy_o,
    .done_o,
    .quot_o(mag_q)
  );

  // a = 0 gives magnitude 0, so its sign never shows.
  assign q_o = neg_q ? -QW'(mag_q) : QW'(mag_q);

endmodule
