// Register map of the matching core, REQ-REG-1, REQ-REG-2, REQ-STAT-1.
//
// * RW registers hold the value last written, saturated to the legal range
//   of REQ-SYS-3 (the whole 32-bit write is taken as an unsigned number);
//   a write that saturates counts once in CFG_CLAMPED.  CTRL and the MAC
//   HI words are bit fields: bits outside the field are ignored, never
//   counted.  Reads return the written (saturated) value, not the frame's.
// * cfg_o is the frame configuration: the RW values sampled on sample_i
//   (a SOF opening a frame) and held for that frame, its search and its
//   packets, so a write during a frame acts from the next SOF on.
// * Counters are 32-bit and saturate.  The per-frame ones take the frame's
//   totals when the frame's packets are done (frame_done_i), tx_packets and
//   tx_bytes every Ethernet frame sent, kp_stream_errors every repaired
//   beat; at every frame boundary they equal the model's (MatchCore), which
//   counts a frame at its close.
// * rdata_o is the register addressed in the previous cycle; unmapped
//   addresses read 0, writes to them and to RO registers are ignored.
// * Hardened variant (REQ-HARD-7): ECC_CORRECTED and ECC_UNCORRECTABLE add
//   the RAMs' per-cycle event counts, TMR_MISMATCH counts cycles with
//   tmr_err_i high (this module's own copies included), SCRUB_PASSES the
//   bank scrubber's completed sweeps; STATUS bit 3 is set by the first
//   uncorrectable word and stays set until reset.  HW_VARIANT is
//   {Ecc, Tmr}.  All are 0 in the base variant (the inputs are 0).
// * Tmr = 1 (REQ-HARD-1): every register here is a prim_tmr_reg, one per
//   fault-site class: u_cfg_reg (configuration: the live and the frame's
//   values), u_ctrl_reg (control: counters and status), u_corr_reg (the
//   correction counters ECC_CORRECTED and TMR_MISMATCH, apart so a campaign
//   knows when it struck them), u_rdata_reg (the read port).
//
// The map itself (addresses, ranges, reset values, the decode, the
// saturating write and the read mux) is match_reg_pkg, generated from
// dut/regs/match.rdl; this module holds the flops and wires the events.
module match_regs
  import match_reg_pkg::*;
