// SVA cover properties of the matching core, bound into the coverage builds
// (`siftqual regress --coverage`); no RTL file is touched.  Verilator counts
// every `cover property` as a user coverage point (--coverage-user), so the
// points appear in coverage.dat with type "user" and in the code-coverage
// summary (`siftqual coverage code`).
//
// The cover modules are always declared; each bind is compiled only when the
// runner defines SIFTQUAL_COVER_<MODULE> (the build's sources hold that
// module), so one file serves block builds and match_top builds alike.
// Hardened-only covers sit under generate guards on the target's Ecc/Tmr
// parameters: a base build has no such point (and no hole for it).
//
// No implicit nets: a bind that names a signal the target no longer has is an
// error, not a cover of a constant.
`default_nettype none

// match_kp_filter: framing, banks, suppression and the feature limit
// (REQ-KPS-1/2, REQ-MATCH-1/2/3).
module match_kp_filter_cover (
  input logic clk_i,
  input logic rst_ni,
  input logic cur_bank,      // cur_bank_q
  input logic beat_kp,       // a KP beat decided inside a frame
  input logic suppressed,
  input logic dropped,       // the feature budget drops a candidate (REQ-MATCH-3)
  input logic sof_in_frame,  // a SOF decided while a frame is open (no EOF seen)
  input logic limit_reached  // stored count equals the frame's feature limit
);
  logic bank_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) bank_q <= 1'b0;
    else         bank_q <= cur_bank;
  end

  cov_bank_swap: cover property (@(posedge clk_i) disable iff (!rst_ni) cur_bank != bank_q);
  cov_suppressed: cover property (@(posedge clk_i) disable iff (!rst_ni) beat_kp && suppressed);
  cov_over_limit: cover property (@(posedge clk_i) disable iff (!rst_ni) dropped);
  cov_limit_reached: cover property (@(posedge clk_i) disable iff (!rst_ni) limit_reached);
  cov_sof_without_eof: cover property (@(posedge clk_i) disable iff (!rst_ni) sof_in_frame);
endmodule

// match_engine: the search result corners (REQ-MATCH-4/5).
module match_engine_cover #(
  parameter int unsigned DistW = 18
) (
  input logic             clk_i,
  input logic             rst_ni,
  input logic             res_valid,
  input logic [DistW-1:0] d1,
  input logic [DistW-1:0] d2,
  input logic [17:0]      threshold
);
  logic real_d1;
  assign real_d1 = (d1 != '1);

  cov_at_threshold: cover property (@(posedge clk_i) disable iff (!rst_ni)
                                    res_valid && real_d1 && d1 == DistW'(threshold));
  cov_tie: cover property (@(posedge clk_i) disable iff (!rst_ni)
                           res_valid && real_d1 && d1 == d2);
endmodule

// match_tx: the Ethernet sink stalls inside a packet (REQ-TX-*).
module match_tx_cover (
  input logic clk_i,
  input logic rst_ni,
  input logic tvalid,
  input logic tready,
  input logic tlast
);
  logic in_pkt_q;  // a byte of the current packet has been accepted
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni)                 in_pkt_q <= 1'b0;
    else if (tvalid && tready)   in_pkt_q <= !tlast;
  end

  cov_backpressure_mid_packet: cover property (@(posedge clk_i) disable iff (!rst_ni)
                                               in_pkt_q && tvalid && !tready);
endmodule

// match_top: hardened-variant events (REQ-HARD-*), guarded on Ecc/Tmr.
module match_top_cover #(
  parameter bit Tmr = 1'b0,
  parameter bit Ecc = 1'b0
) (
  input logic clk_i,
  input logic rst_ni,
  input logic ecc_corr,
  input logic ecc_uncorr,
  input logic scrub_sweep,
  input logic tmr_err
);
  if (Ecc) begin : g_ecc
    cov_ecc_correction: cover property (@(posedge clk_i) disable iff (!rst_ni) ecc_corr);
    cov_ecc_uncorrectable: cover property (@(posedge clk_i) disable iff (!rst_ni) ecc_uncorr);
    cov_scrub_pass: cover property (@(posedge clk_i) disable iff (!rst_ni) scrub_sweep);
  end else begin : g_no_ecc
    logic unused;
    assign unused = ^{ecc_corr, ecc_uncorr, scrub_sweep};
  end
  if (Tmr) begin : g_tmr
    cov_tmr_mismatch: cover property (@(posedge clk_i) disable iff (!rst_ni) tmr_err);
  end else begin : g_no_tmr
    logic unused;
    assign unused = tmr_err;
  end
endmodule

`ifdef SIFTQUAL_COVER_MATCH_KP_FILTER
bind match_kp_filter match_kp_filter_cover u_sq_cover (
  .clk_i,
  .rst_ni,
  .cur_bank     (cur_bank_q),
  .beat_kp      ((state_q == StBeat) && (kind_q == KindKp) && open_q),
  .suppressed   (suppressed),
  .dropped      (b_done && b_drop),
  .sof_in_frame ((state_q == StBeat) && (kind_q == KindSof) && open_q),
  .limit_reached(open_q && (stored_q == CntW'(cfg_i.feature_limit)))
);
`endif

`ifdef SIFTQUAL_COVER_MATCH_ENGINE
bind match_engine match_engine_cover #(.DistW(DistW)) u_sq_cover (
  .clk_i,
  .rst_ni,
  .res_valid(res_valid_o),
  .d1       (res_d1_o),
  .d2       (res_d2_o),
  .threshold(match_threshold_i)
);
`endif

`ifdef SIFTQUAL_COVER_MATCH_TX
bind match_tx match_tx_cover u_sq_cover (
  .clk_i,
  .rst_ni,
  .tvalid(eth_tvalid_o),
  .tready(eth_tready_i),
  .tlast (eth_tlast_o)
);
`endif

`ifdef SIFTQUAL_COVER_MATCH_TOP
bind match_top match_top_cover #(.Tmr(Tmr), .Ecc(Ecc)) u_sq_cover (
  .clk_i,
  .rst_ni,
  .ecc_corr   (ecc_corr_n != 8'd0),
  .ecc_uncorr (ecc_uncorr_n != 8'd0),
  .scrub_sweep(scrub_sweep),
  .tmr_err    (tmr_err_any)
);
`endif

`default_nettype wire
