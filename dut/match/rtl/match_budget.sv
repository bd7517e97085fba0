// Feature budget of the matching core, REQ-MATCH-3: which slot a candidate
// (a keypoint not suppressed) takes, and whether it or a held keypoint is
// dropped.
//
// The frame's rows are cut into 8 bands at (k * rows) >> 3, k = 1..7; each
// band is guaranteed G = ceil(limit / 16) slots.  A side RAM holds, per slot, the
// band and score of the keypoint in it (the bank holds its record); eight
// counters hold how many slots each band has, and eight registers the band's
// lowest score and its slot (the highest among equal scores).
//
// * While stored < limit a candidate takes slot `stored` (decided in the
//   cycle after cand_valid_i) and updates its band's minimum.
// * Once full, the victim is the lowest of the minima of the bands over G,
//   and of the candidate's band when it holds G or more.  The candidate takes
//   the victim's slot when its band is under G or its score is higher, else
//   it is dropped (also when there is no victim, only possible with
//   limit < 8): decided 2 cycles after cand_valid_i.
// * A band whose minimum was replaced no longer knows its minimum (stale).
//   When a stale band is one the victim is chosen from, the side RAM is first
//   scanned, slot 0 up, one read per cycle, and every band's minimum is
//   taken anew ("<=" keeps the highest slot among equal scores): decided
//   limit + 3 cycles after cand_valid_i.  A scan follows only an admission,
//   so a candidate that cannot win costs 2 cycles: at 2048x1088 the budget
//   keeps up with the detector although thousands of keypoints overflow it.
// The decision pulses done_o for one cycle with admit_o (write the record
// at slot_o) and drop_o (a keypoint, the candidate or the victim, is over
// the limit).  cand_* are held from cand_valid_i to done_o.
//
// Tmr = 1 (REQ-HARD-1): the counters, minima and the scan state are one
// prim_tmr_reg; Ecc = 1 (REQ-HARD-3): the side RAM's 15-bit words are
// Hsiao (21, 15) codewords, corrected on read and scrubbed in idle cycles.
module match_budget
  import match_pkg::*;
