// match_bank_ram with optional SECDED, read correction, write-back and a
// background scrubber (dut/SPEC.md REQ-HARD-3..6).
//
// Ecc = 0: exactly match_bank_ram (Width x Depth, same timing, same ports);
// the status outputs are 0.
//
// Ecc = 1: the word is split into Width / LaneK lanes, each stored as a
// Hsiao (LaneK + LaneR, LaneK) codeword (prim_secded_enc/_dec), so the
// physical RAM is Lanes * (LaneK + LaneR) bits wide.  Port timing is that
// of match_bank_ram: rdata_o is the corrected word of the address read in
// the previous cycle.
//
// * Correction: every word read (user or scrub) is decoded one cycle after
//   the read.  A word with a single-bit error in some lane and no
//   uncorrectable lane pulses corr_o and, if the write port is free in that
//   cycle (we_i low) and the address was not written in the read cycle, is
//   written back corrected.  A word with an uncorrectable lane pulses
//   uncorr_o and is never written back (it keeps being flagged); its data
//   goes out as stored, uncorrected.
// * Scrubber: in every cycle with re_i low the read port reads the scrub
//   address instead, which then advances (wrapping at Depth - 1; sweep_o
//   pulses when the last address is read).  It uses only cycles in which
//   the user does not read, and write-back only cycles in which the user
//   does not write, so the user-visible timing is unchanged.
// * Hold = 1 keeps rdata_o stable while re_i is low (match_fifo uses the
//   read register as its FWFT output): the last user word is held as a
//   corrected codeword in a fabric register, decoded again every cycle
//   (so an upset there is corrected too and counted once).  Hold = 0 lets
//   rdata_o change in idle cycles: every user of the bank RAM samples the
//   word in the cycle after its read only.
// * The scrubber and read-tracking flops are prim_tmr_reg (TMR at Tmr = 1).
//
// The all-zero word is a codeword, so RAM never written since
// configuration (block RAM initialises to its INIT value, 0) scrubs clean.
module match_ecc_ram #(
  parameter int unsigned Width = 32,
  parameter int unsigned Depth = 1024,
  parameter bit          Ecc   = 1'b0,
  parameter bit          Tmr   = 1'b0,
  parameter int unsigned LaneK = 64,
  parameter int unsigned LaneR = 8,
  parameter bit          Hold  = 1'b0,
  localparam int unsigned AddrW = (Depth > 1) ? $clog2(Depth) : 1
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  input  logic             we_i,
  input  logic [AddrW-1:0] waddr_i,
  input  logic [Width-1:0] wdata_i,
  input  logic             re_i,
  input  logic [AddrW-1:0] raddr_i,
  output logic [Width-1:0] rdata_o,
  // status, one cycle after the read concerned
  output logic             corr_o,
  output logic             uncorr_o,
  output logic             sweep_o,
  output logic             tmr_err_o
);

  if (!Ecc) begin : g_plain
    match_bank_ram #(
      .Width(Width),
      .Depth(Depth)
    ) u_ram (
      .clk_i,
      .we_i,
      .waddr_i,
      .wdata_i,
      .re_i,
      .raddr_i,
      .rdata_o
    );

    logic unused_rst;
    assign unused_rst = rst_ni;
    assign corr_o    = 1'b0;
    assign uncorr_o  = 1'b0;
    assign sweep_o   = 1'b0;
    assign tmr_err_o = 1'b0;
  end else begin : g_ecc
    localparam int unsigned Lanes = Width / LaneK;
    localparam int unsigned CodeK = LaneK + LaneR;
    localparam int unsigned CodeW = Lanes * CodeK;

    if (Lanes * LaneK != Width) begin : g_bad_lanes
      $error("match_ecc_ram: Width %0d is not a multiple of LaneK %0d", Width, LaneK);
    end

    // ---- Encode, physical RAM ---------------------------------------------

    logic [CodeW-1:0] wcode, raw, fix_code, held_code_q, held_fix;
    logic [Width-1:0] fix_data, held_data;
    logic [Lanes-1:0] fix_single, fix_double, held_single, held_double;

    for (genvar l = 0; l < Lanes; l++) begin : g_lane
      prim_secded_enc #(
        .K(LaneK),
        .R(LaneR)
      ) u_enc (
        .data_i(wdata_i[l*LaneK +: LaneK]),
        .code_o(wcode[l*CodeK +: CodeK])
      );
      prim_secded_dec #(
        .K(LaneK),
        .R(LaneR)
      ) u_dec (
        .code_i  (raw[l*CodeK +: CodeK]),
        .data_o  (fix_data[l*LaneK +: LaneK]),
        .code_o  (fix_code[l*CodeK +: CodeK]),
        .single_o(fix_single[l]),
        .double_o(fix_double[l])
      );
      if (Hold) begin : g_hold
        prim_secded_dec #(
          .K(LaneK),
          .R(LaneR)
        ) u_dec_held (
          .code_i  (held_code_q[l*CodeK +: CodeK]),
          .data_o  (held_data[l*LaneK +: LaneK]),
          .code_o  (held_fix[l*CodeK +: CodeK]),
          .single_o(held_single[l]),
          .double_o(held_double[l])
        );
      end
    end
    // Once, not per lane: one driver for each whole vector.
    if (!Hold) begin : g_no_hold
      assign held_data   = '0;
      assign held_fix    = '0;
      assign held_single = '0;
      assign held_double = '0;
    end

    logic scrub, wb, pwe;
    logic [AddrW-1:0] scrub_addr_q, scrub_addr_d, praddr, pwaddr;
    logic [CodeW-1:0] pwdata;
    logic user_q, hit_q, any_q, held_bad_q;
    logic [AddrW-1:0] rd_addr_q;
    logic any_single, any_double, checked;

    assign scrub  = ~re_i;
    assign praddr = re_i ? raddr_i : scrub_addr_q;

    assign any_single = |fix_single;
    assign any_double = |fix_double;
    // A scrub read of an address written in the same cycle (by the user or
    // by a write-back) saw the old, dead word: not checked.
    assign checked    = any_q & (user_q | ~hit_q);
    assign wb         = checked & ~hit_q & any_single & ~any_double & ~we_i;

    assign pwe    = we_i | wb;
    assign pwaddr = we_i ? waddr_i : rd_addr_q;
    assign pwdata = we_i ? wcode : fix_code;

    match_bank_ram #(
      .Width(CodeW),
      .Depth(Depth)
    ) u_ram (
      .clk_i,
      .we_i   (pwe),
      .waddr_i(pwaddr),
      .wdata_i(pwdata),
      .re_i   (1'b1),  // user read or scrub read, every cycle
      .raddr_i(praddr),
      .rdata_o(raw)
    );

    always_comb begin
      scrub_addr_d = scrub_addr_q;
      if (scrub) begin
        scrub_addr_d = (scrub_addr_q == AddrW'(Depth - 1)) ? '0 : scrub_addr_q + 1'b1;
      end
    end

    // ---- Output ---------------------------------------------------------------

    logic held_corr, held_uncorr, held_mm;
    if (Hold) begin : g_out_hold
      // Set while the held word is known bad, so it is counted once.
      prim_tmr_reg #(
        .Width(1),
        .Tmr(Tmr)
      ) u_held_bad_reg (
        .clk_i,
        .rst_ni,
        .d_i(~user_q & (|held_double)),
        .q_o(held_bad_q),
        .mismatch_o(held_mm)
      );

      assign rdata_o     = user_q ? fix_data : held_data;
      assign held_corr   = ~user_q & (|held_single) & ~(|held_double);
      assign held_uncorr = ~user_q & (|held_double) & ~held_bad_q;
      always_ff @(posedge clk_i or negedge rst_ni) begin
        if (!rst_ni) begin
          held_code_q <= '0;
        end else begin
          held_code_q <= user_q ? fix_code : held_fix;
        end
      end
    end else begin : g_out_direct
      assign rdata_o     = fix_data;
      assign held_corr   = 1'b0;
      assign held_uncorr = 1'b0;
      assign held_mm     = 1'b0;
      assign held_bad_q  = 1'b0;
      logic unused_held;
      assign unused_held = ^{held_code_q, held_data, held_fix, held_single, held_double,
                             held_bad_q};
      assign held_code_q = '0;
    end

    assign corr_o   = (checked & any_single & ~any_double) | held_corr;
    assign uncorr_o = (checked & any_double) | held_uncorr;

    // ---- Control flops (TMR at Tmr = 1) -------------------------------------

    logic sweep_d;
    assign sweep_d = scrub & (scrub_addr_q == AddrW'(Depth - 1));

    // The scrubber and read tracking: one register.  No word is checked in
    // the cycle after reset (any resets to 0; the read register may hold
    // anything).
    typedef struct packed {
      logic             sweep;
      logic             any;
      logic             hit;
      logic             user;
      logic [AddrW-1:0] rd_addr;
      logic [AddrW-1:0] scrub_addr;
    } ctrl_t;

    ctrl_t ctrl_d, ctrl_q;
    logic ctrl_mm;

    assign ctrl_d.sweep      = sweep_d;
    assign ctrl_d.any        = 1'b1;
    assign ctrl_d.hit        = pwe & (pwaddr == praddr);
    assign ctrl_d.user       = re_i;
    assign ctrl_d.rd_addr    = praddr;
    assign ctrl_d.scrub_addr = scrub_addr_d;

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

    assign sweep_o      = ctrl_q.sweep;
    assign any_q        = ctrl_q.any;
    assign hit_q        = ctrl_q.hit;
    assign user_q       = ctrl_q.user;
    assign rd_addr_q    = ctrl_q.rd_addr;
    assign scrub_addr_q = ctrl_q.scrub_addr;

    assign tmr_err_o = ctrl_mm | held_mm;
  end

endmodule
