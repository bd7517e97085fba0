// Feature budget of the matching core, REQ-MATCH-3: which slot a candidate
// (a keypoint not suppressed) takes, and whether it or a held keypoint is
// dropped.
//
// The frame's rows are cut into 8 bands at (k * rows) >> 3, k = 1..7; each
// band is guaranteed G = ceil(limit / 16) slots.  A side RAM holds, per slot, the
// band and score of the keypoint in it (the bank holds its record); eight
// counters hold how many slots each band has.
//
// * While stored < limit a candidate takes slot `stored` (decided in the
//   cycle after cand_valid_i).
// * Once full, the side RAM is scanned, slot 0 up, one read per cycle, for
//   the victim: the lowest score among the slots of the bands over G, and
//   of the candidate's band when it holds G or more; "<=" keeps the highest
//   slot among equal scores.  The candidate takes the victim's slot when its
//   band is under G or its score is higher, else it is dropped (also when
//   there is no victim, only possible with limit < 8): decided limit + 2
//   cycles after cand_valid_i.
// The decision pulses done_o for one cycle with admit_o (write the record
// at slot_o) and drop_o (a keypoint, the candidate or the victim, is over
// the limit).  cand_* are held from cand_valid_i to done_o.
//
// Tmr = 1 (REQ-HARD-1): the counters and the scan state are one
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
    BScan,    // reading the side RAM for the victim
    BDecide,  // the last entry is in: decide
    BDone     // done_o
  } state_e;

  typedef struct packed {
    logic [BandW-1:0] band;
    logic [ScoreW-1:0] score;
  } entry_t;

  typedef struct packed {
    logic [Bands-1:0][CntW-1:0] cnt;
    logic [CntW-1:0]   stored;
    logic [RowsW-1:0]  rows;
    logic [SlotW-1:0]  rd_idx;     // slot read in this cycle
    logic              ev_valid;   // an entry arrives this cycle
    logic [SlotW-1:0]  ev_idx;     // its slot
    logic              found;
    logic [SlotW-1:0]  v_slot;
    logic [BandW-1:0]  v_band;
    logic [ScoreW-1:0] v_score;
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

  // An arriving entry is a possible victim when its band is over G, or is the
  // candidate's band holding G or more.
  logic ev_eligible, ev_lower;
  assign ev_eligible = (q.cnt[ram_rdata.band] > guarantee) |
                       ((ram_rdata.band == cand_band) & (cand_cnt >= guarantee));
  assign ev_lower = ~q.found | (ram_rdata.score <= q.v_score);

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
            d.admit = 1'b1;
            d.drop = 1'b0;
            d.slot = q.stored[SlotW-1:0];
            d.state = BDone;
          end else begin
            ram_re = 1'b1;  // slot 0
            d.rd_idx = q.rd_idx + 1'b1;
            d.ev_valid = 1'b1;
            d.ev_idx = '0;
            d.found = 1'b0;
            d.state = (limit_i == CntW'(1)) ? BDecide : BScan;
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
        // The last entry arrives in this cycle; its decision uses it below.
        d.ev_valid = 1'b0;
        d.state = BDone;
      end
      BDone: begin
        d.state = BIdle;
        d.rd_idx = '0;
      end
      default: d.state = BIdle;
    endcase

    // The entry read in the previous cycle.
    if (q.ev_valid && ev_eligible && ev_lower) begin
      d.found = 1'b1;
      d.v_slot = q.ev_idx;
      d.v_band = ram_rdata.band;
      d.v_score = ram_rdata.score;
    end

    if (q.state == BDecide) begin
      // The victim including the last entry (d.v_* when it was the lower).
      d.admit = d.found & ((cand_cnt < guarantee) | (cand_score_i > d.v_score));
      d.drop = 1'b1;  // the candidate or the victim
      d.slot = d.v_slot;
      if (d.admit) begin
        ram_we = 1'b1;
        ram_waddr = d.v_slot;
        if (cand_band != d.v_band) begin
          d.cnt[cand_band] = cand_cnt + 1'b1;
          d.cnt[d.v_band] = q.cnt[d.v_band] - 1'b1;
        end
      end
    end

    if (start_i) begin
      d.cnt = '0;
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
      q.state == BDecide |=> q.drop && (q.admit || q.found || limit_i < 8))
    else $error("match_budget: no victim in a full bank");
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
