// Orientation histogram and peaks of one keypoint (REQ-ORI-3..5).
//
// Accumulation: one gradient sample a clock, H[theta >> 3] += wo * m, in a
// 32-word RAM with an asynchronous read (LUT RAM, a register file on
// NG-Ultra): the read and the write of a sample fall in one clock, so
// consecutive samples of one bin need no forwarding.  A valid bit per bin
// empties the histogram in one clock (clear_i) for a pass.
//
// Post-processing, started by start_i once the last sample is in, always
// PostCycles clocks whatever the data:
//  * 37 clocks: Hs, the circular 1 4 6 4 1 smoothing, one bin a clock: the
//    accumulation's read port reads H[30], H[31], H[0], ..., H[1] into a
//    window of five, whose sum (the weights as shifts and adds) is written
//    to Hs[n], a second 32-word RAM; one adder instead of 32;
//  * 32 clocks: Hs[n-1], Hs[n], Hs[n+1] read at once (three read ports of
//    the LUT RAM) for n = 0..31; b* is the first strict maximum, with its
//    neighbours l and u;
//  * 32 clocks: the same reads find b2, the first strict maximum of the
//    peaks (Hs[b] > Hs[b-1], Hs[b] >= Hs[b+1]) outside b*-1..b*+1;
//  * the two parabola offsets of REQ-ORI-4 on two sift_div_round side by
//    side (den = 0 divides 0 by 1: off = 0), and the 5/8 test of REQ-ORI-5.
module sift_ori #(
  parameter int unsigned MW = 13,  // magnitude bits
  parameter int unsigned HW = 32   // H bits: 709 samples of 255 * 5770 < 2^31
) (
  input  logic       clk_i,
  input  logic       rst_ni,
  input  logic       clear_i,
  input  logic       valid_i,
  input  logic [MW-1:0] m_i,
  input  logic [7:0] theta_i,
  input  logic [7:0] wo_i,
  input  logic       start_i,
  output logic       done_o,     // one-cycle pulse: the outputs below are valid (and held)
  output logic [7:0] theta_k_o,
  output logic       has2_o,
  output logic [7:0] theta2_o
);

  localparam int unsigned HsW = HW + 4;  // 16 * H
  localparam int unsigned DivW = HsW + 3;  // 4 * (l - u) signed

  // Accumulation: the product in one clock, the add in the next.
  logic [MW+7:0] p_q;
  logic [4:0]    bin_q;
  logic          pv_q;
  logic [HW-1:0] h_q [32];  // datapath only, no reset: hv_q says which bins hold a value
  logic [31:0]   hv_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      pv_q <= 1'b0;
    end else begin
      pv_q <= valid_i && !clear_i;
    end
  end

  always_ff @(posedge clk_i) begin
    p_q   <= (MW + 8)'(wo_i) * (MW + 8)'(m_i);
    bin_q <= theta_i[7:3];
  end

  // The one read port: the bin a sample adds to, or the smoothing's bin.
  logic [4:0]    rd_bin;
  logic [HW-1:0] h_rd;
  assign h_rd = hv_q[rd_bin] ? h_q[rd_bin] : '0;

  always_ff @(posedge clk_i) begin
    if (!clear_i && pv_q) begin
      h_q[bin_q] <= h_rd + HW'(p_q);
    end
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      hv_q <= '0;
    end else if (clear_i) begin
      hv_q <= '0;
    end else if (pv_q) begin
      hv_q[bin_q] <= 1'b1;
    end
  end

  // Post-processing.
  typedef enum logic [2:0] {
    Idle,
    Smooth,
    Scan1,
    Scan2,
    Div,
    Wait
  } state_e;
  state_e state_q;
  logic [5:0] n_q;  // the step of Smooth, the bin a scan looks at

  logic [HsW-1:0] hs_q [32];  // written bin by bin in Smooth, every word before it is read
  logic [HsW-1:0] hs_l, hs_c, hs_u;  // Hs[n-1], Hs[n], Hs[n+1] of the scans
  logic [HsW-1:0] best_q, l_q, u_q, best2_q, l2_q, u2_q;
  logic [4:0] bstar_q, b2_q;
  logic found_q, has2_q;
  logic [7:0] theta_k_q, theta2_q;
  logic done_q;

  // Smoothing: step s reads bin s - 2 (mod 32) for s = 0..35; the window
  // then holds bins s-7..s-3, so step s = n + 5 pushes Hs[n], n = 0..31.
  localparam int unsigned SmoothSteps = 37;
  logic [HW-1:0]  win_q [5];  // win_q[4] the newest
  logic [HsW-1:0] hs_new;
  logic           push;
  assign rd_bin = state_q == Smooth ? n_q[4:0] - 5'd2 : bin_q;
  assign push   = state_q == Smooth && n_q >= 6'd5;
  logic [4:0] wr_bin;  // the bin step n_q pushes: n_q - 5
  assign wr_bin = n_q[4:0] - 5'd5;
  assign hs_new = HsW'(win_q[0]) + (HsW'(win_q[1]) << 2) + (HsW'(win_q[2]) << 2)
                + (HsW'(win_q[2]) << 1) + (HsW'(win_q[3]) << 2) + HsW'(win_q[4]);

  always_ff @(posedge clk_i) begin
    if (state_q == Smooth) begin
      for (int i = 0; i < 4; i++) win_q[i] <= win_q[i+1];
      win_q[4] <= h_rd;
    end
    if (push) hs_q[wr_bin] <= hs_new;
  end

  assign hs_l = hs_q[n_q[4:0] - 5'd1];
  assign hs_c = hs_q[n_q[4:0]];
  assign hs_u = hs_q[n_q[4:0] + 5'd1];

  // Scan 2's candidate: a peak outside b*-1..b*+1.
  logic [4:0] n5;
  logic near, peak, take2;
  assign n5    = n_q[4:0];
  assign near  = (n5 == bstar_q) || (n5 == bstar_q - 5'd1) || (n5 == bstar_q + 5'd1);
  assign peak  = (hs_c > hs_l) && (hs_c >= hs_u);
  assign take2 = peak && !near && (!found_q || hs_c > best2_q);

  // The offsets: a = 4 (l - u), b = l - 2h + u, on DivW signed bits.
  logic signed [DivW-1:0] a1, b1, a2, b2;
  always_comb begin
    a1 = DivW'(signed'({3'b0, l_q})) - DivW'(signed'({3'b0, u_q}));
    a1 = a1 <<< 2;
    b1 = DivW'(signed'({3'b0, l_q})) + DivW'(signed'({3'b0, u_q}))
       - (DivW'(signed'({3'b0, best_q})) <<< 1);
    if (b1 == '0) begin
      a1 = '0;
      b1 = DivW'(1);
    end
    a2 = DivW'(signed'({3'b0, l2_q})) - DivW'(signed'({3'b0, u2_q}));
    a2 = a2 <<< 2;
    b2 = DivW'(signed'({3'b0, l2_q})) + DivW'(signed'({3'b0, u2_q}))
       - (DivW'(signed'({3'b0, best2_q})) <<< 1);
    if (b2 == '0) begin  // no peak found: a harmless division, its result unused
      a2 = '0;
      b2 = DivW'(1);
    end
  end

  logic div_start, done1, done2;
  logic signed [7:0] off1, off2;
  logic busy1, busy2;
  assign div_start = state_q == Div;

  sift_div_round #(
    .AW(DivW),
    .BW(DivW),
    .QW(8)
  ) u_off1 (
    .clk_i,
    .rst_ni,
    .start_i(div_start),
    .a_i(a1),
    .b_i(b1),
    .busy_o(busy1),
    .done_o(done1),
    .q_o(off1)
  );
  sift_div_round #(
    .AW(DivW),
    .BW(DivW),
    .QW(8)
  ) u_off2 (
    .clk_i,
    .rst_ni,
    .start_i(div_start),
    .a_i(a2),
    .b_i(b2),
    .busy_o(busy2),
    .done_o(done2),
    .q_o(off2)
  );

  // 8 Hs[b2] >= 5 Hs[b*].
  logic second_ok;
  assign second_ok = ((HsW + 3)'(best2_q) << 3) >= ((HsW + 3)'(best_q) << 2) + (HsW + 3)'(best_q);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      state_q   <= Idle;
      n_q       <= '0;
      best_q    <= '0;
      l_q       <= '0;
      u_q       <= '0;
      best2_q   <= '0;
      l2_q      <= '0;
      u2_q      <= '0;
      bstar_q   <= '0;
      b2_q      <= '0;
      found_q   <= 1'b0;
      has2_q    <= 1'b0;
      theta_k_q <= '0;
      theta2_q  <= '0;
      done_q    <= 1'b0;
    end else begin
      done_q <= 1'b0;
      unique case (state_q)
        Idle: begin
          if (start_i) begin
            n_q     <= '0;
            found_q <= 1'b0;
            state_q <= Smooth;
          end
        end
        Smooth: begin
          n_q <= n_q + 6'd1;
          if (n_q == 6'(SmoothSteps - 1)) begin
            n_q     <= '0;
            state_q <= Scan1;
          end
        end
        Scan1: begin
          if (n_q == '0 || hs_c > best_q) begin
            best_q  <= hs_c;
            l_q     <= hs_l;
            u_q     <= hs_u;
            bstar_q <= n5;
          end
          n_q <= n_q + 6'd1;
          if (n_q == 6'd31) begin
            n_q     <= '0;
            state_q <= Scan2;
          end
        end
        Scan2: begin
          if (take2) begin
            best2_q <= hs_c;
            l2_q    <= hs_l;
            u2_q    <= hs_u;
            b2_q    <= n5;
            found_q <= 1'b1;
          end
          n_q <= n_q + 6'd1;
          if (n_q == 6'd31) begin
            if (!found_q && !take2) begin  // no peak: the second division is 0 / 1
              best2_q <= '0;
              l2_q    <= '0;
              u2_q    <= '0;
            end
            state_q <= Div;
          end
        end
        Div: begin
          has2_q  <= found_q && second_ok;
          state_q <= Wait;
        end
        default: begin  // Wait: both divisions take the same clocks
          if (done1) begin
            theta_k_q <= 8'({bstar_q, 3'b000}) + 8'(off1);
            theta2_q  <= has2_q ? 8'({b2_q, 3'b000}) + 8'(off2) : 8'd0;
            done_q    <= 1'b1;
            state_q   <= Idle;
          end
        end
      endcase
    end
  end

  assign done_o    = done_q;
  assign theta_k_o = theta_k_q;
  assign has2_o    = has2_q;
  assign theta2_o  = theta2_q;

  logic unused;
  assign unused = ^{busy1, busy2, done2, theta_i[2:0]};

endmodule
