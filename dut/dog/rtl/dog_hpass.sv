// Horizontal pass of one blur and its final rounding (REQ-DOG-4): for a row
// of vertical sums V, S[x] = sum_u K[u] * V[clamp(x+u, 0, W-1)], then
// (S + 2^(Shift-1)) >> Shift.  dut/dog/README.md has the timing.
//
// The vertical sums enter a shift register of 2R+1, one step per sum.  The
// output of column x needs the sums up to column x+R, so it is computed in
// the step of sum x+R: tap u is min(R-u, c) steps old for column c-R of a
// sum c (column 0 replicated on the left).  The last R columns of a row
// need sums beyond W-1, which do not come: with the row's last sum the
// register is copied into a tail register, which then steps by itself, one
// column per clock, in the R cycles that follow; in the j-th of them
// column W-1 is j+1 steps old, so tap u is max(R-u, j+1) steps old (column
// W-1 replicated on the right).  The next row's sums keep stepping the main
// register meanwhile, and its first output, column 0 in the step of sum R,
// comes R+1 sums after the row's last at the earliest, when the tail is
// done: one output per clock at most, and a row's last values never wait
// for the next row.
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

  // ---- A sum steps the register; a row's tail steps its own copy ----------

  logic                      tail_q;  // the previous row's last R columns are due
  logic [CntW-1:0]           tcnt_q;  // tail columns done
  logic [RowW-1:0]           trow_q;
  logic [NTaps-1:0][InW-1:0] sr_q;    // sr_q[a]: the sum a steps old
  logic [R:0][CW-1:0]        csr_q;   // the centre values beside them
  logic [NTaps-1:0][InW-1:0] tsr_q;   // the tail's copies
  logic [R:0][CW-1:0]        tcsr_q;

  logic out_tail, out_real, row_end;
  logic [NTaps-1:0][InW-1:0] sr_next;
  logic [R:0][CW-1:0]        csr_next;
  logic [NTaps-1:0][AgeW-1:0] age;

  assign out_tail = tail_q;
  assign out_real = s_valid_i && (32'(s_col_i) >= R);
  assign row_end  = s_valid_i && s_col_i == ColLast;
  assign sr_next  = {sr_q[NTaps-2:0], s_sum_i};
  assign csr_next = {csr_q[R-1:0], s_centre_i};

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
      tcnt_q <= '0;
      trow_q <= '0;
    end else if (row_end) begin
      tail_q <= 1'b1;
      tcnt_q <= '0;
      trow_q <= s_row_i;
    end else if (tail_q) begin
      tcnt_q <= tcnt_q + 1'b1;
      if (32'(tcnt_q) == R - 1) begin
        tail_q <= 1'b0;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (s_valid_i) begin
      sr_q  <= sr_next;
      csr_q <= csr_next;
    end
    if (row_end) begin
      tsr_q  <= sr_next;
      tcsr_q <= csr_next;
    end else if (tail_q) begin
      tsr_q  <= {tsr_q[NTaps-2:0], InW'(0)};
      tcsr_q <= {tcsr_q[R-1:0], CW'(0)};
    end
  end

  // Stage 1: the taps' ages and the output position, registered with the step.
  logic h1_valid_q, h1_tail_q;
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
      h1_tail_q <= out_tail;
      h1_age_q <= age;
      h1_row_q <= out_tail ? trow_q : s_row_i;
      h1_col_q <= out_tail ? ColW'(W - R + 32'(tcnt_q)) : ColW'(32'(s_col_i) - R);
    end
  end

  // Stage 2: the window (the registers hold the state after the step).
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
        h2_win_q[k] <= h1_tail_q ? tsr_q[h1_age_q[k]] : sr_q[h1_age_q[k]];
      end
      // The centre tap is R steps old in every output step.
      h2_centre_q <= h1_tail_q ? tcsr_q[R] : csr_q[R];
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

  // verilog_format: off  (the formatter splits labelled concurrent assertions)
`ifndef SYNTHESIS
`ifndef SIFTQUAL_FI
  logic chk_on_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) chk_on_q <= 1'b0;
    else chk_on_q <= 1'b1;
  end
  // One output per clock: a row's tail is done before the next row's first output.
  OneOutput_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      !(out_tail && out_real))
    else $error("dog_hpass: a tail column and a sum's column in one cycle");
`endif
`endif
  // verilog_format: on

  if (R < 1 || W < 2 * R + 1) begin : g_bad_shape
    $fatal(1, "dog_hpass: R %0d needs W >= 2R+1 (W %0d)", R, W);
  end
  if (SumW + 1 - Shift < OutW) begin : g_bad_shift
    $fatal(1, "dog_hpass: %0d-bit sums >> %0d do not fill %0d bits", SumW, Shift, OutW);
  end

endmodule
