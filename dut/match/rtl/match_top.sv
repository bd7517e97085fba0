// Matching core: keypoint stream in, Ethernet frames out (dut/match/README.md,
// dut/SPEC.md sections 9 to 12).
//
// Storage: P ways of match_bank_ram, each 2 * LimitMax / P records deep;
// slot j of bank b is in way j mod P at address {b, j / P} (the bank bit is
// the address MSB, so one RAM per way holds both banks).  The write port
// belongs to match_kp_filter (current bank).  The read port is shared: the
// engine reads whole rows of the previous bank while a frame is open, and
// match_tx reads single records of the current bank after the frame's EOF,
// when the engine is idle (the filter hands it nothing while closing).
//
// Frame close: the filter raises close when it decides an EOF (or a SOF
// that closes an open frame).  The engine is idle by then (the filter
// waited for every search) and its last match is in the FIFO, so the top
// starts match_tx with the stored count, the FIFO's count and the FRAME_END
// statistics, waits for done, then tells the filter, which swaps the banks
// (and opens the waiting SOF's frame, if any).  The status counters take
// the frame's totals at that point.
//
// Stream timing with kp_valid_i always high: a beat that is no candidate
// (SOF, EOF, a suppressed KP) takes 2 cycles, a candidate 3 while the bank
// has room and feature_limit + 3 once it is full (match_budget's scan);
// after EOF the filter searches every held slot (read-back 2 cycles, then
// match_engine's R + L + 4 from the query's cycle), match_tx sends, and
// the next beat is taken 2 cycles after the FRAME_END packet's last byte.
//
// Hardened variants (dut/SPEC.md REQ-HARD-1..8, siftqual/variants.py):
// Tmr = 1 triplicates every control flop of every module (prim_tmr_reg,
// the vote fed back), Ecc = 1 stores every bank record as 25 Hsiao
// (80, 72) lanes and every FIFO entry as 2 (72, 64) lanes with correction
// on read, write-back and a scrubber in idle port cycles (match_ecc_ram).
// Neither changes a cycle of the behaviour above.
module match_top
  import match_pkg::*;
