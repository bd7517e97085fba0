// Test wrapper of dut/dog/dv/test_dog_mac.py: dog_mac with every kernel of the
// pyramid at the input widths its passes use, side by side on one window, so
// one build and one simulation check them all (REQ-DOG-3, REQ-DOG-4).
//
// Case c takes kernel CaseK[c] (0: K_init, i: K_i) on InW = CaseW[c] bits:
// 8 and 12 are the vertical passes' inputs (grey, U8.4), 18 and 22 the
// horizontal passes' (vertical sums).  win_i holds 13 values of 22 bits,
// win_i[6+u] at offset u; case c sees offsets -R..R, each value's low InW
// bits.  sum_o[c] is the case's sum, zero-extended to 32 bits.
module dog_mac_tb #(
  localparam int unsigned NCase = 8,
  localparam int unsigned MaxR = dog_pkg::MaxR,
  localparam int unsigned MaxW = 22
) (
  input  logic                             clk_i,
  input  logic                             rst_ni,
  input  logic                             valid_i,
  input  logic [2*MaxR:0][MaxW-1:0]        win_i,
  output logic [NCase-1:0]                 valid_o,
  output logic [NCase-1:0][31:0]           sum_o
);

  localparam int unsigned TapW = dog_pkg::TapW;
  localparam int unsigned CaseK[NCase] = '{0, 0, 1, 2, 3, 4, 5, 5};
  localparam int unsigned CaseW[NCase] = '{8, 18, 12, 12, 12, 12, 12, 22};

  for (genvar c = 0; c < NCase; c++) begin : g_case
    localparam int unsigned K = CaseK[c];
    localparam int unsigned InW = CaseW[c];
    localparam int unsigned KL = (K == 0) ? 1 : K;  // an index of RLayer, KLayer in either branch
    localparam int unsigned R = (K == 0) ? dog_pkg::RInit : dog_pkg::RLayer[KL];
    localparam logic [TapW*(MaxR+1)-1:0] Half = (K == 0) ? dog_pkg::KInit : dog_pkg::KLayer[KL];

    logic [2*R:0][InW-1:0] win;
    logic [InW+TapW-1:0] sum;

    for (genvar j = 0; j <= 2 * R; j++) begin : g_tap
      assign win[j] = win_i[MaxR-R+j][InW-1:0];
    end

    dog_mac #(
      .R   (R),
      .InW (InW),
      .TapW(TapW),
      .Taps(Half[TapW*(R+1)-1:0])
    ) u_mac (
      .clk_i,
      .rst_ni,
      .valid_i,
      .win_i  (win),
      .valid_o(valid_o[c]),
      .sum_o  (sum)
    );
    assign sum_o[c] = 32'(sum);
  end

endmodule