#(
  parameter int unsigned LimitMax = 4096,
  parameter bit          Tmr = 1'b0,
  parameter bit          Ecc = 1'b0,
  localparam int unsigned CntW = $clog2(LimitMax + 1)
) (
  input  logic            clk_i,
  input  logic            rst_ni,
  // Register port
  input  logic            reg_we_i,
  input  logic [7:0]      reg_addr_i,
  input  logic [31:0]     reg_wdata_i,
  output logic [31:0]     reg_rdata_o,
  input  logic            cfg_clamp_i,  // a write to another block's register saturated
  // Frame configuration
  input  logic            sample_i,
  output cfg_t            cfg_o,
  // Counter events
  input  logic            frame_done_i,
  input  logic [31:0]     f_kp_in_i,
  input  logic [31:0]     f_kp_suppressed_i,
  input  logic [31:0]     f_kp_over_limit_i,
  input  logic [CntW-1:0] f_kp_stored_i,
  input  logic [CntW-1:0] f_matches_i,
  input  logic            pkt_sent_i,
  input  logic [11:0]     pkt_bytes_i,
  input  logic            stream_err_i,
  // STATUS
  input  logic            frame_open_i,
  input  logic            prev_valid_i,
  input  logic            transmitting_i,
  // Hardened-variant events (0 in the base variant)
  input  logic [7:0]      ecc_corr_i,
  input  logic [7:0]      ecc_uncorr_i,
  input  logic            tmr_err_i,
  input  logic            scrub_sweep_i
);

  localparam cfg_t CfgReset = cfg_reset(LimitMax);

  // Configuration class: the values software wrote (live) and the frame's.
  typedef struct packed {
    cfg_t live;
    cfg_t frame;
  } cfg_regs_t;

  cfg_regs_t cfg_q, cfg_d;
  ctrl_t ctrl_q, ctrl_d;
  corr_t corr_q, corr_d;
  hw2reg_t   hw;
  cfg_t      written;
  logic      clamp;
  logic      own_tmr_err;

  assign written = cfg_write(cfg_q.live, reg_addr_i, reg_wdata_i, LimitMax);
  assign clamp   = cfg_clamp(reg_addr_i, reg_wdata_i, LimitMax);

  always_comb begin
    cfg_d = cfg_q;
    if (reg_we_i) begin
      cfg_d.live = written;
    end
    if (sample_i) begin
      cfg_d.frame = cfg_q.live;
    end
  end
  assign cfg_o = cfg_q.frame;

  // The events of this cycle, REQ-STAT-1 and REQ-HARD-7.
  always_comb begin
    hw = '0;
    if (frame_done_i) begin
      hw.kp_in_incr         = f_kp_in_i;
      hw.kp_suppressed_incr = f_kp_suppressed_i;
      hw.kp_over_limit_incr = f_kp_over_limit_i;
      hw.kp_stored_incr     = 32'(f_kp_stored_i);
      hw.matches_out_incr   = 32'(f_matches_i);
      hw.frames_out_incr    = 32'd1;
    end
    if (pkt_sent_i) begin
      hw.tx_packets_incr = 32'd1;
      hw.tx_bytes_incr   = 32'(pkt_bytes_i);
    end
    hw.kp_stream_errors_incr  = 32'(stream_err_i);
    hw.cfg_clamped_incr       = 32'(reg_we_i & clamp) + 32'(cfg_clamp_i);
    hw.status_frame_open      = frame_open_i;
    hw.status_prev_valid      = prev_valid_i;
    hw.status_transmitting    = transmitting_i;
    hw.status_ecc_fatal_set   = (ecc_uncorr_i != '0);
    hw.ecc_corrected_incr     = 32'(ecc_corr_i);
    hw.ecc_uncorrectable_incr = 32'(ecc_uncorr_i);
    hw.tmr_mismatch_incr      = 32'(tmr_err_i | own_tmr_err);
    hw.scrub_passes_incr      = 32'(scrub_sweep_i);
    hw.hw_variant_tmr         = Tmr;
    hw.hw_variant_ecc         = Ecc;
  end

  assign ctrl_d = ctrl_next(ctrl_q, hw);
  assign corr_d = corr_next(corr_q, hw);

  logic [31:0] rdata;
  assign rdata = reg_read(reg_addr_i, cfg_q.live, ctrl_q, corr_q, hw);

  // ---- Flops (TMR at Tmr = 1) -------------------------------------------------

  logic [3:0] mm;

  prim_tmr_reg #(
    .Width($bits(cfg_regs_t)),
    .ResetValue({CfgReset, CfgReset}),
    .Tmr(Tmr)
  ) u_cfg_reg (
    .clk_i,
    .rst_ni,
    .d_i(cfg_d),
    .q_o(cfg_q),
    .mismatch_o(mm[0])
  );
  prim_tmr_reg #(
    .Width($bits(ctrl_t)),
    .Tmr(Tmr)
  ) u_ctrl_reg (
    .clk_i,
    .rst_ni,
    .d_i(ctrl_d),
    .q_o(ctrl_q),
    .mismatch_o(mm[1])
  );
  prim_tmr_reg #(
    .Width($bits(corr_t)),
    .Tmr(Tmr)
  ) u_corr_reg (
    .clk_i,
    .rst_ni,
    .d_i(corr_d),
    .q_o(corr_q),
    .mismatch_o(mm[2])
  );
  prim_tmr_reg #(
    .Width(32),
    .Tmr(Tmr)
  ) u_rdata_reg (
    .clk_i,
    .rst_ni,
    .d_i(rdata),
    .q_o(reg_rdata_o),
    .mismatch_o(mm[3])
  );

  // This module's own copies; tmr_err_i brings every other module's.
  assign own_tmr_err = |mm;

endmodule
