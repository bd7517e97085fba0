// The orientation and descriptor engine (dut/SPEC.md REQ-ORI-1..5,
// REQ-DESC-1..4): one keypoint at a time from a 37 x 37 patch of its
// Gaussian layer, dominant orientation, optional second orientation, and a
// 136 x 13-bit descriptor for each.
//
// Window storage: two slots (ping-pong: the loader fills one while the
// engine reads the other) in one RAM of 2 x 37 words, a word one patch column
// of all NR banks (NR x 12 bits): a load beat is one word, written as it comes
// (no rotation on the write side); the job's base names the bank of patch row
// 0, so patch row p is the word's bank (base + p) mod NR.
//
// Window columns: a pass walks its disc column by column (the ROM's order),
// so a sample's four neighbours lie in three columns, x - 1, x and x + 1.
// The engine reads one word a clock, column x + 1, and keeps the two before
// it in registers, shifted when the walk enters a new column; two warm-up
// words of weight 0 ahead of each pass load the first column's left
// neighbours.  One read port, no column multiplexers: the RAM is a plain
// simple dual-port memory.
//
// A job, with fixed clocks whatever the data (sift_pkg::engine_cycles):
//  1. the orientation pass over the window's orientation section of the ROM
//     (NOri words: the disc Ro), one gradient sample a clock, into sift_ori;
//     its post-processing gives theta_k, has2, theta_2;
//  2. a descriptor pass over its descriptor section (NDesc words: the disc
//     R) with theta_k into sift_desc; sift_norm reads the finished pass's
//     accumulator buffer and normalises while
//  3. (has2) a second descriptor pass runs with theta_2, reusing the window;
//  4. the slot is freed and the next job starts while sift_norm finishes the
//     last descriptor.
//
// The sample pipeline: 0 ROM read (registered), 1 row banks, column x + 1's
// read, 2 the three columns and four row selects, 3 gx, gy,
// 4 gx^2 + gy^2 (and atan2q starts), 5..17 isqrt (13 stages), 18 m, theta and
// the ROM word's weights meet at sift_ori or sift_desc.
module sift_engine #(
  parameter int unsigned NR = 44,
  parameter int unsigned TagW = 16,
  localparam int unsigned BankW = $clog2(NR)
) (
  input  logic                 clk_i,
  input  logic                 rst_ni,
  // Window load into slot load_slot_o.
  output logic                 load_ready_o,
  output logic                 load_slot_o,
  input  logic                 win_we_i,
  input  logic [5:0]           win_col_i,
  input  logic [NR-1:0][11:0]  win_data_i,
  // Job: the slot just loaded is full.
  input  logic                 job_valid_i,
  input  logic [BankW-1:0]     job_base_i,
  input  logic [1:0]           job_layer_i,
  input  logic [1:0]           job_step_i,
  input  logic [TagW-1:0]      job_tag_i,
  // Results.
  output logic                 res_valid_o,
  input  logic                 res_ready_i,
  output logic [TagW-1:0]      res_tag_o,
  output logic [7:0]           res_theta_o,
  output logic                 res_second_o,
  output logic                 res_last_o,
  output logic [135:0][12:0]   res_desc_o,
  output logic                 busy_o
);

  import sift_pkg::*;

  localparam int unsigned MW = 13;  // m <= isqrt(2 * 4080^2) = 5770
  localparam int unsigned AccW = 41;  // REQ-DESC-3 bins, < 2^41
  localparam int unsigned MetaW = TagW + 10;
  localparam int unsigned GLat = 5 + IsqrtLat;  // issue to m, theta (see the header)

  // ---------------------------------------------------------------------------
  // Slots and jobs.
  logic [1:0] full_q;
  logic wr_slot_q, rd_slot_q;
  logic [BankW-1:0] base_q  [2];
  logic [3:0]       win_q   [2];  // window index 3 (layer - 1) + step
  logic [TagW-1:0]  tag_q   [2];

  logic             free_slot;  // the running job releases its slot
  logic             cur_slot_q;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      full_q    <= '0;
      wr_slot_q <= 1'b0;
      for (int s = 0; s < 2; s++) begin
        base_q[s] <= '0;
        win_q[s]  <= '0;
        tag_q[s]  <= '0;
      end
    end else begin
      if (free_slot) full_q[cur_slot_q] <= 1'b0;
      if (job_valid_i && !full_q[wr_slot_q]) begin
        full_q[wr_slot_q] <= 1'b1;
        base_q[wr_slot_q] <= job_base_i;
        win_q[wr_slot_q]  <= 4'(3 * (int'(job_layer_i) - 1) + int'(job_step_i));
        tag_q[wr_slot_q]  <= job_tag_i;
        wr_slot_q         <= !wr_slot_q;
      end
    end
  end

  assign load_ready_o = !full_q[wr_slot_q];
  assign load_slot_o  = wr_slot_q;

  // Window memory: datapath only, no reset (a job reads only what was loaded).
  localparam int unsigned WinWords = 2 * PatchN;
  localparam int unsigned WinAW = $clog2(WinWords);
  localparam int unsigned ColW = NR * GW;

  function automatic logic [WinAW-1:0] win_addr(input logic slot, input logic [5:0] col);
    return WinAW'(col) + (slot ? WinAW'(PatchN) : WinAW'(0));
  endfunction

  logic [ColW-1:0] mem_q[WinWords];
  always_ff @(posedge clk_i) begin
    if (win_we_i && (win_col_i < 6'(PatchN))) mem_q[win_addr(wr_slot_q, win_col_i)] <= win_data_i;
  end

  // ---------------------------------------------------------------------------
  // Control.
  typedef enum logic [2:0] {
    Idle,
    OriRun,
    OriWait,
    DescRun,
    DescWait
  } state_e;
  state_e state_q;
  logic [9:0]       cnt_q;
  logic             pass2_q;   // the running descriptor pass is the second
  logic [BankW-1:0] cur_base_q;
  logic [3:0]       cur_win_q;
  logic [TagW-1:0]  cur_tag_q;
  logic [7:0]       theta_q;   // theta of the running descriptor pass
  logic             has2_q;
  logic [7:0]       theta2_q;

  logic [9:0] n_ori, n_desc;
  assign n_ori  = win_n_ori(cur_win_q);  // with the pass's warm-up words
  assign n_desc = win_n_desc(cur_win_q);

  logic issue, issue_last;
  assign issue      = (state_q == OriRun) || (state_q == DescRun);
  assign issue_last = issue && (cnt_q == ((state_q == OriRun) ? n_ori : n_desc) - 10'd1);

  logic ori_clear, ori_start, ori_done;
  logic [7:0] ori_theta_k, ori_theta2;
  logic ori_has2;
  logic desc_clear, desc_done;
  logic norm_ready;
  logic [AccW-1:0] desc_s;
  logic [1:0][5:0] desc_rd_ent;
  logic [1:0][3:0][AccW-1:0] desc_rd_h;

  assign ori_clear = (state_q == Idle) && full_q[rd_slot_q];

  // desc_done is a pulse; a hand-over delayed by a busy normaliser keeps it.
  logic desc_held_q;
  logic desc_fin;
  assign desc_fin   = desc_done || desc_held_q;
  assign desc_clear = (state_q == DescWait) && desc_fin && norm_ready;
  assign free_slot  = desc_clear && (pass2_q || !has2_q);

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      state_q     <= Idle;
      cnt_q       <= '0;
      rd_slot_q   <= 1'b0;
      cur_slot_q  <= 1'b0;
      cur_base_q  <= '0;
      cur_win_q   <= '0;
      cur_tag_q   <= '0;
      pass2_q     <= 1'b0;
      theta_q     <= '0;
      has2_q      <= 1'b0;
      theta2_q    <= '0;
      desc_held_q <= 1'b0;
    end else begin
      unique case (state_q)
        Idle: begin
          if (full_q[rd_slot_q]) begin
            cur_slot_q <= rd_slot_q;
            cur_base_q <= base_q[rd_slot_q];
            cur_win_q  <= win_q[rd_slot_q];
            cur_tag_q  <= tag_q[rd_slot_q];
            rd_slot_q  <= !rd_slot_q;
            cnt_q      <= '0;
            state_q    <= OriRun;
          end
        end
        OriRun: begin
          cnt_q <= cnt_q + 10'd1;
          if (issue_last) state_q <= OriWait;
        end
        OriWait: begin
          if (ori_done) begin
            theta_q  <= ori_theta_k;
            has2_q   <= ori_has2;
            theta2_q <= ori_theta2;
            pass2_q  <= 1'b0;
            cnt_q    <= '0;
            state_q  <= DescRun;
          end
        end
        DescRun: begin
          cnt_q <= cnt_q + 10'd1;
          if (issue_last) state_q <= DescWait;
        end
        default: begin  // DescWait
          if (desc_done && !norm_ready) desc_held_q <= 1'b1;
          if (desc_clear) begin
            desc_held_q <= 1'b0;
            if (has2_q && !pass2_q) begin
              pass2_q <= 1'b1;
              theta_q <= theta2_q;
              cnt_q   <= '0;
              state_q <= DescRun;
            end else begin
              state_q <= Idle;
            end
          end
        end
      endcase
    end
  end

  // ---------------------------------------------------------------------------
  // Sample pipeline.
  // Stage 0 -> 1: the walk (gen_sift_pkg.walk), the next offset from the
  // last: down the column to its height, then the next column from its top.
  // A pass starts two columns left of its disc (the warm-ups, height 0).
  logic [4:0] rad;
  assign rad = (state_q == OriRun) ? win_r_ori(cur_win_q) : win_r_desc(cur_win_q);

  logic signed [5:0] gdx_q, gdy_q;  // the next sample's offset
  logic [4:0] gh_q;  // and its column's height
  logic signed [5:0] cdx, cdy, ndx;
  logic [4:0] ch, nadx, nh;
  assign cdx  = (cnt_q == '0) ? -signed'(6'(rad)) - 6'sd2 : gdx_q;
  assign cdy  = (cnt_q == '0) ? 6'sd0 : gdy_q;
  assign ch   = (cnt_q == '0) ? 5'd0 : gh_q;
  assign ndx  = cdx + 6'sd1;
  assign nadx = ndx[5] ? 5'(-ndx) : 5'(ndx);
  assign nh   = disc_h(rad, nadx);  // 0 beyond the disc

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      gdx_q <= '0;
      gdy_q <= '0;
      gh_q  <= '0;
    end else if (issue) begin
      if (cdy == signed'(6'(ch))) begin
        gdx_q <= ndx;
        gdy_q <= -signed'(6'(nh));
        gh_q  <= nh;
      end else begin
        gdy_q <= cdy + 6'sd1;
      end
    end
  end

  logic signed [5:0] dy1_q, dx1_q;
  logic z1_q;  // a warm-up: weight 0
  always_ff @(posedge clk_i) begin
    dy1_q <= cdy;
    dx1_q <= cdx;
    z1_q  <= cdx < -signed'(6'(rad));
  end
  logic signed [5:0] dy1, dx1;
  assign dy1 = dy1_q;
  assign dx1 = dx1_q;

  // Stage 1 -> 2: the weights and ring by rho^2 (a registered table read).
  logic [8:0]  rho2;
  logic [17:0] rings;
  assign rho2  = 9'(dx1 * dx1) + 9'(dy1 * dy1);
  assign rings = win_rings(cur_win_q);
  logic [15:0] wts2_q;
  logic [1:0]  ring2_q;
  logic        z2_q;
  always_ff @(posedge clk_i) begin
    wts2_q  <= win_wts(WtsAW'(WtsStride * int'(cur_win_q)) + WtsAW'(rho2));
    ring2_q <= (rho2 <= rings[8:0]) ? 2'd0 : (rho2 <= rings[17:9]) ? 2'd1 : 2'd2;
    z2_q    <= z1_q;
  end

  // Stage 1 -> 2: banks of rows y - 1, y, y + 1, column x + 1's read, and
  // whether the walk entered a new column.
  // (base + p) mod NR with base < NR and p < 37 <= NR: one conditional subtraction.
  function automatic logic [BankW-1:0] bank_of(input logic [BankW-1:0] base, input int p);
    int s;
    s = int'(base) + p;
    if (s >= int'(NR)) s = s - int'(NR);
    return BankW'(s);
  endfunction

  logic [BankW-1:0] bm2_q, b02_q, bp2_q;
  logic signed [5:0] dx_prev_q;
  logic new_col2_q;
  logic [ColW-1:0] wcp2_q;  // column x + 1
  always_ff @(posedge clk_i) begin
    bm2_q      <= bank_of(cur_base_q, int'(PatchC) + int'(dy1) - 1);
    b02_q      <= bank_of(cur_base_q, int'(PatchC) + int'(dy1));
    bp2_q      <= bank_of(cur_base_q, int'(PatchC) + int'(dy1) + 1);
    dx_prev_q  <= dx1;
    new_col2_q <= dx1 != dx_prev_q;
    wcp2_q     <= mem_q[win_addr(cur_slot_q, 6'(int'(PatchC) + int'(dx1) + 1))];
  end

  // Stage 2 -> 3: the columns x - 1 and x (shifted in on a new column) and
  // the four window values.
  logic [ColW-1:0] wcm_q, wc0_q, wcp_q;  // columns x - 1, x, x + 1 of the last sample
  logic [ColW-1:0] wcm2, wc02;
  assign wcm2 = new_col2_q ? wc0_q : wcm_q;
  assign wc02 = new_col2_q ? wcp_q : wc0_q;

  logic [GW-1:0] lxm3_q, lxp3_q, lym3_q, lyp3_q;
  always_ff @(posedge clk_i) begin
    wcm_q  <= wcm2;
    wc0_q  <= wc02;
    wcp_q  <= wcp2_q;
    lxm3_q <= wcm2[b02_q*GW +: GW];
    lxp3_q <= wcp2_q[b02_q*GW +: GW];
    lym3_q <= wc02[bm2_q*GW +: GW];
    lyp3_q <= wc02[bp2_q*GW +: GW];
  end

  // Stage 3 -> 4: the gradient (REQ-ORI-1).
  logic signed [MW-1:0] gx4_q, gy4_q;
  always_ff @(posedge clk_i) begin
    gx4_q <= signed'(MW'(lxp3_q)) - signed'(MW'(lxm3_q));
    gy4_q <= signed'(MW'(lyp3_q)) - signed'(MW'(lym3_q));
  end

  // Stage 4 -> 5: gx^2 + gy^2 <= 2 * 4095^2 < 2^26.
  logic [25:0] sq5_q;
  always_ff @(posedge clk_i) begin
    sq5_q <= 26'(gx4_q * gx4_q) + 26'(gy4_q * gy4_q);
  end

  logic [MW-1:0] m_g;
  sift_isqrt #(
    .InW(26)
  ) u_isqrt (
    .clk_i,
    .n_i(sq5_q),
    .root_o(m_g)
  );

  logic [7:0] theta_a;  // stage 4 + AtanLat
  sift_atan2q #(
    .W(MW)
  ) u_atan (
    .clk_i,
    .y_i(gy4_q),
    .x_i(gx4_q),
    .theta_o(theta_a)
  );

  // theta from stage 4 + AtanLat to GLat.
  localparam int unsigned ThDly = GLat - 4 - AtanLat;
  logic [7:0] th_dly_q[ThDly];
  always_ff @(posedge clk_i) begin
    th_dly_q[0] <= theta_a;
    for (int k = 1; k < int'(ThDly); k++) th_dly_q[k] <= th_dly_q[k-1];
  end
  logic [7:0] theta_g;
  assign theta_g = th_dly_q[ThDly-1];

  // The sector angle phi = atan2q(dy, dx) (REQ-DESC-2), from stage 1 to 4.
  logic [7:0] phi_a;
  sift_atan2q #(
    .W(6)
  ) u_phi (
    .clk_i,
    .y_i(dy1),
    .x_i(dx1),
    .theta_o(phi_a)
  );

  // The weights and ring from stage 2, phi from stage 1 + AtanLat, to GLat.
  localparam int unsigned WDly = GLat - 2;
  localparam int unsigned PDly = GLat - 1 - AtanLat;
  logic [17:0] w_dly_q[WDly];  // {ring, wd, wo}
  logic [7:0]  p_dly_q[PDly];
  always_ff @(posedge clk_i) begin
    w_dly_q[0] <= z2_q ? '0 : {ring2_q, wts2_q[7:0], wts2_q[15:8]};
    for (int k = 1; k < int'(WDly); k++) w_dly_q[k] <= w_dly_q[k-1];
    p_dly_q[0] <= phi_a;
    for (int k = 1; k < int'(PDly); k++) p_dly_q[k] <= p_dly_q[k-1];
  end
  logic [17:0] w_g;
  logic [7:0]  phi_g;
  assign w_g   = w_dly_q[WDly-1];
  assign phi_g = p_dly_q[PDly-1];

  logic [GLat-1:0] v_dly_q, l_dly_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      v_dly_q <= '0;
      l_dly_q <= '0;
    end else begin
      v_dly_q <= {v_dly_q[GLat-2:0], issue};
      l_dly_q <= {l_dly_q[GLat-2:0], issue_last};
    end
  end
  logic v_g, l_g;
  assign v_g = v_dly_q[GLat-1];
  assign l_g = l_dly_q[GLat-1];

  // Which pass the samples at the pipeline's end belong to: a pass starts only
  // after the previous one has drained.
  logic ori_pass;
  assign ori_pass = (state_q == OriRun) || (state_q == OriWait);

  // ---------------------------------------------------------------------------
  // Orientation: H is final two clocks after its last sample leaves the pipeline.
  logic [1:0] ori_last_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      ori_last_q <= '0;
    end else begin
      ori_last_q <= {ori_last_q[0], l_g && ori_pass};
    end
  end
  assign ori_start = ori_last_q[1];

  sift_ori #(
    .MW(MW)
  ) u_ori (
    .clk_i,
    .rst_ni,
    .clear_i  (ori_clear),
    .valid_i  (v_g && ori_pass),
    .m_i      (m_g),
    .theta_i  (theta_g),
    .wo_i     (w_g[7:0]),
    .start_i  (ori_start),
    .done_o   (ori_done),
    .theta_k_o(ori_theta_k),
    .has2_o   (ori_has2),
    .theta2_o (ori_theta2)
  );

  sift_desc #(
    .MW(MW),
    .AccW(AccW)
  ) u_desc (
    .clk_i,
    .rst_ni,
    .clear_i  (desc_clear),
    .theta_k_i(theta_q),
    .valid_i  (v_g && !ori_pass),
    .last_i   (l_g),
    .m_i      (m_g),
    .theta_i  (theta_g),
    .ring_i   (w_g[17:16]),
    .wd_i     (w_g[15:8]),
    .phi_i    (phi_g),
    .done_o   (desc_done),
    .s_o      (desc_s),
    .rd_ent_i (desc_rd_ent),
    .rd_h_o   (desc_rd_h)
  );

  // ---------------------------------------------------------------------------
  // Normalisation and the result.
  logic [MetaW-1:0] meta, res_meta;
  assign meta = {cur_tag_q, theta_q, pass2_q, pass2_q || !has2_q};

  sift_norm #(
    .AccW(AccW),
    .MetaW(MetaW)
  ) u_norm (
    .clk_i,
    .rst_ni,
    .ready_o    (norm_ready),
    .start_i    (desc_clear),
    .s_i        (desc_s),
    .rd_ent_o   (desc_rd_ent),
    .rd_h_i     (desc_rd_h),
    .meta_i     (meta),
    .res_valid_o,
    .res_ready_i,
    .res_meta_o (res_meta),
    .res_desc_o
  );

  assign res_tag_o    = res_meta[MetaW-1 -: TagW];
  assign res_theta_o  = res_meta[9:2];
  assign res_second_o = res_meta[1];
  assign res_last_o   = res_meta[0];

  assign busy_o = (|full_q) || (state_q != Idle) || !norm_ready;


  initial begin
    if (NR < PatchN) $fatal(1, "sift_engine: NR must be at least 37 (the patch rows)");
  end

endmodule