#(
  parameter int unsigned LimitMax = 4096,
  parameter bit          Tmr = 1'b0,
  parameter bit          Ecc = 1'b0,
  localparam int unsigned CntW = $clog2(LimitMax + 1),
  localparam int unsigned SlotW = $clog2(LimitMax)
) (
  input  logic              clk_i,
  input  logic              rst_ni,
  // Frame start: counters cleared, the frame's rows taken
  input  logic              start_i,
  input  logic [RowsW-1:0]  rows_i,
  input  logic [CntW-1:0]   limit_i,
  // One candidate
  input  logic              cand_valid_i,
  input  logic [CoordW-1:0] cand_y_i,
  input  logic [ScoreW-1:0] cand_score_i,
  output logic              done_o,
  output logic              admit_o,
  output logic              drop_o,
  output logic [SlotW-1:0]  slot_o,
  output logic [CntW-1:0]   stored_o,
  // Side RAM status (REQ-HARD-7), one cycle after the read concerned
  output logic              corr_o,
  output logic              uncorr_o,
  output logic              sweep_o,
  output logic              tmr_err_o
);

  localparam int unsigned Bands = 8;
  localparam int unsigned BandW = 3;
  localparam int unsigned EdgeW = RowsW + 3;

  typedef enum logic [1:0] {
    BIdle,    // waiting for a candidate
    BScan,    // reading the side RAM for the bands' minima
    BDecide,  // the last entry arrives (ev_valid), then decide
    BDone     // done_o
  } state_e;

  typedef struct packed {
    logic [BandW-1:0] band;
    logic [ScoreW-1:0] score;
  } entry_t;

  typedef struct packed {
    logic [Bands-1:0][CntW-1:0] cnt;
    logic [Bands-1:0][ScoreW-1:0] min_score;  // per band: its lowest score
    logic [Bands-1:0][SlotW-1:0]  min_slot;   // and that keypoint's slot
    logic [Bands-1:0]  stale;      // the band's minimum is not known
    logic [CntW-1:0]   stored;
    logic [RowsW-1:0]  rows;
    logic [SlotW-1:0]  rd_idx;     // slot read in this cycle
    logic              ev_valid;   // an entry arrives this cycle
    logic [SlotW-1:0]  ev_idx;     // its slot
    logic              admit;
    logic              drop;
    logic [SlotW-1:0]  slot;
    state_e            state;
  } ctrl_t;

  ctrl_t q, d;
  logic ctrl_mm;

  // ---- The candidate's band ---------------------------------------------

  logic [BandW-1:0] cand_band;
  always_comb begin
    cand_band = '0;
    for (int unsigned k = 1; k < Bands; k++) begin
      if (EdgeW'(cand_y_i) >= ((EdgeW'(k) * EdgeW'(q.rows)) >> 3)) begin
        cand_band = cand_band + 1'b1;
      end
    end
  end

  logic [CntW-1:0] guarantee;
  // ceil(limit / 16), one bit wider on the way: limit may be the largest CntW value.
  assign guarantee = CntW'(({1'b0, limit_i} + (CntW + 1)'(15)) >> 4);

  logic [CntW-1:0] cand_cnt;
  assign cand_cnt = q.cnt[cand_band];

  // ---- Side RAM ---------------------------------------------------------

  logic ram_we, ram_re, ram_tmr_err;
  logic [SlotW-1:0] ram_waddr;
  entry_t ram_wdata, ram_rdata;

  match_ecc_ram #(
    .Width($bits(entry_t)),
    .Depth(LimitMax),
    .Ecc  (Ecc),
    .Tmr  (Tmr),
    .LaneK($bits(entry_t)),
    .LaneR(6),
    .Hold (1'b0)
  ) u_side (
    .clk_i,
    .rst_ni,
    .we_i     (ram_we),
    .waddr_i  (ram_waddr),
    .wdata_i  (ram_wdata),
    .re_i     (ram_re),
    .raddr_i  (q.rd_idx),
    .rdata_o  (ram_rdata),
    .corr_o,
    .uncorr_o,
    .sweep_o,
    .tmr_err_o(ram_tmr_err)
  );

  // The bands the victim is chosen from: over G, and the candidate's band
  // when it holds G or more.
  logic [Bands-1:0] eligible;
  always_comb begin
    for (int unsigned b = 0; b < Bands; b++) begin
      eligible[b] = (q.cnt[b] > guarantee) | ((BandW'(b) == cand_band) & (cand_cnt >= guarantee));
    end
  end

  // The victim: the lowest minimum of the eligible bands, the highest slot
  // among equal scores (slots are distinct, so the choice is unique).
  logic              found;
  logic [BandW-1:0]  v_band;
  logic [SlotW-1:0]  v_slot;
  logic [ScoreW-1:0] v_score;
  always_comb begin
    found = 1'b0;
    v_band = '0;
    v_slot = '0;
    v_score = '0;
    for (int unsigned b = 0; b < Bands; b++) begin
      if (eligible[b] && (!found || q.min_score[b] < v_score ||
                          (q.min_score[b] == v_score && q.min_slot[b] > v_slot))) begin
        found = 1'b1;
        v_band = BandW'(b);
        v_slot = q.min_slot[b];
        v_score = q.min_score[b];
      end
    end
  end

  // A keypoint of score x in slot s is its band's new minimum against the
  // band's (m, ms): lower, or equal in a higher slot.
  function automatic logic lower(logic [ScoreW-1:0] x, logic [SlotW-1:0] s, logic [ScoreW-1:0] m,
                                 logic [SlotW-1:0] ms);
    return (x < m) | ((x == m) & (s > ms));
  endfunction

  // The candidate as its band's minimum: in slot `stored` (room), or in the
  // victim's slot (a band that held none starts at it; a stale one stays so).
  logic fill_min, swap_min;
  assign fill_min = (cand_cnt == '0) |
                    lower(cand_score_i, q.stored[SlotW-1:0], q.min_score[cand_band],
                          q.min_slot[cand_band]);
  assign swap_min = (cand_cnt == '0) |
                    (~q.stale[cand_band] &
                     lower(cand_score_i, v_slot, q.min_score[cand_band], q.min_slot[cand_band]));

  // ---- Next state -------------------------------------------------------

  logic full;
  assign full = q.stored >= limit_i;

  always_comb begin
    d = q;
    ram_re = 1'b0;
    ram_we = 1'b0;
    ram_waddr = q.stored[SlotW-1:0];
    ram_wdata = '{band: cand_band, score: cand_score_i};

    unique case (q.state)
      BIdle: begin
        if (cand_valid_i) begin
          if (!full) begin
            ram_we = 1'b1;
            d.cnt[cand_band] = cand_cnt + 1'b1;
            d.stored = q.stored + 1'b1;
            if (fill_min) begin
              d.min_score[cand_band] = cand_score_i;
              d.min_slot[cand_band] = q.stored[SlotW-1:0];
              d.stale[cand_band] = 1'b0;
            end
            d.admit = 1'b1;
            d.drop = 1'b0;
            d.slot = q.stored[SlotW-1:0];
            d.state = BDone;
          end else if ((eligible & q.stale) != '0) begin
            // Every band's minimum anew: each band is unseen until an entry of it.
            ram_re = 1'b1;  // slot 0
            d.rd_idx = q.rd_idx + 1'b1;
            d.ev_valid = 1'b1;
            d.ev_idx = '0;
            d.stale = '1;
            d.state = (limit_i == CntW'(1)) ? BDecide : BScan;
          end else begin
            d.state = BDecide;
          end
        end
      end
      BScan: begin
        ram_re = 1'b1;
        d.rd_idx = q.rd_idx + 1'b1;
        d.ev_idx = q.rd_idx;
        if (CntW'(q.rd_idx) == limit_i - 1'b1) begin
          d.state = BDecide;
        end
      end
      BDecide: begin
        if (q.ev_valid) begin
          // The last entry arrives in this cycle (below); decide in the next.
          d.ev_valid = 1'b0;
        end else begin
          d.admit = found & ((cand_cnt < guarantee) | (cand_score_i > v_score));
          d.drop = 1'b1;  // the candidate or the victim
          d.slot = v_slot;
          d.state = BDone;
          if (d.admit) begin
            ram_we = 1'b1;
            ram_waddr = v_slot;
            // The victim's band lost its minimum; the candidate's band learns
            // its new one unless that band is the victim's too.
            d.stale[v_band] = 1'b1;
            if (cand_band != v_band) begin
              d.cnt[cand_band] = cand_cnt + 1'b1;
              d.cnt[v_band] = q.cnt[v_band] - 1'b1;
              if (swap_min) begin
                d.min_score[cand_band] = cand_score_i;
                d.min_slot[cand_band] = v_slot;
                d.stale[cand_band] = 1'b0;
              end
            end
          end
        end
      end
      BDone: begin
        d.state = BIdle;
        d.rd_idx = '0;
      end
      default: d.state = BIdle;
    endcase

    // The entry read in the previous cycle: the first of its band in this
    // scan, or lower than (or equal to, in a higher slot) the band's minimum.
    if (q.ev_valid && (q.stale[ram_rdata.band] ||
                       ram_rdata.score <= q.min_score[ram_rdata.band])) begin
      d.min_score[ram_rdata.band] = ram_rdata.score;
      d.min_slot[ram_rdata.band] = q.ev_idx;
      d.stale[ram_rdata.band] = 1'b0;
    end

    if (start_i) begin
      d.cnt = '0;
      d.stale = '0;
      d.stored = '0;
      d.rows = rows_i;
    end
  end

  prim_tmr_reg #(
    .Width($bits(ctrl_t)),
    .Tmr  (Tmr)
  ) u_ctrl_reg (
    .clk_i,
    .rst_ni,
    .d_i       (d),
    .q_o       (q),
    .mismatch_o(ctrl_mm)
  );

  assign tmr_err_o = ctrl_mm | ram_tmr_err;
  assign done_o    = (q.state == BDone);
  assign admit_o   = q.admit;
  assign drop_o    = q.drop;
  assign slot_o    = q.slot;
  assign stored_o  = q.stored;

  // ---- Checks -------------------------------------------------------------

  if (LimitMax < 2 || (LimitMax & (LimitMax - 1)) != 0) begin : g_bad_limit
    $fatal(1, "match_budget: LimitMax %0d is not a power of two, at least 2", LimitMax);
  end

  // verilog_format: off
`ifndef SYNTHESIS
`ifndef SIFTQUAL_FI
  logic chk_on_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      chk_on_q <= 1'b0;
    end else begin
      chk_on_q <= 1'b1;
    end
  end

  // A full bank has a victim (REQ-MATCH-3: some band is over G, or the
  // candidate's band holds G or more) unless limit < 8, where the eight
  // guarantees do not fit the bank and the candidate is then dropped.
  Found_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      q.state == BDecide && !q.ev_valid |-> found || limit_i < 8)
    else $error("match_budget: no victim in a full bank");
  // The victim is chosen from known minima only.
  Fresh_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      q.state == BDecide && !q.ev_valid |-> (eligible & q.stale) == '0)
    else $error("match_budget: a victim chosen from a stale band's minimum");
  Stored_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      q.stored <= limit_i || start_i)
    else $error("match_budget: %0d stored over the limit %0d", q.stored, limit_i);
  CandHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      q.state inside {BScan, BDecide} |-> $stable({cand_y_i, cand_score_i}))
    else $error("match_budget: candidate changed during its decision");
`endif
`endif
  // verilog_format: on

endmodule