#(
  parameter int unsigned LimitMax = 4096,
  parameter int unsigned P = 1,
  parameter bit          Tmr = 1'b0,
  parameter bit          Ecc = 1'b0,
  localparam int unsigned CntW = $clog2(LimitMax + 1),
  localparam int unsigned SlotW = $clog2(LimitMax)
) (
  input  logic               clk_i,
  input  logic               rst_ni,
  // Keypoint stream, REQ-KPS-1/2
  input  logic               kp_valid_i,
  output logic               kp_ready_o,
  input  logic [1:0]         kp_kind_i,
  input  logic [RecordW-1:0] kp_data_i,
  input  logic [ScoreW-1:0]  kp_score_i,
  // Ethernet frames out, AXI4-Stream 8 bit
  output logic [7:0]         eth_tdata_o,
  output logic               eth_tvalid_o,
  input  logic               eth_tready_i,
  output logic               eth_tlast_o,
  // Register port, REQ-REG-1
  input  logic               reg_we_i,
  input  logic [7:0]         reg_addr_i,
  input  logic [31:0]        reg_wdata_i,
  output logic [31:0]        reg_rdata_o,
  // Other blocks' registers (a pipeline top's, REQ-TOP-3): a write there
  // saturated (counted in CFG_CLAMPED), a TMR copy there disagrees (counted
  // in TMR_MISMATCH); 0 in a core of its own
  input  logic               cfg_clamp_i,
  input  logic               tmr_err_i
);

  localparam int unsigned Rows = LimitMax / P;
  localparam int unsigned RowW = (Rows > 1) ? $clog2(Rows) : 1;
  localparam int unsigned WaySh = $clog2(P);
  localparam int unsigned WayW = (P > 1) ? WaySh : 1;
  localparam int unsigned AddrW = RowW + 1;

  // ---- Configuration and status -----------------------------------------

  cfg_t cfg;
  logic sof, frame_done, stream_err, frame_open, prev_valid, closing, frame_closing;
  logic pkt_sent;
  logic [11:0] pkt_bytes;

  frame_meta_t     meta;
  logic [31:0] f_kp_in, f_kp_sup, f_kp_over;
  logic [CntW-1:0] f_stored, prev_count, fifo_count, n_matches_q;

  logic [7:0] ecc_corr_n, ecc_uncorr_n;
  logic tmr_err_any, scrub_sweep;

  match_regs #(
    .LimitMax(LimitMax),
    .Tmr     (Tmr),
    .Ecc     (Ecc)
  ) u_regs (
    .clk_i,
    .rst_ni,
    .reg_we_i,
    .reg_addr_i,
    .reg_wdata_i,
    .reg_rdata_o,
    .cfg_clamp_i,
    .sample_i         (sof),
    .cfg_o            (cfg),
    .frame_done_i     (frame_done),
    .f_kp_in_i        (f_kp_in),
    .f_kp_suppressed_i(f_kp_sup),
    .f_kp_over_limit_i(f_kp_over),
    .f_kp_stored_i    (f_stored),
    .f_matches_i      (n_matches_q),
    .pkt_sent_i       (pkt_sent),
    .pkt_bytes_i      (pkt_bytes),
    .stream_err_i     (stream_err),
    .frame_open_i     (frame_open),
    .prev_valid_i     (prev_valid),
    .transmitting_i   (frame_closing),
    .ecc_corr_i       (ecc_corr_n),
    .ecc_uncorr_i     (ecc_uncorr_n),
    .tmr_err_i        (tmr_err_any),
    .scrub_sweep_i    (scrub_sweep)
  );

  // ---- Front end ----------------------------------------------------------

  logic             wr_en;
  logic [SlotW-1:0] wr_slot;
  record_t          wr_data;
  logic q_valid, q_ready;
  record_t          q_record;
  logic [SlotW-1:0] q_slot;
  logic res_valid, res_match;
  match_t res_data;
  logic cur_bank, close_done;

  logic filter_tmr_err, engine_tmr_err, fifo_tmr_err, tx_tmr_err, top_tmr_err;

  logic fetch, side_corr, side_uncorr, side_sweep;
  logic [SlotW-1:0] fetch_slot;
  // The current bank's record read (the filter's read-back, then match_tx's).
  logic rec_valid_q;
  record_t rec_data;

  match_kp_filter #(
    .LimitMax(LimitMax),
    .Tmr     (Tmr),
    .Ecc     (Ecc)
  ) u_filter (
    .clk_i,
    .rst_ni,
    .kp_valid_i,
    .kp_ready_o,
    .kp_kind_i,
    .kp_data_i,
    .kp_score_i,
    .cfg_i          (cfg),
    .sof_o          (sof),
    .wr_en_o        (wr_en),
    .wr_slot_o      (wr_slot),
    .wr_data_o      (wr_data),
    .fetch_o        (fetch),
    .fetch_slot_o   (fetch_slot),
    .fetch_valid_i  (rec_valid_q),
    .fetch_data_i   (rec_data),
    .q_valid_o      (q_valid),
    .q_ready_i      (q_ready),
    .q_record_o     (q_record),
    .q_slot_o       (q_slot),
    .res_valid_i    (res_valid),
    .cur_bank_o     (cur_bank),
    .prev_valid_o   (prev_valid),
    .prev_count_o   (prev_count),
    .close_o        (closing),
    .closing_o      (frame_closing),
    .close_done_i   (close_done),
    .meta_o         (meta),
    .kp_in_o        (f_kp_in),
    .kp_suppressed_o(f_kp_sup),
    .kp_over_limit_o(f_kp_over),
    .kp_stored_o    (f_stored),
    .frame_open_o   (frame_open),
    .stream_err_o   (stream_err),
    .side_corr_o    (side_corr),
    .side_uncorr_o  (side_uncorr),
    .side_sweep_o   (side_sweep),
    .tmr_err_o      (filter_tmr_err)
  );

  // ---- Banks --------------------------------------------------------------

  logic                  eng_rd_en;
  logic [RowW-1:0]       eng_rd_row;
  logic rec_req, tx_rec_req;
  logic [SlotW-1:0] rec_slot, tx_rec_slot;

  // Single records of the current bank: the filter's read-back of held
  // slots for the search at EOF, then match_tx's; never both (the filter
  // closes the frame, which starts match_tx, after its last search).
  assign rec_req  = fetch | tx_rec_req;
  assign rec_slot = fetch ? fetch_slot : tx_rec_slot;
  record_t [P-1:0] rd_data;
  logic [AddrW-1:0] raddr, waddr;
  logic [WayW-1:0] rec_way_q;

  // The row of a slot (its way is the low WaySh bits); with P = 1 every slot
  // is its own row in way 0.
  function automatic logic [RowW-1:0] slot_row(logic [SlotW-1:0] s);
    return RowW'(s >> WaySh);
  endfunction

  assign waddr = {cur_bank, slot_row(wr_slot)};
  // The engine reads the previous bank, the record reads the current one;
  // never both.
  assign raddr = eng_rd_en ? {~cur_bank, eng_rd_row} : {cur_bank, slot_row(rec_slot)};

  logic [P-1:0] way_corr, way_uncorr, way_sweep, way_tmr_err;

  for (genvar w = 0; w < P; w++) begin : g_way
    logic way_we;
    if (P > 1) begin : g_sel
      assign way_we = wr_en & (wr_slot[WayW-1:0] == WayW'(w));
    end else begin : g_one
      assign way_we = wr_en;
    end

    // 1800 = 25 x 72: Hsiao (80, 72) lanes at Ecc = 1 (REQ-HARD-3).
    match_ecc_ram #(
      .Width(RecordW),
      .Depth(2 * Rows),
      .Ecc  (Ecc),
      .Tmr  (Tmr),
      .LaneK(72),
      .LaneR(8),
      .Hold (1'b0)
    ) u_ram (
      .clk_i,
      .rst_ni,
      .we_i     (way_we),
      .waddr_i  (waddr),
      .wdata_i  (wr_data),
      .re_i     (eng_rd_en | rec_req),
      .raddr_i  (raddr),
      .rdata_o  (rd_data[w]),
      .corr_o   (way_corr[w]),
      .uncorr_o (way_uncorr[w]),
      .sweep_o  (way_sweep[w]),
      .tmr_err_o(way_tmr_err[w])
    );
  end

  if (P > 1) begin : g_rec_mux
    assign rec_data = rd_data[rec_way_q];
  end else begin : g_rec_one
    assign rec_data = rd_data[0];
  end

  logic [WayW-1:0] rec_way_d;
  assign rec_way_d = rec_req ? WayW'(rec_slot) : rec_way_q;

  // rec_valid_q and rec_way_q are flops of u_ctrl_reg (Transmission below).

  // ---- Search ---------------------------------------------------------------

  logic [DistW-1:0] unused_d1, unused_d2;
  logic [SlotW-1:0] unused_j1;

  match_engine #(
    .LimitMax(LimitMax),
    .P       (P),
    .Tmr     (Tmr)
  ) u_engine (
    .clk_i,
    .rst_ni,
    .q_valid_i        (q_valid),
    .q_ready_o        (q_ready),
    .q_record_i       (q_record),
    .q_slot_i         (q_slot),
    .prev_count_i     (prev_count),
    .match_threshold_i(cfg.match_threshold),
    .ratio_enable_i   (cfg.ratio_enable),
    .ratio_q8_i       (cfg.ratio_q8),
    .rd_en_o          (eng_rd_en),
    .rd_row_o         (eng_rd_row),
    .rd_data_i        (rd_data),
    .res_valid_o      (res_valid),
    .res_match_o      (res_match),
    .res_data_o       (res_data),
    .res_d1_o         (unused_d1),
    .res_j1_o         (unused_j1),
    .res_d2_o         (unused_d2),
    .tmr_err_o        (engine_tmr_err)
  );

  // At most one match per stored keypoint: LimitMax entries never overflow.
  logic m_valid, m_pop;
  match_t m_data;
  logic unused_fifo, unused_empty;
  logic fifo_corr, fifo_uncorr;

  match_fifo #(
    .Width($bits(match_t)),
    .Depth(LimitMax),
    .Tmr  (Tmr),
    .Ecc  (Ecc)
  ) u_fifo (
    .clk_i,
    .rst_ni,
    .push_i (res_valid & res_match),
    .wdata_i(res_data),
    .full_o (unused_fifo),
    .pop_i  (m_pop),
    .rdata_o(m_data),
    .valid_o(m_valid),
    .empty_o(unused_empty),
    .count_o(fifo_count),
    .ecc_corr_o  (fifo_corr),
    .ecc_uncorr_o(fifo_uncorr),
    .tmr_err_o   (fifo_tmr_err)
  );

  // ---- Transmission -----------------------------------------------------------

  typedef enum logic [1:0] {
    TxIdle,
    TxStart,
    TxBusy
  } tx_state_e;

  tx_state_e tx_state_q, tx_state_d;
  logic [CntW-1:0] n_matches_d;
  logic tx_start, tx_busy, tx_done;
  frame_end_t fend;

  function automatic logic [15:0] sat16(logic [31:0] v);
    return (v > 32'hFFFF) ? 16'hFFFF : v[15:0];
  endfunction

  assign fend = '{
    kp_in:         sat16(f_kp_in),
    kp_suppressed: sat16(f_kp_sup),
    kp_over_limit: sat16(f_kp_over),
    kp_stored:     16'(f_stored),
    n_matches:     16'(fifo_count),
    prev_stored:   16'(prev_count)
  };

  assign tx_start   = (tx_state_q == TxStart);
  assign close_done = (tx_state_q == TxBusy) & tx_done;
  assign frame_done = close_done;

  always_comb begin
    tx_state_d  = tx_state_q;
    n_matches_d = n_matches_q;
    unique case (tx_state_q)
      // One cycle between close and start: the FIFO count includes a
      // match pushed in the cycle the filter closed.
      TxIdle:  if (closing) tx_state_d = TxStart;
      TxStart: begin
        tx_state_d  = TxBusy;
        n_matches_d = fifo_count;
      end
      TxBusy:  if (tx_done) tx_state_d = TxIdle;
      default: tx_state_d = TxIdle;
    endcase
  end

  // The top's own control state: one register, TMR'd at Tmr = 1 (the
  // transmit state at the low end, so its bits are the register's bit 0 up).
  typedef struct packed {
    logic [CntW-1:0] n_matches;
    logic [WayW-1:0] rec_way;
    logic            rec_valid;
    tx_state_e       tx_state;
  } ctrl_t;

  ctrl_t ctrl_d, ctrl_q;
  logic ctrl_mm;

  assign ctrl_d.n_matches = n_matches_d;
  assign ctrl_d.rec_way   = rec_way_d;
  assign ctrl_d.rec_valid = rec_req & ~eng_rd_en;
  assign ctrl_d.tx_state  = tx_state_d;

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

  assign n_matches_q = ctrl_q.n_matches;
  assign rec_way_q   = ctrl_q.rec_way;
  assign rec_valid_q = ctrl_q.rec_valid;
  assign tx_state_q  = ctrl_q.tx_state;

  match_tx #(
    .LimitMax(LimitMax),
    .Tmr     (Tmr)
  ) u_tx (
    .clk_i,
    .rst_ni,
    .start_i    (tx_start),
    .meta_i     (meta),
    .cfg_i      (cfg),
    .n_records_i(f_stored),
    .n_matches_i(fifo_count),
    .frame_end_i(fend),
    .busy_o     (tx_busy),
    .done_o     (tx_done),
    .rec_req_o  (tx_rec_req),
    .rec_slot_o (tx_rec_slot),
    .rec_valid_i(rec_valid_q),
    .rec_data_i (rec_data),
    .m_valid_i  (m_valid),
    .m_data_i   (m_data),
    .m_pop_o    (m_pop),
    .eth_tdata_o,
    .eth_tvalid_o,
    .eth_tready_i,
    .eth_tlast_o,
    .pkt_sent_o (pkt_sent),
    .pkt_bytes_o(pkt_bytes),
    .tmr_err_o  (tx_tmr_err)
  );

  // ---- Hardened-variant status (REQ-HARD-7) ---------------------------------

  // Events of this cycle: one per RAM word corrected / found uncorrectable.
  always_comb begin
    ecc_corr_n   = 8'(fifo_corr) + 8'(side_corr);
    ecc_uncorr_n = 8'(fifo_uncorr) + 8'(side_uncorr);
    for (int unsigned w = 0; w < P; w++) begin
      ecc_corr_n   = ecc_corr_n + 8'(way_corr[w]);
      ecc_uncorr_n = ecc_uncorr_n + 8'(way_uncorr[w]);
    end
  end

  // The ways read in lockstep, so their scrubbers do too: way 0's sweeps.
  assign scrub_sweep = way_sweep[0];
  assign top_tmr_err = ctrl_mm;
  assign tmr_err_any = filter_tmr_err | engine_tmr_err | fifo_tmr_err | tx_tmr_err |
                       top_tmr_err | (|way_tmr_err) | tmr_err_i;

  logic unused_top;
  assign unused_top = ^{unused_d1, unused_d2, unused_j1, unused_fifo, unused_empty, tx_busy,
                        rec_way_q, way_sweep, side_sweep};

  // ---- Checks ---------------------------------------------------------------

  // Parameters (siftqual/synth.py check_shape, dut/match/README.md).
  if (LimitMax < 2 || (LimitMax & (LimitMax - 1)) != 0) begin : g_bad_limit
    $fatal(1, "match_top: LimitMax %0d is not a power of two, at least 2", LimitMax);
  end
  if (P < 1 || (P & (P - 1)) != 0 || P > LimitMax) begin : g_bad_p
    $fatal(1, "match_top: P %0d is not a power of two dividing LimitMax %0d", P, LimitMax);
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
    else $error("match_top: keypoint beat dropped or changed while not accepted");
  EthHold_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      eth_tvalid_o && !eth_tready_i |=> eth_tvalid_o && $stable({eth_tdata_o, eth_tlast_o}))
    else $error("match_top: Ethernet beat dropped or changed while not accepted");
  TxState_A: assert property (@(posedge clk_i) disable iff (!chk_on_q)
      tx_state_q inside {TxIdle, TxStart, TxBusy})
    else $error("match_top: illegal transmit state %0d", tx_state_q);
`endif
`endif
// verilog_format: on

endmodule
