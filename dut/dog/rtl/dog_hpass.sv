// Horizontal pass of one blur and its final rounding (REQ-DOG-4): for a row
// of vertical sums V, S[x] = sum_u K[u] * V[clamp(x+u, 0, W-1)], then
// (S + 2^(Shift-1)) >> Shift.  dut/dog/README.md has the timing.
//
// The vertical sums enter a shift register of 2R+1 (one step per sum).  The
// output of column x needs the sums up to column x+R, so it is computed in
// the step of sum x+R.  The last R columns of a row need sums beyond W-1:
// they are computed in the R steps after the row's last sum, which are the
// next row's first R sums (they compute nothing of their own) or, while no
// sum of the next row has come, steps of their own that shift in nothing.
// Once the next row has started, the tail steps only with its sums: a step
// of its own there would split the new row in the register.  Either way
// the row's column W-1 is j+1 steps old in the j-th of them, so every
// tap's age is known from the step count alone: min(R-u, c) for column
// c-R of a sum c (column 0 replicated on the left), max(R-u, j+1) for the
// j-th tail column (column W-1 replicated on the right).
module dog_hpass #(
  parameter int unsigned W = 2048,
  parameter int unsigned H = 1088,
  parameter int unsigned R = 3,
  parameter int unsigned InW = 18,  // vertical sums
  parameter int unsigned CW = 8,    // centre values
  parameter int unsigned TapW = 10,
  parameter logic [TapW*(R+1)-1:0] Taps = '0,
  parameter int unsigned Shift = 16,
  parameter int unsigned OutW = 12,
  localparam int unsigned ColW = $clog2(W),
  localparam int unsigned RowW = $clog2(H)
) (
  input  logic            clk_i,
  input  logic            rst_ni,
  // Vertical sums, raster order, at most one per clock
  input  logic            s_valid_i,
  input  logic [InW-1:0]  s_sum_i,
  input  logic [CW-1:0]   s_centre_i,
  input  logic [RowW-1:0] s_row_i,
  input  logic [ColW-1:0] s_col_i,
  // Blurred values, raster order, at most one per clock
  output logic            m_valid_o,
  output logic [OutW-1:0] m_data_o,
  output logic [CW-1:0]   m_centre_o,
  output logic [RowW-1:0] m_row_o,
  output logic [ColW-1:0] m_col_o
);

  localparam int unsigned NTaps = 2 * R + 1;
  localparam int unsigned AgeW = $clog2(NTaps);
  localparam int unsigned CntW = $clog2(R + 1);
  localparam int unsigned SumW = InW + TapW;
  localparam logic [ColW-1:0] ColLast = ColW'(W - 1);

  // ---- Step: a sum, or a tail step of the previous row ---------------------

  logic                      tail_q;  // the previous row's last R columns are due
  logic                      solo_q;  // ... and the next row has not started: steps alone
  logic [CntW-1:0]           tcnt_q;  // tail steps done
  logic [RowW-1:0]           trow_q;
  logic [NTaps-1:0][InW-1:0] sr_q;    // sr_q[a]: the sum a steps old
  logic [R:0][CW-1:0]        csr_q;

  logic step, out_tail, out_real;
  logic [NTaps-1:0][AgeW-1:0] age;

  assign step     = s_valid_i || (tail_q && solo_q);
  assign out_tail = tail_q && step;
  assign out_real = !tail_q && s_valid_i && (32'(s_col_i) >= R);

  always_comb begin
    for (int k = 0; k < NTaps; k++) begin
      // k = u + R; R - u = 2R - k
      int a;
      a = 2 * int'(R) - k;
      if (out_tail && a < int'(tcnt_q) + 1) a = int'(tcnt_q) + 1;
      if (!out_tail && a > int'(s_col_i)) a = int'(s_col_i);
      age[k] = AgeW'(a);
    end
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      tail_q <= 1'b0;
      solo_q <= 1'b0;
      tcnt_q <= '0;
      trow_q <= '0;
    end else if (s_valid_i && s_col_i == ColLast) begin
      tail_q <= 1'b1;
      solo_q <= 1'b1;
      tcnt_q <= '0;
      trow_q <= s_row_i;
    end else if (tail_q && step) begin
      solo_q <= solo_q && !s_valid_i;
      tcnt_q <= tcnt_q + 1'b1;
      if (32'(tcnt_q) == R - 1) begin
        tail_q <= 1'b0;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (step) begin
      sr_q  <= {sr_q[NTaps-2:0], s_valid_i ? s_sum_i : InW'(0)};
      csr_q <= {csr_q[R-1:0], s_valid_i ? s_centre_i : CW'(0)};
    end
  end

  // Stage 1: the taps' ages and the output position, registered with the step.
  logic                       h1_valid_q;
  logic [NTaps-1:0][AgeW-1:0] h1_age_q;
  logic [RowW-1:0]            h1_row_q;
  logic [ColW-1:0]            h1_col_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      h1_valid_q <= 1'b0;
    end else begin
      h1_valid_q <= out_tail || out_real;
    end
  end

  always_ff @(posedge clk_i) begin
    if (out_tail || out_real) begin
      h1_age_q <= age;
      h1_row_q <= out_tail ? trow_q : s_row_i;
      h1_col_q <= out_tail ? ColW'(W - R + 32'(tcnt_q)) : ColW'(32'(s_col_i) - R);
    end
  end

  // Stage 2: the window (sr_q holds the state after the step).
  logic                      h2_valid_q;
  logic [NTaps-1:0][InW-1:0] h2_win_q;
  logic [CW-1:0]             h2_centre_q;
  logic [RowW-1:0]           h2_row_q;
  logic [ColW-1:0]           h2_col_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      h2_valid_q <= 1'b0;
    end else begin
      h2_valid_q <= h1_valid_q;
    end
  end

  always_ff @(posedge clk_i) begin
    if (h1_valid_q) begin
      for (int k = 0; k < NTaps; k++) begin
        h2_win_q[k] <= sr_q[h1_age_q[k]];
      end
      // The centre tap is R steps old in every output step.
      h2_centre_q <= csr_q[R];
      h2_row_q    <= h1_row_q;
      h2_col_q    <= h1_col_q;
    end
  end

  // Stages 3 to 5: the kernel; stage 6: the rounding.
  localparam int unsigned MacLat = 3;
  logic                        mac_valid;
  logic [SumW-1:0]             mac_sum;
  logic [MacLat-1:0][CW-1:0]   d_centre_q;
  logic [MacLat-1:0][RowW-1:0] d_row_q;
  logic [MacLat-1:0][ColW-1:0] d_col_q;

  dog_mac #(
    .R   (R),
    .InW (InW),
    .TapW(TapW),
    .Taps(Taps)
  ) u_mac (
    .clk_i,
    .rst_ni,
    .valid_i(h2_valid_q),
    .win_i  (h2_win_q),
    .valid_o(mac_valid),
    .sum_o  (mac_sum)
  );

  always_ff @(posedge clk_i) begin
    d_centre_q <= {d_centre_q[MacLat-2:0], h2_centre_q};
    d_row_q    <= {d_row_q[MacLat-2:0], h2_row_q};
    d_col_q    <= {d_col_q[MacLat-2:0], h2_col_q};
  end

  logic [SumW:0] rounded;
  assign rounded = (SumW + 1)'(mac_sum) + (SumW + 1)'(1 << (Shift - 1));

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      m_valid_o <= 1'b0;
    end else begin
      m_valid_o <= mac_valid;
    end
  end

  always_ff @(posedge clk_i) begin
    if (mac_valid) begin
      m_data_o   <= OutW'(rounded >> Shift);
      m_centre_o <= d_centre_q[MacLat-1];
      m_row_o    <= d_row_q[MacLat-1];
      m_col_o    <= d_col_q[MacLat-1];
    end
  end

  if (R < 1 || W < 2 * R + 1) begin : g_bad_shape
    $fatal(1, "dog_hpass: R %0d needs W >= 2R+1 (W %0d)", R, W);
  end
  if (SumW + 1 - Shift < OutW) begin : g_bad_shift
    $fatal(1, "dog_hpass: %0d-bit sums >> %0d do not fill %0d bits", SumW, Shift, OutW);
  end

endmodule
