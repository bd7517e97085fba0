// Nearest-neighbour search of one query over the previous bank,
// REQ-MATCH-4..7.
//
// The bank is read as rows of P slots: row r holds slots r*P .. r*P+P-1,
// one per way (way w holds the slots j with j mod P = w), so one read of all
// P ways yields P candidates.  Each candidate goes through its own
// match_l1_dist; a registered tree of log2(P) merges then reduces the row
// to (d1, j1, d2), and a running merge combines the rows in slot order.
//
// Merging (d1, j1, d2) of a lower-slot group `lo` with a higher-slot group
// `hi` is exact for REQ-MATCH-5: the best is lo's when lo.d1 <= hi.d1 (a tie
// goes to the lower slot), and the second best is the smaller of the loser's
// d1 and the winner's d2 (so a tie gives d2 = d1).  Slots at or beyond
// prev_count, and an empty second best, carry DistInf = 2^21 - 1, which no
// real distance reaches (136 * 8191 < DistInf) and no threshold (18 bits)
// accepts.
//
// Timing, counted from the cycle q_valid_i & q_ready_o (cycle 0):
//   rows R = ceil(prev_count_i / P) are read in cycles 1..R,
//   res_valid_o rises in cycle R + L + 4 (L = match_l1_dist latency, 3 at
//   StageLevels 3), and q_ready_o is high again in that same cycle:
//   1 cycle to read, L to measure, 1 to reduce the row, 1 to merge it,
//   1 to decide.
// With prev_count_i = 0 no row is read and the result ("no match") comes in
// cycle 2.
//
// q_record_i is read during the whole search, not latched: the caller holds
// it from the accepting cycle until res_valid_o (match_kp_filter keeps the
// beat in its input register meanwhile).  prev_count_i and the
// configuration inputs are frame constants.
//
// Tmr = 1 (REQ-HARD-1): every reset flop (state, counters, the running
// best, the result registers, the match_l1_dist valid/side pipelines) is a
// prim_tmr_reg, its next state computed from the voted value; the row
// reduction register row_best_q and the distance adder trees are datapath
// and stay single (REQ-HARD-2).
module match_engine
  import match_pkg::*;
