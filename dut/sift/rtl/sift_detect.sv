// The keypoint detector of one octave k, dut/SPEC.md REQ-KP-1..5, in the
// order of REQ-KP-6 within the octave: (r, c, i) ascending.
// dut/sift/dv/detect_README.md has the interface, the timing, the memory
// and the error reaction.
//
// The five DoG streams of the octave (D[k][j] with G[k][j+1] of dog_pyramid)
// go into line buffers, one ring per layer (dog_ring, the pyramid's line-buffer ring).  While D[k][4]
// row R = r + 1, column C arrives, the detector reads column C of rows
// R-2..R of every layer (D[k][4] row R is the value arriving), shifts it into
// a 5 x 3 x 3 window and tests the centre (r, c - 1) ... that is (R-1, C-1)
// in layers 1, 2, 3: margin, contrast, strict 26-neighbour extremum, edge test.
// Up to three keypoints a column go into a FIFO in layer order; one at a time
// they are refined (two sift_div_round, X and Y) and leave on a valid/ready
// port.  The input is never stalled: a candidate that finds the FIFO full is
// counted in overflow_o and dropped.
//
//   S0  D[k][4] beat: ring reads at column C, slots of rows R-2..R
//   S1  ring data: the column into the window
//   S2  window: extremum, contrast, margin, derivatives, scale step
//   S3  products of the edge test
//   S4  edge test; push into the FIFO
module sift_detect #(
  parameter int unsigned W = 2048,
  parameter int unsigned H = 1088,
  parameter int unsigned K = 0,
  parameter int unsigned FifoDepth = 16,
  localparam int unsigned Wk = W >> K,
  localparam int unsigned Hk = H >> K,
  localparam int unsigned ColWk = $clog2(Wk),
  localparam int unsigned RowWk = $clog2(Hk),
  localparam int unsigned DW = sift_kp_pkg::DW
) (
  input  logic                       clk_i,
  input  logic                       rst_ni,
  // D[k][0..4]: the DoG streams of the octave, each in raster order
  input  logic [4:0]                 d_valid_i,
  input  logic [4:0][DW-1:0]         d_data_i,
  input  logic [4:0][RowWk-1:0]      d_row_i,
  input  logic [4:0][ColWk-1:0]      d_col_i,
  input  logic [11:0]                contrast_i,
  // Keypoints, (r, c, i) ascending
  output logic                       kp_valid_o,
  input  logic                       kp_ready_i,
  output logic [1:0]                 kp_layer_o,
  output logic [RowWk-1:0]           kp_r_o,
  output logic [ColWk-1:0]           kp_c_o,
  output logic [10:0]                kp_x_o,
  output logic [10:0]                kp_y_o,
  output logic signed [DW-1:0]       kp_value_o,
  output logic                       kp_polarity_o,
  output logic signed [1:0]          kp_step_o,
  // Frame progress
  output logic [RowWk-1:0]           scan_row_o,
  output logic                       frame_done_o,
  output logic [15:0]                overflow_o
);

  import sift_kp_pkg::*;

  localparam int unsigned SlotW = 5;  // ring_rows() <= 22
  localparam int unsigned PtrW = $clog2(FifoDepth);
  localparam int unsigned AW = DiffW + K;  // (a - b) << k
  localparam int unsigned BW = DiffW + 1;  // 2 (a + b)

  // ---- Frames -------------------------------------------------------------

  logic d0_sof, d0_last, d4_sof, d4_last, d4_beat;
  assign d0_sof  = d_valid_i[0] && d_row_i[0] == '0 && d_col_i[0] == '0;
  assign d0_last = d_valid_i[0] && d_row_i[0] == RowWk'(Hk - 1) && d_col_i[0] == ColWk'(Wk - 1);
  assign d4_beat = d_valid_i[4];
  assign d4_sof  = d4_beat && d_row_i[4] == '0 && d_col_i[4] == '0;
  assign d4_last = d4_beat && d_row_i[4] == RowWk'(Hk - 1) && d_col_i[4] == ColWk'(Wk - 1);

  // scan_q: D[k][4] is inside a frame the detector scans.  d0_open_q: D[k][0]
  // is inside a frame.  same_q: D[k][4]'s frame is D[k][0]'s current one.
  logic scan_q, d0_open_q, same_q;
  // A new frame on D[k][0] while its frame is open abandons that frame
  // (the pyramid's early sof, dut/dog/README.md); when D[k][4] scans that
  // frame, the scan stops.  A new frame on D[k][4] while it scans ends the
  // scan as well.
  logic abandon_d0, abandon_d4, abandon, scan_beat, tok_in;
  assign abandon_d0 = d0_sof && d0_open_q && same_q && scan_q && !d4_sof;
  assign abandon_d4 = d4_sof && scan_q;
  assign abandon    = abandon_d0 || abandon_d4;
  assign scan_beat  = d4_beat && (d4_sof || (scan_q && !abandon_d0));
  // A frame's end (its last value, or its abandonment) goes down the
  // pipeline and through the FIFO as a token: frame_done_o in order.
  assign tok_in     = (scan_beat && d4_last) || abandon;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      scan_q    <= 1'b0;
      d0_open_q <= 1'b0;
      same_q    <= 1'b0;
    end else begin
      if (d4_sof) begin
        scan_q <= !d4_last;
      end else if (abandon_d0 || (scan_beat && d4_last)) begin
        scan_q <= 1'b0;
      end
      if (d0_sof) begin
        d0_open_q <= !d0_last;
      end else if (d0_last) begin
        d0_open_q <= 1'b0;
      end
      if (d4_sof) begin
        same_q <= d0_open_q && !d0_sof;
      end else if (d0_sof) begin
        same_q <= 1'b0;
      end
    end
  end

  // ---- Line buffers (S0) --------------------------------------------------

  logic [4:0][SlotW-1:0] wslot_q;  // slot of each layer's row being written
  logic [3:0][SlotW-1:0] base_q;  // slot of row 0 of D[k][0..3]'s frame
  logic [3:0][SlotW-1:0] rslot_q;  // slot of D[k][j]'s row R (D[k][4]'s row)
  logic [4:0][2:0][SlotW-1:0] sel_d;  // slots of rows R-2, R-1, R
  logic [4:0][2:0][SlotW-1:0] s1_sel_q;
  logic [4:0][21:0][DW-1:0] rdata;  // every slot, zero above the ring's

  function automatic logic [SlotW-1:0] slot_add(logic [SlotW-1:0] s, int unsigned d,
                                                int unsigned n);
    return SlotW'((32'(s) + d) % n);
  endfunction

  for (genvar j = 0; j < 5; j++) begin : g_layer
    localparam int unsigned N = ring_rows(j);
    logic [N-1:0][DW-1:0] rd;

    always_ff @(posedge clk_i or negedge rst_ni) begin
      if (!rst_ni) begin
        wslot_q[j] <= '0;
      end else if (d_valid_i[j] && d_col_i[j] == ColWk'(Wk - 1)) begin
        wslot_q[j] <= slot_add(wslot_q[j], 1, N);
      end
    end

    dog_ring #(
      .Width (DW),
      .Depth (Wk),
      .NSlots(N)
    ) u_lines (
      .clk_i,
      .we_i   (d_valid_i[j]),
      .wslot_i(wslot_q[j][$clog2(N)-1:0]),
      .waddr_i(d_col_i[j]),
      .wdata_i(d_data_i[j]),
      .re_i   (d4_beat),
      .raddr_i(d_col_i[4]),
      .rdata_o(rd)
    );

    always_comb begin
      rdata[j] = '0;
      for (int s = 0; s < int'(N); s++) rdata[j][s] = rd[s];
    end

    // The slot of row R: for D[k][4] the one written now; for the others
    // row 0's at the frame's first value, one on at every row.
    logic [SlotW-1:0] cur;
    if (j == 4) begin : g_live
      assign cur = wslot_q[4];
    end else begin : g_stored
      always_ff @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) begin
          base_q[j] <= '0;
        end else if (d_valid_i[j] && d_row_i[j] == '0 && d_col_i[j] == '0) begin
          base_q[j] <= wslot_q[j];
        end
      end
      always_comb begin
        cur = rslot_q[j];
        if (d_col_i[4] == '0) begin
          cur = (d_row_i[4] == '0) ? base_q[j] : slot_add(rslot_q[j], 1, N);
        end
      end
      always_ff @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) begin
          rslot_q[j] <= '0;
        end else if (d4_beat) begin
          rslot_q[j] <= cur;
        end
      end
    end
    assign sel_d[j][0] = slot_add(cur, N - 2, N);
    assign sel_d[j][1] = slot_add(cur, N - 1, N);
    assign sel_d[j][2] = cur;
  end

  // ---- S1: the column into the window --------------------------------------

  logic s1_valid_q, s1_tok_q;
  logic [RowWk-1:0]    s1_row_q;
  logic [ColWk-1:0]    s1_col_q;
  logic [DW-1:0]       s1_live_q;
  logic [RowWk-1:0]    scan_row_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      s1_valid_q <= 1'b0;
      s1_tok_q   <= 1'b0;
      s1_row_q   <= '0;
      s1_col_q   <= '0;
      s1_live_q  <= '0;
      s1_sel_q   <= '0;
      scan_row_q <= '0;
    end else begin
      s1_valid_q <= scan_beat;
      s1_tok_q   <= tok_in;
      if (scan_beat) begin
        s1_row_q   <= d_row_i[4];
        s1_col_q   <= d_col_i[4];
        s1_live_q  <= d_data_i[4];
        s1_sel_q   <= sel_d;
        scan_row_q <= (d_row_i[4] == '0) ? '0 : d_row_i[4] - 1'b1;
      end
      // After a frame's end the next frame starts from row 0.
      if (tok_in && !d4_sof) scan_row_q <= '0;
    end
  end

  // win_q[j][y][x]: D[k][j] at row R-2+y, column C-2+x of the last beat.
  logic signed [4:0][2:0][2:0][DW-1:0] win_q;
  logic s2_valid_q, s2_tok_q;
  logic [RowWk-1:0]    s2_row_q;
  logic [ColWk-1:0]    s2_col_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      win_q      <= '0;
      s2_valid_q <= 1'b0;
      s2_tok_q   <= 1'b0;
      s2_row_q   <= '0;
      s2_col_q   <= '0;
    end else begin
      s2_valid_q <= s1_valid_q && !abandon;
      s2_tok_q   <= s1_tok_q;
      if (s1_valid_q) begin
        s2_row_q <= s1_row_q;
        s2_col_q <= s1_col_q;
        for (int j = 0; j < 5; j++) begin
          for (int y = 0; y < 3; y++) begin
            win_q[j][y][0] <= win_q[j][y][1];
            win_q[j][y][1] <= win_q[j][y][2];
            win_q[j][y][2] <= (j == 4 && y == 2) ? s1_live_q : rdata[j][s1_sel_q[j][y]];
          end
        end
      end
    end
  end

  // ---- S2: extremum, contrast, margin, derivatives --------------------------

  // Centre (r, c) = (R - 1, C - 1) as plain integers.
  int r_c, c_c;
  assign r_c = int'(s2_row_q) - 1;
  assign c_c = int'(s2_col_q) - 1;

  logic signed [DW:0] thr;
  assign thr = (DW + 1)'(contrast_i);

  // An element of a packed array is unsigned whatever the array's
  // declaration: every arithmetic use below goes through $signed().
  logic [3:1] cand_d, pol_d;
  logic signed [3:1][1:0] step_d;
  logic signed [3:1][DerW-1:0] dxx_d, dyy_d, dxy_d;
  logic signed [3:1][DiffW-1:0] sx_d, ux_d, sy_d, uy_d;

  always_comb begin
    for (int i = 1; i <= 3; i++) begin
      logic signed [DW-1:0] v;
      logic gt, lt, inm;
      logic signed [DiffW-1:0] ax, bx, ay, by, as, bs, ss, us;
      logic [DiffW:0] mag_s3, mag_u;
      v = win_q[i][1][1];
      gt = 1'b1;
      lt = 1'b1;
      for (int j = i - 1; j <= i + 1; j++) begin
        for (int y = 0; y < 3; y++) begin
          for (int x = 0; x < 3; x++) begin
            if (!(j == i && y == 1 && x == 1)) begin
              gt &= v > $signed(win_q[j][y][x]);
              lt &= v < $signed(win_q[j][y][x]);
            end
          end
        end
      end
      inm = r_c >= int'(margin(i)) && r_c < int'(Hk) - int'(margin(i))
         && c_c >= int'(margin(i)) && c_c < int'(Wk) - int'(margin(i));
      cand_d[i] = s2_valid_q && inm
               && ((gt && (DW + 1)'(v) >= thr) || (lt && (DW + 1)'(v) <= -thr));
      pol_d[i] = lt;
      // REQ-KP-4
      dxx_d[i] = DerW'($signed(win_q[i][1][2])) + DerW'($signed(win_q[i][1][0])) - (DerW'(v) <<< 1);
      dyy_d[i] = DerW'($signed(win_q[i][2][1])) + DerW'($signed(win_q[i][0][1])) - (DerW'(v) <<< 1);
      dxy_d[i] = DerW'($signed(win_q[i][2][2])) - DerW'($signed(win_q[i][2][0]))
               - DerW'($signed(win_q[i][0][2])) + DerW'($signed(win_q[i][0][0]));
      // REQ-KP-5: a, b of each axis, kept as a - b and a + b
      ax = DiffW'($signed(win_q[i][1][0])) - DiffW'(v);
      bx = DiffW'($signed(win_q[i][1][2])) - DiffW'(v);
      ay = DiffW'($signed(win_q[i][0][1])) - DiffW'(v);
      by = DiffW'($signed(win_q[i][2][1])) - DiffW'(v);
      sx_d[i] = ax - bx;
      ux_d[i] = ax + bx;
      sy_d[i] = ay - by;
      uy_d[i] = ay + by;
      // Scale step: t = div_round(3 (a - b), 2 (a + b)) is -1, 0, +1 and
      // non-zero exactly when 3 |a - b| >= |a + b|.
      as = DiffW'($signed(win_q[i-1][1][1])) - DiffW'(v);
      bs = DiffW'($signed(win_q[i+1][1][1])) - DiffW'(v);
      ss = as - bs;
      us = as + bs;
      mag_s3 = 3 * (DiffW + 1)'(ss[DiffW-1] ? -ss : ss);
      mag_u  = (DiffW + 1)'(us[DiffW-1] ? -us : us);
      if (ss == '0 || mag_s3 < mag_u) step_d[i] = 2'sd0;
      else if (ss[DiffW-1] == us[DiffW-1]) step_d[i] = 2'sd1;
      else step_d[i] = -2'sd1;
    end
  end

  logic s3_tok_q;
  logic [3:1] s3_cand_q, s3_pol_q;
  logic signed [3:1][1:0] s3_step_q;
  logic signed [3:1][DerW-1:0] s3_dxx_q, s3_dyy_q, s3_dxy_q;
  logic signed [3:1][DerW:0] s3_tr;  // the Hessian's trace, one bit wider
  logic signed [3:1][DiffW-1:0] s3_sx_q, s3_ux_q, s3_sy_q, s3_uy_q;
  logic signed [3:1][DW-1:0]    s3_v_q;
  logic [RowWk-1:0]             s3_r_q;
  logic [ColWk-1:0]             s3_c_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      s3_tok_q  <= 1'b0;
      s3_cand_q <= '0;
      s3_pol_q  <= '0;
      s3_step_q <= '0;
      s3_dxx_q  <= '0;
      s3_dyy_q  <= '0;
      s3_dxy_q  <= '0;
      s3_sx_q   <= '0;
      s3_ux_q   <= '0;
      s3_sy_q   <= '0;
      s3_uy_q   <= '0;
      s3_v_q    <= '0;
      s3_r_q    <= '0;
      s3_c_q    <= '0;
    end else begin
      s3_tok_q  <= s2_tok_q;
      s3_cand_q <= abandon ? '0 : cand_d;
      if (cand_d != '0) begin
        s3_pol_q  <= pol_d;
        s3_step_q <= step_d;
        s3_dxx_q  <= dxx_d;
        s3_dyy_q  <= dyy_d;
        s3_dxy_q  <= dxy_d;
        s3_sx_q   <= sx_d;
        s3_ux_q   <= ux_d;
        s3_sy_q   <= sy_d;
        s3_uy_q   <= uy_d;
        for (int i = 1; i <= 3; i++) s3_v_q[i] <= win_q[i][1][1];
        s3_r_q    <= RowWk'(s2_row_q - 1'b1);
        s3_c_q    <= ColWk'(s2_col_q - 1'b1);
      end
    end
  end

  // ---- S3: products of the edge test ------------------------------------

  logic s4_tok_q;
  logic [3:1] s4_cand_q, s4_pol_q;
  logic signed [3:1][1:0] s4_step_q;
  logic signed [3:1][2*DerW-1:0] s4_pxy_q, s4_pm_q;
  logic signed [3:1][2*DerW+1:0] s4_pt_q;
  logic signed [3:1][DiffW-1:0] s4_sx_q, s4_ux_q, s4_sy_q, s4_uy_q;
  logic signed [3:1][DW-1:0]      s4_v_q;
  logic [RowWk-1:0]               s4_r_q;
  logic [ColWk-1:0]               s4_c_q;

  always_comb begin
    for (int i = 1; i <= 3; i++) begin
      s3_tr[i] = (DerW + 1)'($signed(s3_dxx_q[i])) + (DerW + 1)'($signed(s3_dyy_q[i]));
    end
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      s4_tok_q  <= 1'b0;
      s4_cand_q <= '0;
      s4_pol_q  <= '0;
      s4_step_q <= '0;
      s4_pxy_q  <= '0;
      s4_pm_q   <= '0;
      s4_pt_q   <= '0;
      s4_sx_q   <= '0;
      s4_ux_q   <= '0;
      s4_sy_q   <= '0;
      s4_uy_q   <= '0;
      s4_v_q    <= '0;
      s4_r_q    <= '0;
      s4_c_q    <= '0;
    end else begin
      s4_tok_q  <= s3_tok_q;
      s4_cand_q <= abandon ? '0 : s3_cand_q;
      if (s3_cand_q != '0) begin
        for (int i = 1; i <= 3; i++) begin
          s4_pxy_q[i] <= (2 * DerW)'($signed(s3_dxx_q[i])) * (2 * DerW)'($signed(s3_dyy_q[i]));
          s4_pm_q[i]  <= (2 * DerW)'($signed(s3_dxy_q[i])) * (2 * DerW)'($signed(s3_dxy_q[i]));
          s4_pt_q[i]  <= (2 * DerW + 2)'($signed(s3_tr[i])) * (2 * DerW + 2)'($signed(s3_tr[i]));
        end
        s4_pol_q  <= s3_pol_q;
        s4_step_q <= s3_step_q;
        s4_sx_q   <= s3_sx_q;
        s4_ux_q   <= s3_ux_q;
        s4_sy_q   <= s3_sy_q;
        s4_uy_q   <= s3_uy_q;
        s4_v_q    <= s3_v_q;
        s4_r_q    <= s3_r_q;
        s4_c_q    <= s3_c_q;
      end
    end
  end

  // ---- S4: edge test, push ------------------------------------------------

  typedef struct packed {
    logic                    tok;  // a frame's end, no keypoint
    logic                    eof;  // the frame ends after this keypoint
    logic [1:0]              layer;
    logic [RowWk-1:0]        r;
    logic [ColWk-1:0]        c;
    logic signed [DW-1:0]    v;
    logic                    pol;
    logic signed [1:0]       step;
    logic signed [DiffW-1:0] sx, ux, sy, uy;
  } cand_t;

  logic [3:1] keep;
  cand_t [3:0] item;  // the three layers, then the token
  logic [3:0] item_v;

  always_comb begin
    for (int i = 1; i <= 3; i++) begin
      logic signed [EdgeW-1:0] det16, lhs, rhs;
      det16 = (EdgeW'($signed(s4_pxy_q[i])) <<< 4) - EdgeW'($signed(s4_pm_q[i]));
      lhs = EdgeW'(EdgeLhs) * EdgeW'($signed(s4_pt_q[i]));
      rhs = EdgeW'(EdgeRhs) * det16;
      keep[i] = s4_cand_q[i] && det16 > 0 && lhs < rhs;
      item[i-1] = '{tok: 1'b0, eof: 1'b0, layer: 2'(i), r: s4_r_q, c: s4_c_q, v: s4_v_q[i],
                    pol: s4_pol_q[i], step: s4_step_q[i], sx: s4_sx_q[i], ux: s4_ux_q[i],
                    sy: s4_sy_q[i], uy: s4_uy_q[i]};
      item_v[i-1] = keep[i];
    end
    item[3] = '0;
    item[3].tok = 1'b1;
    item_v[3] = s4_tok_q;
  end

  // ---- FIFO ------------------------------------------------------------------

  cand_t [FifoDepth-1:0] fifo_q;
  logic [PtrW-1:0] wptr_q, rptr_q;
  logic [PtrW:0]   count_q;
  logic            pop;
  logic [2:0]      n_push;
  logic [1:0]      n_lost;
  logic [FifoDepth-1:0] wen, eof_set;
  cand_t [FifoDepth-1:0] wdat;

  always_comb begin
    int unsigned pos, space;
    logic [PtrW-1:0] at;
    at = '0;
    n_push = '0;
    wen = '0;
    eof_set = '0;
    wdat = fifo_q;
    pos = 0;
    n_lost = '0;
    space = FifoDepth - int'(count_q);
    for (int n = 0; n < 4; n++) begin
      if (item_v[n]) begin
        if (pos < space) begin
          at = wptr_q + PtrW'(pos);
          wen[at] = 1'b1;
          wdat[at] = item[n];
          pos++;
        end else if (n < 3) begin
          n_lost = n_lost + 1'b1;
        end else begin
          // No room for the token: the last keypoint in the FIFO (just
          // written, or the tail of a full FIFO) carries the frame's end.
          at = wptr_q + PtrW'(pos) - 1'b1;
          eof_set[at] = 1'b1;
          wdat[at].eof = 1'b1;
        end
      end
    end
    n_push = 3'(pos);
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      fifo_q     <= '0;
      wptr_q     <= '0;
      rptr_q     <= '0;
      count_q    <= '0;
      overflow_o <= '0;
    end else begin
      for (int e = 0; e < int'(FifoDepth); e++) begin
        if (wen[e] || eof_set[e]) fifo_q[e] <= wdat[e];
      end
      wptr_q  <= wptr_q + PtrW'(n_push);
      rptr_q  <= rptr_q + PtrW'(pop);
      count_q <= count_q + (PtrW + 1)'(n_push) - (PtrW + 1)'(pop);
      if (n_lost != '0) begin
        overflow_o <= (overflow_o > 16'hffff - 16'(n_lost)) ? 16'hffff : overflow_o + 16'(n_lost);
      end
    end
  end

  // ---- Refinement ------------------------------------------------------------

  typedef enum logic [1:0] {
    RIdle,
    RDiv,
    RHold,
    RDone
  } rstate_e;
  rstate_e st_q;
  cand_t cur_q, head;
  logic got_x_q, got_y_q, twice_q;
  logic signed [CorrW-1:0] qx, qy, qx_q, qy_q;
  logic busy_x, busy_y, done_x, done_y, start;
  logic out_free;

  assign head     = fifo_q[rptr_q];
  assign out_free = !kp_valid_o || kp_ready_i;
  assign pop      = st_q == RIdle && count_q != '0 && !busy_x && !busy_y;
  assign start    = pop && !head.tok;

  sift_div_round #(
    .AW(AW),
    .BW(BW),
    .QW(CorrW)
  ) u_div_x (
    .clk_i,
    .rst_ni,
    .start_i(start),
    .a_i    (AW'($signed(head.sx)) <<< K),
    .b_i    (BW'($signed(head.ux)) <<< 1),
    .busy_o (busy_x),
    .done_o (done_x),
    .q_o    (qx)
  );

  sift_div_round #(
    .AW(AW),
    .BW(BW),
    .QW(CorrW)
  ) u_div_y (
    .clk_i,
    .rst_ni,
    .start_i(start),
    .a_i    (AW'($signed(head.sy)) <<< K),
    .b_i    (BW'($signed(head.uy)) <<< 1),
    .busy_o (busy_y),
    .done_o (done_y),
    .q_o    (qy)
  );

  // REQ-KP-5: X = clamp((c << k) + div_round(...), 0, W - 1), Y likewise.
  function automatic logic [10:0] refine(int unsigned p, logic signed [CorrW-1:0] q,
                                         int unsigned n);
    int s;
    s = int'(p << K) + int'(q);
    if (s < 0) s = 0;
    if (s > int'(n) - 1) s = int'(n) - 1;
    return 11'(s);
  endfunction

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      st_q          <= RIdle;
      cur_q         <= '0;
      got_x_q       <= 1'b0;
      got_y_q       <= 1'b0;
      twice_q       <= 1'b0;
      qx_q          <= '0;
      qy_q          <= '0;
      frame_done_o  <= 1'b0;
      kp_valid_o    <= 1'b0;
      kp_layer_o    <= '0;
      kp_r_o        <= '0;
      kp_c_o        <= '0;
      kp_x_o        <= '0;
      kp_y_o        <= '0;
      kp_value_o    <= '0;
      kp_polarity_o <= 1'b0;
      kp_step_o     <= '0;
    end else begin
      frame_done_o <= 1'b0;
      if (kp_valid_o && kp_ready_i) kp_valid_o <= 1'b0;
      unique case (st_q)
        RIdle: begin
          if (pop) begin
            cur_q   <= head;
            got_x_q <= 1'b0;
            got_y_q <= 1'b0;
            twice_q <= head.tok && head.eof;
            st_q    <= head.tok ? RDone : RDiv;
          end
        end
        RDiv: begin
          if (done_x) begin
            got_x_q <= 1'b1;
            qx_q    <= qx;
          end
          if (done_y) begin
            got_y_q <= 1'b1;
            qy_q    <= qy;
          end
          if ((got_x_q || done_x) && (got_y_q || done_y)) st_q <= RHold;
        end
        RHold: begin
          if (out_free) begin
            kp_valid_o    <= 1'b1;
            kp_layer_o    <= cur_q.layer;
            kp_r_o        <= cur_q.r;
            kp_c_o        <= cur_q.c;
            kp_x_o        <= refine(int'(cur_q.c), qx_q, W);
            kp_y_o        <= refine(int'(cur_q.r), qy_q, H);
            kp_value_o    <= cur_q.v;
            kp_polarity_o <= cur_q.pol;
            kp_step_o     <= cur_q.step;
            st_q          <= cur_q.eof ? RDone : RIdle;
          end
        end
        RDone: begin
          // After the frame's last keypoint has left.
          if (!kp_valid_o) begin
            frame_done_o <= 1'b1;
            if (twice_q) twice_q <= 1'b0;
            else st_q <= RIdle;
          end
        end
        default: st_q <= RIdle;
      endcase
    end
  end

  // The row below which this frame has nothing more to give: the oldest
  // keypoint still in the block, else the row being scanned.
  always_comb begin
    if (kp_valid_o) scan_row_o = kp_r_o;
    else if (st_q == RDiv || st_q == RHold) scan_row_o = cur_q.r;
    else if (st_q == RDone) scan_row_o = RowWk'(Hk - 1);
    else if (count_q != '0) scan_row_o = head.tok ? RowWk'(Hk - 1) : head.r;
    else scan_row_o = scan_row_q;
  end

  logic unused_cur;
  assign unused_cur = ^{cur_q.tok, cur_q.sx, cur_q.ux, cur_q.sy, cur_q.uy};

  if (K > 3) begin : g_bad_k
    $fatal(1, "sift_detect: K %0d is not an octave 0..3 (REQ-DOG-1)", K);
  end
  if (FifoDepth < 4 || (FifoDepth & (FifoDepth - 1)) != 0) begin : g_bad_depth
    $fatal(1, "sift_detect: FifoDepth %0d is not a power of two >= 4", FifoDepth);
  end
  if (W > 2048 || H > 2048) begin : g_bad_size
    $fatal(1, "sift_detect: W %0d, H %0d above 2048 (REQ-SYS-1)", W, H);
  end

endmodule
