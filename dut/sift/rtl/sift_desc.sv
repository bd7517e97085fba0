// Descriptor accumulation of one pass (REQ-DESC-2, REQ-DESC-3): 136 exact
// integer bins h, one gradient sample a clock, four updates a sample.
//
// A ring sample's two sectors differ in parity, and so do its two
// orientation bins, so the 136 bins split into four banks by (spatial bin
// parity, orientation parity) and each bank takes exactly one of the four
// updates: a bin compares its index with its bank's one update, one adder a
// bin.  A centre-disc sample (one spatial bin, both sector weights) is one
// update of weight 32 per orientation bin; its other two updates carry
// weight 0 to bin 0..7 of the odd banks, which hold no such bin.
//
// Stages: A the shares and the spatial and orientation bins, B the weight
// products ws * (32 - f) and ws * f (11 bits), C times v = wd * m (32 bits),
// D the accumulation and the running sum S.  done_o pulses in the clock
// after the pass's last sample (last_i) is accumulated: h_o and s_o then hold
// the pass's result until clear_i.
module sift_desc #(
  parameter int unsigned MW = 13,   // magnitude bits
  parameter int unsigned AccW = 41  // 901 samples of 255 * 5770 * 32 * 32 < 2^41
) (
  input  logic                        clk_i,
  input  logic                        rst_ni,
  input  logic                        clear_i,  // a new pass: h = 0, S = 0
  input  logic [7:0]                  theta_k_i,  // held for the pass
  input  logic                        valid_i,
  input  logic                        last_i,
  input  logic [MW-1:0]               m_i,
  input  logic [7:0]                  theta_i,
  input  logic [1:0]                  ring_i,
  input  logic [7:0]                  wd_i,
  input  logic [7:0]                  phi_i,
  output logic                        done_o,
  output logic [135:0][AccW-1:0]      h_o,
  output logic [AccW-1:0]             s_o    // sum of h: every update is added once
);

  localparam int unsigned VW = MW + 8;
  localparam int unsigned PW = VW + 11;

  // Stage A.
  logic [7:0] rs, rel;
  assign rs  = phi_i - theta_k_i - 8'd16;
  assign rel = theta_i - theta_k_i;

  // The second sector, (s + 1) mod 8, on its own three bits: inside a wider
  // cast the addition would not wrap.
  logic [2:0] s1;
  assign s1 = rs[7:5] + 3'd1;

  logic [VW-1:0] v_a;
  logic [4:0] sb0_a, sb1_a;
  logic [2:0] o_a;
  logic [5:0] ws0_a, ws1_a, f0_a, f1_a;
  logic v_ok_a, last_a;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      v_ok_a <= 1'b0;
      last_a <= 1'b0;
    end else begin
      v_ok_a <= valid_i && !clear_i;
      last_a <= valid_i && last_i && !clear_i;
    end
  end

  always_ff @(posedge clk_i) begin
    v_a  <= VW'(wd_i) * VW'(m_i);
    o_a  <= rel[7:5];
    f0_a <= 6'd32 - 6'(rel[4:0]);
    f1_a <= 6'(rel[4:0]);
    if (ring_i == 2'd0) begin
      sb0_a <= 5'd0;
      sb1_a <= 5'd0;
      ws0_a <= 6'd32;
      ws1_a <= 6'd0;
    end else begin
      // Inner ring bins 1..8, outer ring 9..16.
      sb0_a <= ((ring_i == 2'd1) ? 5'd1 : 5'd9) + 5'(rs[7:5]);
      sb1_a <= ((ring_i == 2'd1) ? 5'd1 : 5'd9) + 5'(s1);
      ws0_a <= 6'd32 - 6'(rs[4:0]);
      ws1_a <= 6'(rs[4:0]);
    end
  end

  // Stage B: the four updates (port 0: sb0, o; 1: sb0, o+1; 2: sb1, o; 3: sb1, o+1).
  logic [VW-1:0] v_b;
  logic [10:0]   w_b   [4];
  logic [7:0]    idx_b [4];
  logic v_ok_b, last_b;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      v_ok_b <= 1'b0;
      last_b <= 1'b0;
    end else begin
      v_ok_b <= v_ok_a && !clear_i;
      last_b <= last_a && !clear_i;
    end
  end

  always_ff @(posedge clk_i) begin
    v_b      <= v_a;
    w_b[0]   <= 11'(ws0_a) * 11'(f0_a);
    w_b[1]   <= 11'(ws0_a) * 11'(f1_a);
    w_b[2]   <= 11'(ws1_a) * 11'(f0_a);
    w_b[3]   <= 11'(ws1_a) * 11'(f1_a);
    idx_b[0] <= {sb0_a, o_a};
    idx_b[1] <= {sb0_a, o_a + 3'd1};
    idx_b[2] <= {sb1_a, o_a};
    idx_b[3] <= {sb1_a, o_a + 3'd1};
  end

  // Stage C: times v.
  logic [PW-1:0] p_c   [4];
  logic [7:0]    idx_c [4];
  logic v_ok_c, last_c;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      v_ok_c <= 1'b0;
      last_c <= 1'b0;
    end else begin
      v_ok_c <= v_ok_b && !clear_i;
      last_c <= last_b && !clear_i;
    end
  end

  always_ff @(posedge clk_i) begin
    for (int k = 0; k < 4; k++) begin
      p_c[k]   <= PW'(v_b) * PW'(w_b[k]);
      idx_c[k] <= idx_b[k];
    end
  end

  // Stage D: each bank's update.  Bank {sb parity, o parity}; the port of
  // bank (ps, po) is the one whose spatial and orientation bins have those
  // parities.
  logic [7:0]    bank_idx [4];
  logic [PW-1:0] bank_p   [4];
  always_comb begin
    for (int bk = 0; bk < 4; bk++) begin
      logic [1:0] port;
      port[1] = idx_c[0][3] != bk[1];  // sb0's parity is not the bank's: sb1
      port[0] = idx_c[0][0] != bk[0];  // o's parity is not the bank's: o + 1
      bank_idx[bk] = idx_c[port];
      bank_p[bk]   = p_c[port];
    end
  end

  logic [AccW-1:0] h_q [136];
  logic [AccW-1:0] s_q;
  logic            done_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      for (int j = 0; j < 136; j++) h_q[j] <= '0;
      s_q    <= '0;
      done_q <= 1'b0;
    end else begin
      done_q <= last_c && !clear_i;
      if (clear_i) begin
        for (int j = 0; j < 136; j++) h_q[j] <= '0;
        s_q <= '0;
      end else if (v_ok_c) begin
        for (int j = 0; j < 136; j++) begin
          // Bin j = 8 sb + o lies in bank {sb[0], o[0]} = {j[3], j[0]}.
          if (bank_idx[{j[3], j[0]}] == 8'(j)) h_q[j] <= h_q[j] + AccW'(bank_p[{j[3], j[0]}]);
        end
        s_q <= s_q + AccW'(p_c[0]) + AccW'(p_c[1]) + AccW'(p_c[2]) + AccW'(p_c[3]);
      end
    end
  end

  for (genvar j = 0; j < 136; j++) begin : g_out
    assign h_o[j] = h_q[j];
  end
  assign s_o    = s_q;
  assign done_o = done_q;

endmodule
