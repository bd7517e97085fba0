// Descriptor accumulation of one pass (REQ-DESC-2, REQ-DESC-3): 136 exact
// integer bins h, one gradient sample a clock, four updates a sample.
//
// The bins live in four RAM banks of 34 entries, one read-modify-write a
// bank a clock, so a sample's four updates must fall in four banks: a ring
// sample's two sectors differ in parity, and so do its two orientation bins,
// so a ring bin (sb, o) is in bank {sb[0], o[0]}, entry 4 ((sb - 1) >> 1) +
// (o >> 1).  The centre disc's bin (0, o) fills the banks' last two entries:
// bank {o[1], o[0]}, entry 32 + o[2]; a centre sample (one spatial bin, both
// sector weights) is two updates of weight 32, in two banks since o and
// o + 1 differ in parity, and its two other ports (weight 0) write nothing.
//
// Two buffers: a pass accumulates into one while sift_norm reads the last
// pass's from the other (rd_ent_i, two entries of every bank a clock, read
// combinationally).  A per-entry valid bit clears a buffer in one clock: an
// entry not written since its clear reads 0.
//
// Stages: A the shares and the spatial and orientation bins, B the weight
// products ws * (32 - f) and ws * f (11 bits), C times v = wd * m (32 bits),
// D the banks' read-modify-write and the running sum S.  done_o pulses in
// the clock after the pass's last sample (last_i) is accumulated: the pass's
// buffer (rd_h_o) and s_o then hold its result until the second clear_i
// after it (the first, the next pass's start, hands it to sift_norm).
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
  output logic [AccW-1:0]             s_o,   // sum of h: every update is added once
  // The last finished pass's buffer: entries rd_ent_i[n] of the four banks.
  input  logic [1:0][5:0]             rd_ent_i,
  output logic [1:0][3:0][AccW-1:0]   rd_h_o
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

  // Stage D: each bank's update, the lowest port whose bin lies in it (a
  // centre sample's ports 2 and 3 repeat ports 0 and 1 with weight 0).
  localparam int unsigned Entries = 34;

  function automatic logic [1:0] acc_bank(input logic [4:0] sb, input logic [1:0] o);
    return (sb == '0) ? o : {sb[0], o[0]};
  endfunction
  function automatic logic [5:0] acc_entry(input logic [4:0] sb, input logic [2:1] o);
    return (sb == '0) ? 6'd32 + 6'(o[2]) : 6'({3'((sb - 5'd1) >> 1), o});
  endfunction

  logic [3:0]      we_d;
  logic [5:0]      ent_d [4];
  logic [PW-1:0]   p_d   [4];
  always_comb begin
    for (int bk = 0; bk < 4; bk++) begin
      we_d[bk]  = 1'b0;
      ent_d[bk] = '0;
      p_d[bk]   = '0;
      for (int k = 3; k >= 0; k--) begin
        if (acc_bank(idx_c[k][7:3], idx_c[k][1:0]) == 2'(bk)) begin
          we_d[bk]  = 1'b1;
          ent_d[bk] = acc_entry(idx_c[k][7:3], idx_c[k][2:1]);
          p_d[bk]   = p_c[k];
        end
      end
    end
  end

  logic            wbuf_q;  // the buffer this pass accumulates into
  logic [AccW-1:0] s_q;
  logic            done_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      wbuf_q <= 1'b0;
      s_q    <= '0;
      done_q <= 1'b0;
    end else begin
      done_q <= last_c && !clear_i;
      if (clear_i) begin
        wbuf_q <= !wbuf_q;
        s_q    <= '0;
      end else if (v_ok_c) begin
        s_q <= s_q + AccW'(p_c[0]) + AccW'(p_c[1]) + AccW'(p_c[2]) + AccW'(p_c[3]);
      end
    end
  end

  function automatic logic [6:0] addr_of(input logic buf_sel, input logic [5:0] ent);
    return 7'(ent) + (buf_sel ? 7'(Entries) : 7'd0);
  endfunction

  for (genvar bk = 0; bk < 4; bk++) begin : g_bank
    // Datapath only, no reset: hv_q says which entries hold a value.
    logic [AccW-1:0]         h_q [2 * Entries];
    logic [1:0][Entries-1:0] hv_q;

    logic [AccW-1:0] old;
    assign old = hv_q[wbuf_q][ent_d[bk]] ? h_q[addr_of(wbuf_q, ent_d[bk])] : '0;

    always_ff @(posedge clk_i) begin
      if (!clear_i && v_ok_c && we_d[bk]) begin
        h_q[addr_of(wbuf_q, ent_d[bk])] <= old + AccW'(p_d[bk]);
      end
    end

    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        hv_q <= '0;
      end else if (clear_i) begin
        hv_q[!wbuf_q] <= '0;  // the next pass's buffer
      end else if (v_ok_c && we_d[bk]) begin
        hv_q[wbuf_q][ent_d[bk]] <= 1'b1;
      end
    end

    for (genvar n = 0; n < 2; n++) begin : g_rd
      assign rd_h_o[n][bk] = hv_q[!wbuf_q][rd_ent_i[n]] ? h_q[addr_of(!wbuf_q, rd_ent_i[n])] : '0;
    end
  end

  assign s_o    = s_q;
  assign done_o = done_q;

endmodule
