// Keypoint-stream front end and frame controller of the matching core.
//
// * Framing and repair, REQ-KPS-1/2: a KP or EOF outside a frame and a
//   reserved beat are dropped and counted; a SOF inside a frame first
//   closes that frame like an EOF with no flags (its metadata waits in pend
//   meanwhile), then opens the new one.
// * Late flags, REQ-KPS-4: an EOF ORs its flags (kp_data_i[15:0]) into the
//   frame's SOF flags in meta; meta_o is stable from then until the close,
//   and match_tx sends it in every header and as bit 1798 of every record.
//   No decision here reads the flags.
// * Suppression, REQ-MATCH-2: against the last SuppDepth candidates (the
//   keypoints not suppressed) of this frame.  With r <= 15, |dx| > r already
//   gives dx^2 > r^2, so each comparator only squares 4-bit magnitudes; the
//   result is the exact (X-Xs)^2 + (Y-Ys)^2 <= r^2 of the SPEC.
//   A second orientation (record bit 1799) after a KP of the frame is not
//   compared: it repeats that KP's decision (last_sup) and stays out of the
//   history, which so holds 16 distinct places.
// * Feature budget, REQ-MATCH-3: match_budget decides each candidate's
//   slot (or its drop); an admitted record is written into the current bank.
// * Search, REQ-MATCH-5..8: at EOF, when there is a previous frame, every
//   held slot in order is read back from the current bank (the fetch port,
//   shared with match_tx in match_top) into the input register and handed to
//   match_engine; its matches reach the FIFO in slot order.  The search
//   waits for EOF because the budget may still replace a slot until then.
// * Banks, REQ-MATCH-1: frame n lives in bank n mod 2; after a frame's
//   close (its packets sent) the banks swap, prev_valid is set and
//   prev_count becomes the frame's stored count.
//
// One beat at a time: kp_ready_o is high only while the input register is
// empty.  Decisions read the frame configuration cfg_i, which match_regs
// samples on sof_o (a SOF opening a frame): it is stable from the cycle
// after, before the next beat can be decided.
//
// Tmr = 1 (REQ-HARD-1): every flop but the input register data_q/score_q
// (datapath, REQ-HARD-2) is a prim_tmr_reg: the FSM, the frame counters,
// the bank state, the frame metadata and the suppression history; Ecc = 1
// protects the budget's side RAM (match_budget).
module match_kp_filter
  import match_pkg::*;
