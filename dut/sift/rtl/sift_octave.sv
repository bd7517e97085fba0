// One octave of the keypoint core (dut/sift/README.md, "The keypoint
// core"): the detector, the credit rule, the admission queue, the window
// rings of G[k][1..3], the copier, NE engines and the reorder store that
// gives the octave's records, in the detector's order, to the merger.
//
// Order: the queue keeps the detector's (r, c, i) order; the copier gives
// each keypoint it posts to an engine the next sequence number; each
// result is written into its sequence number's entry of the reorder store
// as soon as it is done, and the store is read in sequence order, so
// records leave in the detector's order whatever the engines' timing and
// no engine waits for another.  A frame's end is a marker through the
// same queue and sequence, so the store gives the frame's records and then
// its END.  lb_o is the emission line below which no later record of the
// current frame can fall: the row of the oldest keypoint not yet read
// from the store, else the detector's scan row.
module sift_octave #(
  parameter int unsigned W = 2048,
  parameter int unsigned H = 1088,
  parameter int unsigned K = 0,
  parameter int unsigned NE = 2,
  parameter int unsigned NR = 44,
  parameter int unsigned QDepth = 128,
  parameter int unsigned ResDepth = 512,
  localparam int unsigned Wk = W >> K,
  localparam int unsigned Hk = H >> K,
  localparam int unsigned ColWk = $clog2(Wk),
  localparam int unsigned RowWk = $clog2(Hk),
  localparam int unsigned SlotW = $clog2(NR),
  localparam int unsigned ResW = 2 + sift_core_pkg::KeyW + 12 + 1800
) (
  input  logic                      clk_i,
  input  logic                      rst_ni,
  // the octave's layer streams: G[k][0..5] with D[k][i-1] beside G[k][i]
  input  logic [5:0]                l_valid_i,
  input  logic [5:0][11:0]          l_gauss_i,
  input  logic [4:0][12:0]          l_dog_i,
  input  logic [5:0][RowWk-1:0]     l_row_i,
  input  logic [5:0][ColWk-1:0]     l_col_i,
  input  logic [11:0]               contrast_i,
  // result FIFO head: {end, dropped, key E, score, record}
  output logic                      res_valid_o,
  input  logic                      res_pop_i,
  output logic [ResW-1:0]           res_data_o,
  output logic [sift_core_pkg::KeyW-1:0] lb_o,
  // status
  output logic [31:0]               dropped_o,    // credit rule (saturating)
  output logic [31:0]               lost_o,       // windows overwritten before their copy
  output logic [15:0]               det_overflow_o,
  output logic [31:0]               busy_o        // engine-cycles busy (utilisation, saturating)
);

  import sift_core_pkg::*;

  // Sequence numbers posted and not yet read; two record entries each.
  localparam int unsigned IfDepth = ResDepth / 2;
  localparam int unsigned SeqW = $clog2(IfDepth);
  localparam int unsigned RefillK = (NE * (W << K) * CopyShareQ3) >> 3;
  localparam int unsigned DepthK = DepthRows * RefillK;
  localparam int unsigned EngW = (NE > 1) ? $clog2(NE) : 1;

  // ---- detector ----
  logic det_valid, det_ready, det_pol, det_done;
  logic [1:0] det_layer;
  logic [RowWk-1:0] det_r, det_scan;
  logic [ColWk-1:0] det_c;
  logic [10:0] det_x, det_y;
  logic signed [12:0] det_v;
  logic signed [1:0] det_step;

  sift_detect #(
    .W(W),
    .H(H),
    .K(K)
  ) u_detect (
    .clk_i,
    .rst_ni,
    .d_valid_i    (l_valid_i[5:1]),
    .d_data_i     (l_dog_i),
    .d_row_i      (l_row_i[5:1]),
    .d_col_i      (l_col_i[5:1]),
    .contrast_i,
    .kp_valid_o   (det_valid),
    .kp_ready_i   (det_ready),
    .kp_layer_o   (det_layer),
    .kp_r_o       (det_r),
    .kp_c_o       (det_c),
    .kp_x_o       (det_x),
    .kp_y_o       (det_y),
    .kp_value_o   (det_v),
    .kp_polarity_o(det_pol),
    .kp_step_o    (det_step),
    .scan_row_o   (det_scan),
    .frame_done_o (det_done),
    .overflow_o   (det_overflow_o)
  );

  // ---- frames of the detector ----
  // det_frm_q names the frame the detector works on, as the rings name
  // their frames (each counts frame starts from reset).  open_q: the
  // detector is inside a frame (from its D[k][4] start to frame_done).
  logic [1:0] det_frm_q;
  logic open_q, dropped_frm_q, fin_req_q;
  logic d4_sof;
  assign d4_sof = l_valid_i[5] && l_row_i[5] == '0 && l_col_i[5] == '0;

  // ---- credit rule ----
  logic [CreditW-1:0] credit_q;
  logic [RowWk-1:0]   crow_q;
  logic [CreditW+RowWk-1:0] refilled;
  logic [CreditW-1:0] credit_now;
  logic [CostW-1:0]   kp_cost;
  logic [1:0]         det_step1;
  assign det_step1  = 2'(det_step + 2'sd1);
  assign kp_cost    = cost(det_layer, det_step1);
  assign refilled   = (CreditW + RowWk)'(credit_q)
                    + (CreditW + RowWk)'(det_r - crow_q) * (CreditW + RowWk)'(RefillK);
  assign credit_now = (refilled > (CreditW + RowWk)'(DepthK)) ? CreditW'(DepthK)
                                                              : CreditW'(refilled);

  // ---- admission queue ----
  typedef struct packed {
    logic             fin;      // frame end marker
    logic             dropped;  // with fin: the frame dropped keypoints
    logic [1:0]       frm;
    logic [1:0]       layer;
    logic [1:0]       step1;
    logic [RowWk-1:0] r;
    logic [ColWk-1:0] c;
    logic [10:0]      x;
    logic [10:0]      y;
    logic [11:0]      score;
    logic             pol;
  } kp_t;
  localparam int unsigned KpW = $bits(kp_t);

  kp_t q_in, q_head;
  logic q_push, q_full, q_pop, q_valid;
  logic [$clog2(QDepth+1)-1:0] q_count;

  logic take;       // a candidate leaves the detector this cycle
  logic admit;      // and enters the queue
  logic fin_now;    // a frame end enters the queue this cycle
  assign det_ready = !q_full && !fin_now;
  assign take      = det_valid && det_ready;
  assign admit     = take && (CreditW'(kp_cost) <= credit_now);
  // A frame end waits in fin_req_q while the queue is full.
  assign fin_now   = fin_req_q && !q_full;

  always_comb begin
    q_in         = '0;
    q_in.frm     = det_frm_q;
    q_in.layer   = det_layer;
    q_in.step1   = det_step1;
    q_in.r       = det_r;
    q_in.c       = det_c;
    q_in.x       = det_x;
    q_in.y       = det_y;
    q_in.score   = 12'(det_v[12] ? -det_v : det_v);
    q_in.pol     = det_pol;
    if (fin_now) begin
      q_in         = '0;
      q_in.fin     = 1'b1;
      q_in.frm     = det_frm_q;
      q_in.dropped = dropped_frm_q;
    end
  end
  assign q_push = fin_now || admit;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      det_frm_q     <= '0;
      open_q        <= 1'b0;
      dropped_frm_q <= 1'b0;
      fin_req_q     <= 1'b0;
      credit_q      <= CreditW'(DepthK);
      crow_q        <= '0;
      dropped_o     <= '0;
    end else begin
      if (take) begin
        crow_q <= det_r;
        credit_q <= admit ? credit_now - CreditW'(kp_cost) : credit_now;
        if (!admit) begin
          dropped_frm_q <= 1'b1;
          if (dropped_o != '1) dropped_o <= dropped_o + 1'b1;
        end
      end
      if (det_done) fin_req_q <= 1'b1;
      if (fin_now) begin
        det_frm_q     <= det_frm_q + 1'b1;
        dropped_frm_q <= 1'b0;
        fin_req_q     <= 1'b0;
        credit_q      <= CreditW'(DepthK);
        crow_q        <= '0;
        open_q        <= 1'b0;
      end
      // The detector's next frame (a frame without candidates still ends
      // with frame_done).
      if (d4_sof) open_q <= 1'b1;
    end
  end

  sift_fifo #(
    .Width(KpW),
    .Depth(QDepth)
  ) u_queue (
    .clk_i,
    .rst_ni,
    .push_i (q_push),
    .wdata_i(q_in),
    .full_o (q_full),
    .pop_i  (q_pop),
    .rdata_o(q_head),
    .valid_o(q_valid),
    .count_o(q_count)
  );

  // ---- window rings of G[k][1..3] ----
  logic [3:1] w_complete, w_lost;
  logic [3:1][SlotW-1:0] w_base;
  logic [3:1][NR-1:0][11:0] w_rdata;
  logic [ColWk-1:0] rd_col;
  logic             rd_en;
  for (genvar i = 1; i <= 3; i++) begin : g_win
    sift_window #(
      .Wk(Wk),
      .Hk(Hk),
      .NR(NR)
    ) u_win (
      .clk_i,
      .rst_ni,
      .s_valid_i   (l_valid_i[i]),
      .s_data_i    (l_gauss_i[i]),
      .s_row_i     (l_row_i[i]),
      .s_col_i     (l_col_i[i]),
      .q_frm_i     (q_head.frm),
      .q_row_i     (q_head.r),
      .q_margin_i  (5'(sift_kp_pkg::margin(i))),
      .q_complete_o(w_complete[i]),
      .q_lost_o    (w_lost[i]),
      .q_base_o    (w_base[i]),
      .re_i        (rd_en && q_head.layer == 2'(i)),
      .raddr_i     (rd_col),
      .rdata_o     (w_rdata[i])
    );
  end

  // ---- engines ----
  logic [NE-1:0] e_load_ready, e_load_slot, e_we, e_job, e_res_valid, e_res_ready;
  logic [NE-1:0] e_res_second, e_res_last, e_busy;
  logic [NE-1:0][SeqW-1:0] e_res_tag;
  logic [NE-1:0][7:0] e_res_theta;
  logic [NE-1:0][135:0][12:0] e_res_desc;
  logic [NR-1:0][11:0] win_data;
  logic [5:0] win_col;
  logic [SlotW-1:0] job_base;

  for (genvar e = 0; e < NE; e++) begin : g_eng
    sift_engine #(
      .NR(NR),
      .TagW(SeqW)
    ) u_engine (
      .clk_i,
      .rst_ni,
      .load_ready_o(e_load_ready[e]),
      .load_slot_o (e_load_slot[e]),
      .win_we_i    (e_we[e]),
      .win_col_i   (win_col),
      .win_data_i  (win_data),
      .job_valid_i (e_job[e]),
      .job_base_i  (job_base),
      .job_layer_i (q_head.layer),
      .job_step_i  (q_head.step1),
      .job_tag_i   (seq_q),
      .res_valid_o (e_res_valid[e]),
      .res_ready_i (e_res_ready[e]),
      .res_tag_o   (e_res_tag[e]),
      .res_theta_o (e_res_theta[e]),
      .res_second_o(e_res_second[e]),
      .res_last_o  (e_res_last[e]),
      .res_desc_o  (e_res_desc[e]),
      .busy_o      (e_busy[e])
    );
  end
  logic unused_eng;
  assign unused_eng = ^e_load_slot;

  // Utilisation: the engines busy this cycle, summed over cycles.
  logic [EngW:0] n_busy;
  always_comb begin
    n_busy = '0;
    for (int e = 0; e < NE; e++) n_busy += (EngW + 1)'(e_busy[e]);
  end
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) busy_o <= '0;
    else if (busy_o <= 32'hFFFF_FFFF - 32'(n_busy)) busy_o <= busy_o + 32'(n_busy);
    else busy_o <= '1;
  end

  // ---- copier ----
  // IDLE: the head is a frame end (a sequence number, no engine), lost
  // (counted, dropped), or complete with an engine free: COPY reads the 37
  // patch columns, one a clock, each written into the engine the cycle
  // after (the ring's read register); then the job is posted.
  typedef enum logic [1:0] {
    CIdle,
    CCopy,
    CLast,
    CPost
  } cst_e;
  cst_e cst_q;
  logic [5:0] ccol_q;         // column being read
  logic       cwe_q;          // the ring's output holds column ccol_q - 1
  logic [EngW-1:0] ceng_q;
  logic [SeqW-1:0] seq_q;
  logic inflight_full;
  logic lost_frm_q;  // a window of this frame was lost (the END says so)

  logic [2:0] hl;  // head layer one-hot into the ring outputs
  assign hl = 3'(1) << (q_head.layer - 2'd1);
  always_comb begin
    win_data = '0;
    for (int i = 1; i <= 3; i++) if (hl[i-1]) win_data = w_rdata[i];
  end
  logic head_complete, head_lost;
  logic [SlotW-1:0] head_base;
  always_comb begin
    head_complete = 1'b0;
    head_lost     = 1'b0;
    head_base     = '0;
    for (int i = 1; i <= 3; i++) begin
      if (hl[i-1]) begin
        head_complete = w_complete[i];
        head_lost     = w_lost[i];
        head_base     = w_base[i];
      end
    end
  end
  assign job_base = head_base;

  logic free_any;
  logic [EngW-1:0] free_eng;
  always_comb begin
    free_any = 1'b0;
    free_eng = '0;
    for (int e = NE - 1; e >= 0; e--) begin
      if (e_load_ready[e]) begin
        free_any = 1'b1;
        free_eng = EngW'(e);
      end
    end
  end

  // Patch column j is octave column c - 18 + j, clamped: columns outside the
  // layer are never read by the engine (the margins keep the used window
  // inside), so any value may stand there.
  logic [ColWk:0] col_sum;  // c + j, Half above the patch column's octave column
  assign col_sum = (ColWk + 1)'(q_head.c) + (ColWk + 1)'(ccol_q);
  assign rd_col = (col_sum < (ColWk + 1)'(Half)) ? '0
                : (col_sum - (ColWk + 1)'(Half) > (ColWk + 1)'(Wk - 1)) ? ColWk'(Wk - 1)
                : ColWk'(col_sum - (ColWk + 1)'(Half));
  assign rd_en  = cst_q == CCopy;

  assign win_col = ccol_q - 6'd1;
  always_comb begin
    e_we  = '0;
    e_job = '0;
    if (cwe_q) e_we[ceng_q] = 1'b1;
    if (cst_q == CPost && !head_lost) e_job[ceng_q] = 1'b1;
  end

  // In-flight table: what the record needs besides the engine's result.
  kp_t inflight_q[IfDepth];
  logic post_fin, post_job;
  assign post_fin = cst_q == CIdle && q_valid && q_head.fin && !inflight_full;
  assign post_job = cst_q == CPost && !head_lost;
  assign q_pop = post_fin || (cst_q == CPost)
              || (cst_q == CIdle && q_valid && !q_head.fin && head_lost);

  kp_t q_post;
  always_comb begin
    q_post = q_head;
    if (q_head.fin) q_post.dropped = q_head.dropped || lost_frm_q;
  end
  always_ff @(posedge clk_i) begin
    if (post_fin || post_job) inflight_q[seq_q] <= q_post;
  end

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      cst_q  <= CIdle;
      ccol_q <= '0;
      cwe_q  <= 1'b0;
      ceng_q <= '0;
      lost_o <= '0;
      lost_frm_q <= 1'b0;
    end else begin
      cwe_q <= 1'b0;
      unique case (cst_q)
        CIdle: begin
          if (post_fin) begin
            lost_frm_q <= 1'b0;
          end else if (q_valid && !q_head.fin) begin
            if (head_lost) begin
              if (lost_o != '1) lost_o <= lost_o + 1'b1;
              lost_frm_q <= 1'b1;
            end else if (head_complete && free_any && !inflight_full) begin
              cst_q  <= CCopy;
              ceng_q <= free_eng;
              ccol_q <= '0;
            end
          end
        end
        CCopy: begin
          cwe_q  <= 1'b1;
          ccol_q <= ccol_q + 1'b1;
          if (ccol_q == 6'(Patch - 1)) cst_q <= CLast;
        end
        CLast: cst_q <= CPost;  // the last column is written this cycle
        default: begin  // CPost: the window is whole; the job leaves
          cst_q <= CIdle;
          if (head_lost) begin
            if (lost_o != '1) lost_o <= lost_o + 1'b1;
            lost_frm_q <= 1'b1;
          end
        end
      endcase
    end
  end

  // ---- results into the reorder store ----
  // One result a cycle, the lowest engine first; its entry is reserved, so
  // it is taken the cycle it is offered.
  logic res_any;
  logic [EngW-1:0] res_eng;
  always_comb begin
    res_any = 1'b0;
    res_eng = '0;
    for (int e = NE - 1; e >= 0; e--) begin
      if (e_res_valid[e]) begin
        res_any = 1'b1;
        res_eng = EngW'(e);
      end
    end
  end
  always_comb begin
    e_res_ready = '0;
    if (res_any) e_res_ready[res_eng] = 1'b1;
  end

  kp_t meta;  // the in-flight entry of the result taken
  assign meta = inflight_q[e_res_tag[res_eng]];
  localparam int unsigned DataW = KeyW + 12 + 1800;
  logic [1799:0] record;
  logic [KeyW-1:0] key;
  assign key = KeyW'((KeyW'(meta.r) + KeyW'(EmitLag)) << K);
  always_comb begin
    record = '0;
    record[1767:0] = e_res_desc[res_eng];
    record[1778:1768] = meta.x;
    record[1789:1779] = meta.y;
    record[1791:1790] = 2'(K);
    record[1796:1792] = e_res_theta[res_eng][7:3];
    record[1797] = meta.pol;
    record[1798] = 1'b0;  // the matcher completes it from the EOF (REQ-KPS-4)
    record[1799] = e_res_second[res_eng];
  end

  logic [SeqW-1:0] rd_seq;
  logic pending, r_head, r_next;
  kp_t cur;  // the in-flight entry being read
  assign cur = inflight_q[rd_seq];

  sift_reorder #(
    .Slots(IfDepth),
    .DataW(DataW)
  ) u_results (
    .clk_i,
    .rst_ni,
    .seq_o       (seq_q),
    .full_o      (inflight_full),
    .post_i      (post_fin || post_job),
    .post_fin_i  (post_fin),
    .wr_valid_i  (res_any),
    .wr_seq_i    (e_res_tag[res_eng]),
    .wr_half_i   (e_res_second[res_eng]),
    .wr_last_i   (e_res_last[res_eng]),
    .wr_data_i   ({key, meta.score, record}),
    .rd_seq_o    (rd_seq),
    .pending_o   (pending),
    .rd_fin_i    (cur.fin),
    .rd_dropped_i(cur.dropped),
    .head_valid_o(r_head),
    .head_next_o (r_next),
    .pop_i       (res_pop_i),
    .head_data_o (res_data_o)
  );
  assign res_valid_o = r_head;

  logic unused_counts;
  assign unused_counts = ^{cur.layer, cur.step1, cur.c, cur.frm, cur.x, cur.y, cur.score, cur.pol,
                           meta.fin, meta.dropped, meta.layer, meta.step1, meta.c, meta.frm};
  // G[k][0], G[k][4], G[k][5] have no window (no detection layer) and the
  // detector takes D[k][j] with the positions of G[k][j+1].
  logic unused_layers;
  assign unused_layers = ^{l_valid_i[0], l_gauss_i[0], l_gauss_i[5:4], l_row_i[0], l_col_i[0]};

  // ---- lower bound of later keys ----
  // Oldest first: a record in the store's head (the merger reads its key)
  // or ready to enter it (bound 0, the merger waits a cycle), a keypoint in
  // flight, one queued (0 while it is still in the queue's RAM), the
  // detector's scan row.
  logic [RowWk-1:0] lb_row;
  logic lb_inf, lb_zero;
  always_comb begin
    lb_inf  = 1'b0;
    lb_zero = 1'b0;
    lb_row  = '0;
    if (r_head || r_next) begin
      lb_zero = 1'b1;
    end else if (pending) begin
      lb_inf = cur.fin;
      lb_row = cur.r;
    end else if (q_count != '0) begin
      lb_zero = !q_valid;
      lb_inf  = q_valid && q_head.fin;
      lb_row  = q_head.r;
    end else if (open_q) begin
      lb_row = det_scan;
    end
  end
  assign lb_o = lb_zero ? '0 : lb_inf ? '1 : KeyW'((KeyW'(lb_row) + KeyW'(EmitLag)) << K);

endmodule