#(
  parameter int unsigned LimitMax = 4096,
  parameter int unsigned P = 1,
  parameter int unsigned StageLevels = 3,
  parameter bit          Tmr = 1'b0,
  localparam int unsigned CntW = $clog2(LimitMax + 1),
  localparam int unsigned SlotW = $clog2(LimitMax),
  localparam int unsigned Rows = LimitMax / P,
  localparam int unsigned RowW = (Rows > 1) ? $clog2(Rows) : 1
) (
  input  logic                 clk_i,
  input  logic                 rst_ni,
  // Query
  input  logic                 q_valid_i,
  output logic                 q_ready_o,
  input  record_t              q_record_i,
  input  logic [SlotW-1:0]     q_slot_i,
  // Frame constants
  input  logic [CntW-1:0]      prev_count_i,
  input  logic [17:0]          match_threshold_i,
  input  logic                 ratio_enable_i,
  input  logic [7:0]           ratio_q8_i,
  // Read port of the previous bank, data one cycle after rd_en_o
  output logic                 rd_en_o,
  output logic [RowW-1:0]      rd_row_o,
  input  record_t [P-1:0]      rd_data_i,
  // One result per query
  output logic                 res_valid_o,
  output logic                 res_match_o,
  output match_t               res_data_o,
  output logic [DistW-1:0]     res_d1_o,   // DistInf when prev_count_i = 0
  output logic [SlotW-1:0]     res_j1_o,
  output logic [DistW-1:0]     res_d2_o,   // DistInf: "none" (REQ-MATCH-5)
  output logic                 tmr_err_o
);

  localparam int unsigned DescBits = DescN * DescW;
  localparam int unsigned TreeLevels = $clog2(P);
  localparam logic [DistW-1:0] DistInf = '1;

  typedef struct packed {
    logic [DistW-1:0]  d1;
    logic [SlotW-1:0]  j1;
    logic [CoordW-1:0] x1;
    logic [CoordW-1:0] y1;
    logic [DistW-1:0]  d2;
  } best_t;

  function automatic best_t merge(best_t lo, best_t hi);
    best_t m;
    if (lo.d1 <= hi.d1) begin
      m    = lo;
      m.d2 = (lo.d2 < hi.d1) ? lo.d2 : hi.d1;
    end else begin
      m    = hi;
      m.d2 = (lo.d1 < hi.d2) ? lo.d1 : hi.d2;
    end
    return m;
  endfunction

  typedef enum logic [1:0] {
    StIdle,
    StRead,
    StWait
  } state_e;

  state_e state_q, state_d;
  logic [SlotW-1:0] slot_q, slot_d;
  logic [RowW-1:0] row_q, row_d;  // next row to read
  logic [RowW-1:0] last_row_q, last_row_d;
  logic [RowW-1:0] mrow_q, mrow_d;  // next row to merge
  best_t best_q, best_d;
  logic final_q, final_d;  // best_q holds the whole bank
  logic accept;

  assign q_ready_o = (state_q == StIdle);
  assign accept    = q_valid_i & q_ready_o;
  assign rd_en_o   = (state_q == StRead);
  assign rd_row_o  = row_q;

  // Index of the last row holding a slot, (prev_count - 1) / P; only used
  // when prev_count > 0.
  logic [CntW-1:0]  count_m1;
  logic [RowW-1:0]  last_row;
  assign count_m1 = prev_count_i - 1'b1;
  assign last_row = RowW'(count_m1[SlotW-1:0] >> TreeLevels);

  // Tags of the row in flight through the RAM read register.
  logic         iss_valid_q;
  logic [P-1:0] iss_ok_q;
  logic [P-1:0] iss_ok;
  logic [P-1:0] l1_tmr_err;

  for (genvar w = 0; w < P; w++) begin : g_ok
    assign iss_ok[w] = (CntW'(row_q) * CntW'(P) + CntW'(w)) < prev_count_i;
  end

  // Distances, one pipeline per way.
  localparam int unsigned SideW = 1 + 2 * CoordW;
  logic [P-1:0]       l1_valid;
  logic [DistW-1:0]   l1_dist [P];
  logic [SideW-1:0]   l1_side [P];

  logic unused_rec;
  assign unused_rec = ^{q_record_i[RecordW-1:YLsb+CoordW], count_m1[CntW-1]};

  for (genvar w = 0; w < P; w++) begin : g_way
    logic unused_way;
    assign unused_way = ^rd_data_i[w][RecordW-1:YLsb+CoordW];

    match_l1_dist #(
      .StageLevels(StageLevels),
      .SideW      (SideW),
      .Tmr        (Tmr)
    ) u_l1 (
      .clk_i,
      .rst_ni,
      .valid_i(iss_valid_q),
      .a_i    (q_record_i[DescBits-1:0]),
      .b_i    (rd_data_i[w][DescBits-1:0]),
      .side_i ({iss_ok_q[w], rec_x(rd_data_i[w]), rec_y(rd_data_i[w])}),
      .valid_o(l1_valid[w]),
      .dist_o (l1_dist[w]),
      .side_o (l1_side[w]),
      .tmr_err_o(l1_tmr_err[w])
    );
  end

  // In-row reduction: level 0 holds the P candidates, level l P >> l groups
  // of consecutive ways; left operands always hold the lower slots.
  for (genvar l = 0; l <= TreeLevels; l++) begin : g_tree
    localparam int unsigned N = P >> l;
    best_t node[N];
    for (genvar k = 0; k < N; k++) begin : g_node
      if (l == 0) begin : g_leaf
        logic ok;
        assign ok          = l1_side[k][SideW-1];
        assign node[k].d1  = ok ? l1_dist[k] : DistInf;
        assign node[k].j1  = SlotW'(k);
        assign node[k].x1  = l1_side[k][2*CoordW-1:CoordW];
        assign node[k].y1  = l1_side[k][CoordW-1:0];
        assign node[k].d2  = DistInf;
      end else begin : g_merge
        assign node[k] = merge(g_tree[l-1].node[2*k], g_tree[l-1].node[2*k+1]);
      end
    end
  end

  best_t row_best_q;  // registered row result, j1 = way
  logic  row_valid_q;

  always_ff @(posedge clk_i) begin
    row_best_q <= g_tree[TreeLevels].node[0];
  end

  // The running best: best_q holds slots 0 .. mrow_q * P - 1.
  best_t row_hi;
  always_comb begin
    row_hi    = row_best_q;
    row_hi.j1 = SlotW'(mrow_q) * SlotW'(P) + row_best_q.j1;
  end

  // REQ-MATCH-6/7 on the final best.
  logic is_match;
  logic [DistW+8-1:0] d1_x256, d2_xq;
  assign d1_x256 = {best_q.d1, 8'd0};
  assign d2_xq   = best_q.d2 * ratio_q8_i;
  assign is_match = (best_q.d1 <= DistW'(match_threshold_i)) &
                    (~ratio_enable_i | (best_q.d2 == DistInf) | (d1_x256 < d2_xq));

  logic res_valid_d, res_match_d;
  match_t res_data_d;
  logic [DistW-1:0] res_d1_d, res_d2_d;
  logic [SlotW-1:0] res_j1_d;

  always_comb begin
    state_d     = state_q;
    slot_d      = slot_q;
    row_d       = row_q;
    last_row_d  = last_row_q;
    mrow_d      = mrow_q;
    best_d      = best_q;
    final_d     = 1'b0;
    res_valid_d = 1'b0;
    res_match_d = res_match_o;
    res_data_d  = res_data_o;
    res_d1_d    = res_d1_o;
    res_j1_d    = res_j1_o;
    res_d2_d    = res_d2_o;

    unique case (state_q)
      StIdle: begin
        if (accept) begin
          slot_d      = q_slot_i;
          row_d       = '0;
          last_row_d  = last_row;
          mrow_d      = '0;
          best_d.d1   = DistInf;
          best_d.j1   = '0;
          best_d.x1   = '0;
          best_d.y1   = '0;
          best_d.d2   = DistInf;
          if (prev_count_i == '0) begin
            final_d = 1'b1;
            state_d = StWait;
          end else begin
            state_d = StRead;
          end
        end
      end
      StRead: begin
        row_d = row_q + 1'b1;
        if (row_q == last_row_q) begin
          state_d = StWait;
        end
      end
      StWait: begin
        if (final_q) begin
          state_d = StIdle;
        end
      end
      default: state_d = StIdle;
    endcase

    if (row_valid_q) begin
      best_d  = merge(best_q, row_hi);
      mrow_d  = mrow_q + 1'b1;
      final_d = (mrow_q == last_row_q);
    end

    if (final_q) begin
      res_valid_d          = 1'b1;
      res_match_d          = is_match;
      res_d1_d             = best_q.d1;
      res_j1_d             = best_q.j1;
      res_d2_d             = best_q.d2;
      res_data_d.slot      = 16'(slot_q);
      res_data_d.prev_slot = 16'(best_q.j1);
      res_data_d.x         = 16'(rec_x(q_record_i));
      res_data_d.y         = 16'(rec_y(q_record_i));
      res_data_d.prev_x    = 16'(best_q.x1);
      res_data_d.prev_y    = 16'(best_q.y1);
      res_data_d.distance  = 32'(best_q.d1);
    end
  end

  // ---- Flops (TMR at Tmr = 1) ----------------------------------------------
  //
  // One prim_tmr_reg per fault-site class (fault_injection/sites.py): the
  // control state (the FSM at the low end, so its bits are the register's
  // bit 0 up, the result's valid and match flags) and the descriptor-class
  // running best and result values.

  typedef struct packed {
    logic             res_match;
    logic             res_valid;
    logic             row_valid;
    logic [P-1:0]     iss_ok;
    logic             iss_valid;
    logic             fin;  // final_q ("final" is a keyword)
    logic [RowW-1:0]  mrow;
    logic [RowW-1:0]  last_row;
    logic [RowW-1:0]  row;
    logic [SlotW-1:0] slot;
    state_e           state;
  } ctrl_t;

  ctrl_t ctrl_d, ctrl_q;
  logic ctrl_mm;

  assign ctrl_d.res_match = res_match_d;
  assign ctrl_d.res_valid = res_valid_d;
  assign ctrl_d.row_valid = &l1_valid;
  assign ctrl_d.iss_ok    = iss_ok;
  assign ctrl_d.iss_valid = rd_en_o;
  assign ctrl_d.fin       = final_d;
  assign ctrl_d.mrow      = mrow_d;
  assign ctrl_d.last_row  = last_row_d;
  assign ctrl_d.row       = row_d;
  assign ctrl_d.slot      = slot_d;
  assign ctrl_d.state     = state_d;

  prim_tmr_reg #(
    .Width($bits(ctrl_t)),
    .Tmr  (Tmr)
  ) u_ctrl_reg (
    .clk_i,
    .rst_ni,
    .d_i       (ctrl_d),
    .q_o       (ctrl_q),
    .mismatch_o(ctrl_mm)
  );

  assign res_match_o = ctrl_q.res_match;
  assign res_valid_o = ctrl_q.res_valid;
  assign row_valid_q = ctrl_q.row_valid;
  assign iss_ok_q    = ctrl_q.iss_ok;
  assign iss_valid_q = ctrl_q.iss_valid;
  assign final_q     = ctrl_q.fin;
  assign mrow_q      = ctrl_q.mrow;
  assign last_row_q  = ctrl_q.last_row;
  assign row_q       = ctrl_q.row;
  assign slot_q      = ctrl_q.slot;
  assign state_q     = ctrl_q.state;

  typedef struct packed {
    logic [DistW-1:0] res_d2;
    logic [SlotW-1:0] res_j1;
    logic [DistW-1:0] res_d1;
    match_t           res_data;
    best_t            best;
  } desc_t;

  desc_t desc_d, desc_q;
  logic desc_mm;

  assign desc_d.res_d2   = res_d2_d;
  assign desc_d.res_j1   = res_j1_d;
  assign desc_d.res_d1   = res_d1_d;
  assign desc_d.res_data = res_data_d;
  assign desc_d.best     = best_d;

  prim_tmr_reg #(
    .Width($bits(desc_t)),
    .Tmr  (Tmr)
  ) u_desc_reg (
    .clk_i,
    .rst_ni,
    .d_i       (desc_d),
    .q_o       (desc_q),
    .mismatch_o(desc_mm)
  );

  assign res_d2_o   = desc_q.res_d2;
  assign res_j1_o   = desc_q.res_j1;
  assign res_d1_o   = desc_q.res_d1;
  assign res_data_o = desc_q.res_data;
  assign best_q     = desc_q.best;

  assign tmr_err_o = ctrl_mm | desc_mm | (|l1_tmr_err);

  // ---- Checks ---------------------------------------------------------------

  // Parameters (siftqual/synth.py check_shape): P ways of a bank of LimitMax
  // slots, both powers of two; at least one adder level per pipeline stage.
  if (LimitMax < 2 || (LimitMax & (LimitMax - 1)) != 0) begin : g_bad_limit
    $fatal(1, "match_engine: LimitMax %0d is not a power of two, at least 2", LimitMax);
  end
  if (P < 1 || (P & (P - 1)) != 0 || P > LimitMax) begin : g_bad_p
    $fatal(1, "match_engine: P %0d is not a power of two dividing LimitMax %0d", P, LimitMax);
  end
  if (StageLevels < 1) begin : g_bad_stage
    $fatal(1, "match_engine: StageLevels %0d, at least 1", StageLevels);
  end

  // Simulation checks (Verilator --assert).  Not in synthesis, and not in the
  // fault-injection build (SIFTQUAL_FI): an upset may break them, and there
  // only the bound FSM checkers decide a crash (REQ-FI-4).
  // verilog_format: off  (the formatter splits labelled concurrent assertions)
`ifndef SYNTHESIS
`ifndef SIFTQUAL_FI
  // Checked from the first clock after reset: sampling the asynchronous
  // rst_ni itself would make it a synchronous net too (SYNCASYNCNET).
  logic chk_on_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      chk_on_q <= 1'b0;
    end else begin
      chk_on_q <= 1'b1;
    end
  end

  QHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      q_valid_i && !q_ready_o |=> q_valid_i && $stable({q_record_i, q_slot_i}))
    else $error("match_engine: query dropped or changed while not accepted");
  // The caller holds the record for the whole search (it is not latched).
  RecHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      !q_ready_o |-> $stable(q_record_i))
    else $error("match_engine: query record changed during the search");
  State_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      state_q inside {StIdle, StRead, StWait})
    else $error("match_engine: illegal state %0d", state_q);
`endif
`endif
// verilog_format: on

endmodule