#(
  parameter int unsigned LimitMax = 4096,
  parameter bit          Tmr = 1'b0,
  parameter bit          Ecc = 1'b0,
  localparam int unsigned CntW = $clog2(LimitMax + 1),
  localparam int unsigned SlotW = $clog2(LimitMax)
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  // Keypoint stream
  input  logic             kp_valid_i,
  output logic             kp_ready_o,
  input  logic [1:0]       kp_kind_i,
  input  record_t          kp_data_i,
  input  logic [ScoreW-1:0] kp_score_i,
  // Frame configuration, sampled by match_regs on sof_o
  input  cfg_t             cfg_i,
  output logic             sof_o,
  // Write of a stored record into the current bank
  output logic             wr_en_o,
  output logic [SlotW-1:0] wr_slot_o,
  output record_t          wr_data_o,
  // Read-back of a held record from the current bank (at EOF)
  output logic             fetch_o,
  output logic [SlotW-1:0] fetch_slot_o,
  input  logic             fetch_valid_i,
  input  record_t          fetch_data_i,
  // Search in the previous bank
  output logic             q_valid_o,
  input  logic             q_ready_i,
  output record_t          q_record_o,
  output logic [SlotW-1:0] q_slot_o,
  input  logic             res_valid_i,
  // Bank state
  output logic             cur_bank_o,
  output logic             prev_valid_o,
  output logic [CntW-1:0]  prev_count_o,
  // Frame close: close_o from the last search until close_done_i (packets
  // sent); closing_o from EOF (the searches) until then
  output logic             close_o,
  output logic             closing_o,
  input  logic             close_done_i,
  output frame_meta_t      meta_o,
  output logic [31:0]      kp_in_o,
  output logic [31:0]      kp_suppressed_o,
  output logic [31:0]      kp_over_limit_o,
  output logic [CntW-1:0]  kp_stored_o,
  // Status
  output logic             frame_open_o,
  output logic             stream_err_o,
  output logic             side_corr_o,
  output logic             side_uncorr_o,
  output logic             side_sweep_o,
  output logic             tmr_err_o
);

  typedef enum logic [2:0] {
    StIdle,    // input register empty, kp_ready_o high
    StBeat,    // decide the beat in the input register
    StBudget,  // wait for match_budget's decision on a candidate
    StFetch,   // read back held slot s from the current bank
    StLoad,    // its record arrives in the input register
    StQuery,   // hand it to the engine
    StSearch,  // wait for the engine's result
    StClose    // wait for the frame's packets
  } state_e;

  state_e state_q, state_d;
  kind_e kind_q, kind_d;
  record_t data_q;
  logic [ScoreW-1:0] score_q;
  logic open_q, open_d;
  frame_meta_t meta_q, meta_d;
  logic pend_q, pend_d;  // a SOF closed the frame: its frame opens after the close
  frame_meta_t pend_meta_q, pend_meta_d;
  logic [RowsW-1:0] pend_rows_q, pend_rows_d;
  logic [CntW-1:0] srch_q, srch_d;  // slot being searched at EOF
  logic [31:0] kp_in_q, kp_sup_q, kp_over_q, kp_in_d, kp_sup_d, kp_over_d;
  logic cur_bank_q, prev_valid_q, cur_bank_d, prev_valid_d;
  logic [CntW-1:0] prev_count_q, prev_count_d;
  logic stream_err_d;

  // Suppression history, entry 0 the most recent candidate.
  logic [SuppDepth-1:0] hist_v_q, hist_v_d;
  logic [SuppDepth-1:0][CoordW-1:0] hist_x_q, hist_y_q, hist_x_d, hist_y_d;

  // Only the limit and the radius matter here.
  logic unused_cfg;
  assign unused_cfg = ^cfg_i;

  logic [CoordW-1:0] x, y;
  assign x = rec_x(data_q);
  assign y = rec_y(data_q);

  // The frame's last KP and whether it was suppressed (REQ-MATCH-2).
  logic kp_seen_q, kp_seen_d, last_sup_q, last_sup_d;
  logic follows;
  assign follows = rec_second(data_q) & kp_seen_q;

  logic [7:0] r2;
  assign r2 = {4'd0, cfg_i.suppress_radius} * {4'd0, cfg_i.suppress_radius};

  logic [SuppDepth-1:0] near;
  for (genvar i = 0; i < SuppDepth; i++) begin : g_supp
    logic [CoordW-1:0] adx, ady;
    logic [7:0] dx2, dy2;
    assign adx = (x > hist_x_q[i]) ? x - hist_x_q[i] : hist_x_q[i] - x;
    assign ady = (y > hist_y_q[i]) ? y - hist_y_q[i] : hist_y_q[i] - y;
    assign dx2 = adx[3:0] * adx[3:0];
    assign dy2 = ady[3:0] * ady[3:0];
    assign near[i] = hist_v_q[i] &
                     (adx <= CoordW'(cfg_i.suppress_radius)) &
                     (ady <= CoordW'(cfg_i.suppress_radius)) &
                     ({1'b0, dx2} + {1'b0, dy2} <= {1'b0, r2});
  end

  logic suppressed, search;
  assign suppressed = follows ? last_sup_q : (cfg_i.suppress_radius != '0) & (|near);
  assign search     = prev_valid_q & (prev_count_q != '0);

  logic accept, candidate, open_now, open_after;
  assign accept     = kp_valid_i & kp_ready_o;
  assign candidate  = (state_q == StBeat) & (kind_q == KindKp) & open_q & ~suppressed;
  // A SOF that opens a frame: straight away, or after closing the old one.
  assign open_now   = (state_q == StBeat) & (kind_q == KindSof) & ~open_q;
  assign open_after = (state_q == StClose) & close_done_i & pend_q;

  // ---- Feature budget -------------------------------------------------------

  logic b_done, b_admit, b_drop, b_tmr_err;
  logic [SlotW-1:0] b_slot;
  logic [CntW-1:0] stored_q;

  match_budget #(
    .LimitMax(LimitMax),
    .Tmr     (Tmr),
    .Ecc     (Ecc)
  ) u_budget (
    .clk_i,
    .rst_ni,
    .start_i     (open_now | open_after),
    .rows_i      (open_now ? data_q[RowsLsb+:RowsW] : pend_rows_q),
    .limit_i     (CntW'(cfg_i.feature_limit)),
    .cand_valid_i(candidate),
    .cand_y_i    (y),
    .cand_score_i(score_q),
    .done_o      (b_done),
    .admit_o     (b_admit),
    .drop_o      (b_drop),
    .slot_o      (b_slot),
    .stored_o    (stored_q),
    .corr_o      (side_corr_o),
    .uncorr_o    (side_uncorr_o),
    .sweep_o     (side_sweep_o),
    .tmr_err_o   (b_tmr_err)
  );

  function automatic logic [31:0] sat_inc(logic [31:0] v);
    return (v == '1) ? v : v + 1'b1;
  endfunction

  // The input register: a beat, or at EOF a held record read back.
  always_ff @(posedge clk_i) begin
    if (accept) begin
      data_q  <= kp_data_i;
      score_q <= kp_score_i;
    end else if (state_q == StLoad && fetch_valid_i) begin
      data_q <= fetch_data_i;
    end
  end

  // After EOF: search every held slot when there is a previous frame.
  function automatic state_e after_eof(logic s, logic [CntW-1:0] n);
    return (s && n != '0) ? StFetch : StClose;
  endfunction

  always_comb begin
    state_d      = state_q;
    kind_d       = kind_q;
    open_d       = open_q;
    meta_d       = meta_q;
    pend_d       = pend_q;
    pend_meta_d  = pend_meta_q;
    pend_rows_d  = pend_rows_q;
    srch_d       = srch_q;
    kp_in_d      = kp_in_q;
    kp_sup_d     = kp_sup_q;
    kp_over_d    = kp_over_q;
    cur_bank_d   = cur_bank_q;
    prev_valid_d = prev_valid_q;
    prev_count_d = prev_count_q;
    hist_v_d     = hist_v_q;
    hist_x_d     = hist_x_q;
    hist_y_d     = hist_y_q;
    kp_seen_d    = kp_seen_q;
    last_sup_d   = last_sup_q;
    stream_err_d = 1'b0;

    unique case (state_q)
      StIdle: begin
        if (accept) begin
          kind_d  = kind_e'(kp_kind_i);
          state_d = StBeat;
        end
      end
      StBeat: begin
        state_d = StIdle;
        srch_d  = '0;
        unique case (kind_q)
          KindKp: begin
            if (!open_q) begin
              stream_err_d = 1'b1;
            end else begin
              kp_in_d    = sat_inc(kp_in_q);
              kp_seen_d  = 1'b1;
              last_sup_d = suppressed;
              if (suppressed) begin
                kp_sup_d = sat_inc(kp_sup_q);
              end else begin
                state_d = StBudget;
              end
            end
          end
          KindEof: begin
            if (!open_q) begin
              stream_err_d = 1'b1;
            end else begin
              open_d       = 1'b0;
              meta_d.flags = meta_q.flags | data_q[FlagsW-1:0];  // REQ-KPS-4
              state_d      = after_eof(search, stored_q);
            end
          end
          KindSof: begin
            if (open_q) begin
              stream_err_d = 1'b1;
              open_d       = 1'b0;
              pend_d       = 1'b1;
              pend_meta_d  = data_q[$bits(frame_meta_t)-1:0];
              pend_rows_d  = data_q[RowsLsb+:RowsW];
              state_d      = after_eof(search, stored_q);
            end
          end
          default: stream_err_d = 1'b1;  // reserved kind
        endcase
      end
      StBudget: begin
        if (b_done) begin
          state_d = StIdle;
          if (b_drop) begin
            kp_over_d = sat_inc(kp_over_q);
          end
        end
      end
      StFetch: state_d = StLoad;
      StLoad: begin
        if (fetch_valid_i) begin
          state_d = StQuery;
        end
      end
      StQuery: begin
        if (q_ready_i) begin
          state_d = StSearch;
        end
      end
      StSearch: begin
        if (res_valid_i) begin
          srch_d  = srch_q + 1'b1;
          state_d = (srch_q + 1'b1 == stored_q) ? StClose : StFetch;
        end
      end
      StClose: begin
        if (close_done_i) begin
          state_d      = StIdle;
          cur_bank_d   = ~cur_bank_q;
          prev_valid_d = 1'b1;
          prev_count_d = stored_q;
          pend_d       = 1'b0;
        end
      end
      default: state_d = StIdle;
    endcase

    if (candidate && !follows) begin
      hist_v_d    = {hist_v_q[SuppDepth-2:0], 1'b1};
      hist_x_d[0] = x;
      hist_y_d[0] = y;
      for (int unsigned i = 1; i < SuppDepth; i++) begin
        hist_x_d[i] = hist_x_q[i-1];
        hist_y_d[i] = hist_y_q[i-1];
      end
    end

    if (open_now || open_after) begin
      open_d    = 1'b1;
      meta_d    = open_now ? data_q[$bits(frame_meta_t)-1:0] : pend_meta_q;
      kp_in_d   = '0;
      kp_sup_d  = '0;
      kp_over_d = '0;
      hist_v_d  = '0;
      kp_seen_d = 1'b0;
    end
  end

  // ---- Flops (TMR at Tmr = 1) ----------------------------------------------
  //
  // One prim_tmr_reg per fault-site class and structure
  // (fault_injection/sites.py): the filter's control state (the FSM at the
  // low end, so its bits are the register's bit 0 up) and the suppression
  // history; the budget's own state is in match_budget.

  typedef struct packed {
    logic            last_sup;
    logic            kp_seen;
    logic            stream_err;
    logic [CntW-1:0] prev_count;
    logic            prev_valid;
    logic            cur_bank;
    logic [31:0]     kp_over;
    logic [31:0]     kp_sup;
    logic [31:0]     kp_in;
    logic [CntW-1:0] srch;
    logic [RowsW-1:0] pend_rows;
    frame_meta_t     pend_meta;
    logic            pend;
    frame_meta_t     meta;
    logic            open;
    kind_e           kind;
    state_e          state;
  } ctrl_t;

  ctrl_t ctrl_d, ctrl_q;
  logic ctrl_mm;

  assign ctrl_d.last_sup   = last_sup_d;
  assign ctrl_d.kp_seen    = kp_seen_d;
  assign ctrl_d.stream_err = stream_err_d;
  assign ctrl_d.prev_count = prev_count_d;
  assign ctrl_d.prev_valid = prev_valid_d;
  assign ctrl_d.cur_bank   = cur_bank_d;
  assign ctrl_d.kp_over    = kp_over_d;
  assign ctrl_d.kp_sup     = kp_sup_d;
  assign ctrl_d.kp_in      = kp_in_d;
  assign ctrl_d.srch       = srch_d;
  assign ctrl_d.pend_rows  = pend_rows_d;
  assign ctrl_d.pend_meta  = pend_meta_d;
  assign ctrl_d.pend       = pend_d;
  assign ctrl_d.meta       = meta_d;
  assign ctrl_d.open       = open_d;
  assign ctrl_d.kind       = kind_d;
  assign ctrl_d.state      = state_d;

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

  assign last_sup_q   = ctrl_q.last_sup;
  assign kp_seen_q    = ctrl_q.kp_seen;
  assign stream_err_o = ctrl_q.stream_err;
  assign prev_count_q = ctrl_q.prev_count;
  assign prev_valid_q = ctrl_q.prev_valid;
  assign cur_bank_q   = ctrl_q.cur_bank;
  assign kp_over_q    = ctrl_q.kp_over;
  assign kp_sup_q     = ctrl_q.kp_sup;
  assign kp_in_q      = ctrl_q.kp_in;
  assign srch_q       = ctrl_q.srch;
  assign pend_rows_q  = ctrl_q.pend_rows;
  assign pend_meta_q  = ctrl_q.pend_meta;
  assign pend_q       = ctrl_q.pend;
  assign meta_q       = ctrl_q.meta;
  assign open_q       = ctrl_q.open;
  assign kind_q       = ctrl_q.kind;
  assign state_q      = ctrl_q.state;

  typedef struct packed {
    logic [SuppDepth-1:0][CoordW-1:0] y;
    logic [SuppDepth-1:0][CoordW-1:0] x;
    logic [SuppDepth-1:0]             v;
  } hist_t;

  hist_t hist_d, hist_q;
  logic hist_mm;

  assign hist_d.y = hist_y_d;
  assign hist_d.x = hist_x_d;
  assign hist_d.v = hist_v_d;

  prim_tmr_reg #(
    .Width($bits(hist_t)),
    .Tmr  (Tmr)
  ) u_hist_reg (
    .clk_i,
    .rst_ni,
    .d_i       (hist_d),
    .q_o       (hist_q),
    .mismatch_o(hist_mm)
  );

  assign hist_y_q = hist_q.y;
  assign hist_x_q = hist_q.x;
  assign hist_v_q = hist_q.v;

  assign tmr_err_o = ctrl_mm | hist_mm | b_tmr_err;

  assign kp_ready_o   = (state_q == StIdle);
  assign sof_o        = open_now | open_after;

  assign wr_en_o      = (state_q == StBudget) & b_done & b_admit;
  assign wr_slot_o    = b_slot;
  assign wr_data_o    = data_q;

  assign fetch_o      = (state_q == StFetch);
  assign fetch_slot_o = srch_q[SlotW-1:0];

  assign q_valid_o    = (state_q == StQuery);
  assign q_record_o   = data_q;
  assign q_slot_o     = srch_q[SlotW-1:0];

  assign cur_bank_o   = cur_bank_q;
  assign prev_valid_o = prev_valid_q;
  assign prev_count_o = prev_count_q;

  assign close_o         = (state_q == StClose);
  assign closing_o       = state_q inside {StFetch, StLoad, StQuery, StSearch, StClose};
  assign meta_o          = meta_q;
  assign kp_in_o         = kp_in_q;
  assign kp_suppressed_o = kp_sup_q;
  assign kp_over_limit_o = kp_over_q;
  assign kp_stored_o     = stored_q;
  assign frame_open_o    = open_q;

  // ---- Checks ---------------------------------------------------------------

  if (LimitMax < 2 || (LimitMax & (LimitMax - 1)) != 0) begin : g_bad_limit
    $fatal(1, "match_kp_filter: LimitMax %0d is not a power of two, at least 2", LimitMax);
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

  KpHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      kp_valid_i && !kp_ready_o |=> kp_valid_i && $stable({kp_kind_i, kp_data_i}))
    else $error("match_kp_filter: keypoint beat dropped or changed while not accepted");
  QHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      q_valid_o && !q_ready_i |=> q_valid_o && $stable({q_record_o, q_slot_o}))
    else $error("match_kp_filter: query dropped or changed while not accepted");
  State_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      state_q inside {StIdle, StBeat, StBudget, StFetch, StLoad, StQuery, StSearch, StClose})
    else $error("match_kp_filter: illegal state %0d", state_q);
  // REQ-KPS-4: the frame's flags only grow, at its EOF, and from the EOF
  // (or the closing SOF) to the close the metadata match_tx sends holds.
  MetaEof_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      state_q == StBeat && kind_q == KindEof && open_q
      |=> meta_q == {$past(meta_q.frame_count), $past(meta_q.block_id),
                     $past(meta_q.flags) | $past(data_q[FlagsW-1:0])})
    else $error("match_kp_filter: EOF flags not OR-ed into the frame's flags");
  MetaHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      closing_o && $past(closing_o) |-> $stable(meta_q))
    else $error("match_kp_filter: frame metadata changed while the frame closes");
  // Never more stored keypoints than slots.
  Stored_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      32'(stored_q) <= LimitMax)
    else $error("match_kp_filter: %0d stored keypoints exceed LimitMax", stored_q);
`endif
`endif
// verilog_format: on

endmodule
