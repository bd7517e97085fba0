# Waivers of coverage holes (siftqual coverage closure --waivers coverage/waivers.yaml).
#
# Each waiver accepts the holes whose names match `what` (an fnmatch pattern, or a
# list of them sharing one rationale) over the hole names of closure.json: a test ID
# such as "regress:top.long_run", a functional bin "group.coverpoint.label", or a code
# hole "code:<module>:<type>:<file>:<line>:<what>" (file relative to the repository;
# <what> is a line or branch point's kind, a cover's name, or a toggled signal with
# all its bits).  `requirement` limits a waiver to one requirement.  A waiver without
# `rationale` or `approved_by` (a role, not a person) is rejected by the check, and a
# waiver that matches no hole is listed as unused: delete it.
#
# How these were written: every hole left after make qualify's runs (smoke on base
# and hardened, the upset tests on tmr and ecc, the block-level regression, five
# campaigns) was read against the RTL, one signal at a time.  A hole that a test could
# reach got a test (ConfigExtremesTest, RegisterReadbackTest, SparseStreamTest,
# KeypointFloodTest, FifoFullTest, the upset and block entries); what is left is one
# of the reasons below.  Line and branch holes are named by line, so an edit of the
# RTL that moves them reopens them for review.  Toggle holes are named by module and
# signal (any line): each rationale names the bits it covers, and a hole whose bits
# differ from the rationale's is a reason to reopen it.
waivers:
  # ---- line and branch holes ---------------------------------------------------------
  - what:
      - "code:match_top:toggle:*:cfg_clamp_i"
      - "code:match_top:toggle:*:tmr_err_i"
      - "code:match_regs:toggle:*:cfg_clamp_i"
    rationale: >-
      The inputs by which the pipeline top (dut/top, REQ-TOP-3) reports a saturating
      write and a TMR disagreement in its own register windows to the matching core's
      CFG_CLAMPED and TMR_MISMATCH; a matching core of its own, as its regression and
      campaigns build it, ties them to 0.  dut/top/dv/test_siftqual_top.py
      (test_register_configuration_and_saturation) drives cfg_clamp_i through the top
      and checks CFG_CLAMPED against the model; tmr_err_i rises only in a hardened top
      under an upset.
    approved_by: verification lead
  - what:
      - "code:match_tx:toggle:*:rec_flag"
    rationale: >-
      rec_flag is the mask OR-ed into a record's first byte as it leaves (REQ-KPS-4):
      one bit, FlagByteBit (bit 1798 of the record, bit 6 of byte 0), is
      `front_cnt_q == 0 && flags != 0`; the other seven are constant 0 by
      construction.  The one bit toggles in LateFlagsTest (uvm_smoke), and the
      assertion RecFlag_A checks it on every record sent.
    approved_by: verification lead
  - what:
      - "code:match_engine:line:dut/match/rtl/match_engine.sv:260:case"
      - "code:match_tx:line:dut/match/rtl/match_tx.sv:291:case"
      - "code:eth_udp_tx:line:dut/eth/rtl/eth_udp_tx.sv:199:case"
      - "code:match_top:line:dut/match/rtl/match_top.sv:359:case"
    rationale: >-
      The `default` arm of a `unique case` over an FSM state register.  Every state
      transition produces a named state, so only an upset can reach the arm (it
      returns the FSM to idle).  In the SEU campaigns an illegal encoding stops the run
      as a crash (fault_injection/harness/fi_checks.sv), and make qualify's
      control-class campaign records such crashes (campaign.class_x_outcome.control/crash).
    approved_by: verification lead
  - what:
      - "code:match_kp_filter:line:dut/match/rtl/match_kp_filter.sv:319:case"
      - "code:match_budget:line:dut/match/rtl/match_budget.sv:274:case"
    rationale: >-
      The `default` arm of a case over a state register whose states fill its
      encoding: match_kp_filter has 8 states in 3 bits, match_budget 4 in 2 bits.  No
      value of the register reaches the arm, not even an upset (a flipped state bit
      gives another legal state; the SEU campaigns' control class measures what that
      does).  The arm stays so that the case is complete for lint and a state added
      later has a safe fallback.
    approved_by: verification lead
  - what:
      - "code:match_l1_dist:line:dut/match/rtl/match_l1_dist.sv:40:block"
      - "code:match_l1_dist:line:dut/match/rtl/match_l1_dist.sv:44:block"
      - "code:match_l1_dist:line:dut/match/rtl/match_l1_dist.sv:46:block"
      - "code:match_l1_dist:branch:dut/match/rtl/match_l1_dist.sv:47:if"
      - "code:match_l1_dist:branch:dut/match/rtl/match_l1_dist.sv:47:else"
    rationale: >-
      The bodies of the constant functions is_reg() and latency(), which size the
      adder tree's pipeline (localparam Latency).  They are evaluated at elaboration;
      Verilator instruments their lines, but nothing calls them at run time.
    approved_by: verification lead
  - what:
      - "code:match_kp_filter:branch:dut/match/rtl/match_kp_filter.sv:198:cond_then"
    rationale: >-
      sat_inc() at 2^32 - 1: a frame of 4.3e9 keypoints (34 s of stream at 125 MHz,
      hours of simulation).  Frames within REQ-SYS-1 sizes hold far fewer.  The same
      saturating increment in match_regs is checked at 2^32 - 1 by regs.counters,
      which make qualify runs.
    approved_by: verification lead
  - what:
      - "code:match_tx:branch:dut/match/rtl/match_tx.sv:284:else"
    rationale: >-
      StDesc waiting for eth_udp_tx: match_tx enters StDesc two cycles after the last
      payload byte of the previous packet was accepted.  By then eth_udp_tx is back in
      StIdle, where s_hdr_ready_o is high, because a match_tx packet never needs
      padding (its UDP payload is at least 32 bytes, the 16-byte header plus one
      16-byte record or FRAME_END).  The wait is there for an eth_udp_tx that is slower
      than this one.
    approved_by: verification lead

  # ---- toggle: fields wider than any value they can hold (structural) ----------------
  - what:
      - "code:match_engine:toggle:*:res_data_o.x"
      - "code:match_engine:toggle:*:desc_q.res_data.x"
      - "code:match_engine:toggle:*:res_data_o.y"
      - "code:match_engine:toggle:*:desc_q.res_data.y"
      - "code:match_engine:toggle:*:res_data_o.prev_x"
      - "code:match_engine:toggle:*:desc_q.res_data.prev_x"
      - "code:match_engine:toggle:*:res_data_o.prev_y"
      - "code:match_engine:toggle:*:desc_q.res_data.prev_y"
      - "code:match_engine:toggle:*:res_data_d.x"
      - "code:match_engine:toggle:*:desc_d.res_data.x"
      - "code:match_engine:toggle:*:res_data_d.y"
      - "code:match_engine:toggle:*:desc_d.res_data.y"
      - "code:match_engine:toggle:*:res_data_d.prev_x"
      - "code:match_engine:toggle:*:desc_d.res_data.prev_x"
      - "code:match_engine:toggle:*:res_data_d.prev_y"
      - "code:match_engine:toggle:*:desc_d.res_data.prev_y"
      - "code:match_top:toggle:*:res_data.x"
      - "code:match_top:toggle:*:res_data.y"
      - "code:match_top:toggle:*:res_data.prev_x"
      - "code:match_top:toggle:*:res_data.prev_y"
      - "code:match_top:toggle:*:m_data.x"
      - "code:match_top:toggle:*:m_data.y"
      - "code:match_top:toggle:*:m_data.prev_x"
      - "code:match_top:toggle:*:m_data.prev_y"
      - "code:match_engine:toggle:*:res_data_o.distance"
      - "code:match_engine:toggle:*:desc_q.res_data.distance"
      - "code:match_engine:toggle:*:res_data_d.distance"
      - "code:match_engine:toggle:*:desc_d.res_data.distance"
    rationale: >-
      Bits 15:11 of the u16 coordinate fields and bits 31:21 of the u32 distance field
      of a match record (REQ-TX-7) are zero extension.  A coordinate has 11 bits
      (REQ-REC-1), and the engine's distance has DistW = 21 bits
      (136 x 8191 = 1,113,976 < 2^21).
    approved_by: verification lead
  - what:
      - "code:match_top:toggle:*:res_data.distance"
      - "code:match_top:toggle:*:m_data.distance"
      - "code:match_top:toggle:*:unused_d1"
    rationale: >-
      Bits 31:21 are zero extension (see the engine's distance).  Bits 20:16 are a
      match's distance of 65,536 and more.  A match needs a distance at or below
      match_threshold, whose 18 bits (REQ-SYS-3) allow up to 262,143.  The streams give
      such distances only to keypoints that do not match (ConfigExtremesTest's
      all-8191 descriptor toggles the l1_dist and engine bits).  unused_d1 is the lint
      sink of the same d1 bits.
    approved_by: verification lead
  - what:
      - "code:match_engine:toggle:*:res_data_o.slot"
      - "code:match_engine:toggle:*:desc_q.res_data.slot"
      - "code:match_engine:toggle:*:res_data_o.prev_slot"
      - "code:match_engine:toggle:*:desc_q.res_data.prev_slot"
      - "code:match_engine:toggle:*:res_data_d.slot"
      - "code:match_engine:toggle:*:desc_d.res_data.slot"
      - "code:match_engine:toggle:*:res_data_d.prev_slot"
      - "code:match_engine:toggle:*:desc_d.res_data.prev_slot"
      - "code:match_top:toggle:*:res_data.slot"
      - "code:match_top:toggle:*:res_data.prev_slot"
      - "code:match_top:toggle:*:m_data.slot"
      - "code:match_top:toggle:*:m_data.prev_slot"
      - "code:match_tx:toggle:*:rec_slot_o"
      - "code:match_tx:toggle:*:rd_slot_q"
      - "code:match_tx:toggle:*:ctrl_q.rd_slot"
      - "code:match_tx:toggle:*:rd_slot_d"
      - "code:match_tx:toggle:*:ctrl_d.rd_slot"
      - "code:match_tx:toggle:*:first_q"
      - "code:match_tx:toggle:*:ctrl_q.first"
      - "code:match_tx:toggle:*:first_d"
      - "code:match_tx:toggle:*:ctrl_d.first"
      - "code:match_tx:toggle:*:plan_first"
      - "code:match_tx:toggle:*:kp_next"
      - "code:match_tx:toggle:*:m_left"
      - "code:match_tx:toggle:*:m_next"
      - "code:match_tx:toggle:*:n_rec_q"
      - "code:match_tx:toggle:*:ctrl_q.n_rec"
      - "code:match_tx:toggle:*:n_rec_d"
      - "code:match_tx:toggle:*:ctrl_d.n_rec"
      - "code:match_tx:toggle:*:n_match_q"
      - "code:match_tx:toggle:*:ctrl_q.n_match"
      - "code:match_tx:toggle:*:n_match_d"
      - "code:match_tx:toggle:*:ctrl_d.n_match"
      - "code:match_top:toggle:*:fend.kp_stored"
      - "code:match_top:toggle:*:fend.n_matches"
      - "code:match_top:toggle:*:fend.prev_stored"
      - "code:match_tx:toggle:*:fend_q.kp_stored"
      - "code:match_tx:toggle:*:ctrl_q.fend.kp_stored"
      - "code:match_tx:toggle:*:fend_q.n_matches"
      - "code:match_tx:toggle:*:ctrl_q.fend.n_matches"
      - "code:match_tx:toggle:*:fend_q.prev_stored"
      - "code:match_tx:toggle:*:ctrl_q.fend.prev_stored"
      - "code:match_tx:toggle:*:fend_d.kp_stored"
      - "code:match_tx:toggle:*:ctrl_d.fend.kp_stored"
      - "code:match_tx:toggle:*:fend_d.n_matches"
      - "code:match_tx:toggle:*:ctrl_d.fend.n_matches"
      - "code:match_tx:toggle:*:fend_d.prev_stored"
      - "code:match_tx:toggle:*:ctrl_d.fend.prev_stored"
      - "code:match_kp_filter:toggle:*:cfg_i.feature_limit"
      - "code:match_regs:toggle:*:cfg_o.feature_limit"
      - "code:match_regs:toggle:*:cfg_q.frame.feature_limit"
      - "code:match_regs:toggle:*:cfg_d.feature_limit"
      - "code:match_regs:toggle:*:live_d.feature_limit"
      - "code:match_regs:toggle:*:live_q.feature_limit"
      - "code:match_regs:toggle:*:w_limit"
      - "code:match_regs:toggle:*:written.feature_limit"
      - "code:match_top:toggle:*:cfg.feature_limit"
      - "code:match_budget:toggle:*:guarantee"
    rationale: >-
      Slot numbers, record and match counts, and feature_limit are bounded by the
      build's LimitMax, which is 64 in every simulation build of the qualification
      (FEATURE_LIMIT saturates to LimitMax, REQ-REG-1).  Their bits above 6 (above 7
      for the 2 x LimitMax packet indices) are therefore 0, and so are the bits above
      2 of the feature budget's guarantee, ceil(feature_limit / 16) <= 4 (REQ-MATCH-3).  The slot and count fields
      are sized for LimitMax 4096 (CntW = 13, u16 on the wire).  Those bits toggle in
      the LimitMax 4096 build: top_default.defaults_modest in the nightly profile, and
      test_match_top[default] in make test.
    approved_by: verification lead
  - what:
      - "code:eth_udp_tx:toggle:*:s_udp_payload_len_i"
      - "code:eth_udp_tx:toggle:*:pay_len_q"
      - "code:eth_udp_tx:toggle:*:ctrl_q.pay_len"
      - "code:eth_udp_tx:toggle:*:pay_len_d"
      - "code:eth_udp_tx:toggle:*:ctrl_d.pay_len"
      - "code:eth_udp_tx:toggle:*:cnt_q"
      - "code:eth_udp_tx:toggle:*:ctrl_q.cnt"
      - "code:eth_udp_tx:toggle:*:cnt_d"
      - "code:eth_udp_tx:toggle:*:ctrl_d.cnt"
      - "code:eth_udp_tx:toggle:*:frame_last_q"
      - "code:eth_udp_tx:toggle:*:ctrl_q.frame_last"
      - "code:eth_udp_tx:toggle:*:frame_last_d"
      - "code:eth_udp_tx:toggle:*:ctrl_d.frame_last"
      - "code:eth_udp_tx:toggle:*:frame_last_in"
      - "code:eth_udp_tx:toggle:*:pay_last_q"
      - "code:eth_udp_tx:toggle:*:ctrl_q.pay_last"
      - "code:eth_udp_tx:toggle:*:pay_last_d"
      - "code:eth_udp_tx:toggle:*:ctrl_d.pay_last"
      - "code:eth_udp_tx:toggle:*:pay_last_in"
      - "code:eth_udp_tx:toggle:*:ip_total_len"
      - "code:eth_udp_tx:toggle:*:udp_len"
      - "code:match_tx:toggle:*:kp_per"
    rationale: >-
      Lengths bounded by tx_max_payload, whose 11 bits (REQ-SYS-3) cap a UDP payload
      at 2047 bytes and an Ethernet frame at 2089 bytes.  The upper bits of the 16-bit
      length ports and counters (payload length 15:11, byte counters 16:12, IP and UDP
      lengths 15:12) are therefore 0 in the core.  eth_udp_tx's block tests use
      lengths of the same range.  kp_per = (tx_max_payload - 16) / 225 <= 8 leaves its
      bits 6:4 at 0.
    approved_by: verification lead
  - what:
      - "code:eth_udp_tx:toggle:*:ip_sum"
      - "code:eth_udp_tx:toggle:*:ip_sum_f1"
    rationale: >-
      Carry headroom of the IPv4 header checksum.  ip_sum is 20 bits, for any ten
      16-bit words.  Three of the header's words are fixed: 0x4500, the DF flag
      0x4000, and TTL/protocol 0x4011.  With every other word at 0xFFFF and a total
      length of at most 2075, the sum is at most 0x5CD27 < 2^19, so bit 19 is 0.
      ip_sum_f1 bit 16 is the carry out of the first fold.  It needs the low half of
      the sum within 5 of 0xFFFF, and no header of the runs fell in that window.  The
      second fold that adds the carry back (ip_sum_f2) is covered.
    approved_by: verification lead
  - what:
      - "code:match_tx:toggle:*:fend_bytes"
      - "code:match_tx:toggle:*:sq_hdr"
    rationale: >-
      fend_bytes 31:0 is the FRAME_END payload's reserved u32, which is 0 by REQ-TX-8.
      Its other hole bits are the u16 count fields bounded as above: counts up to
      LimitMax, and suppressed or over-limit counts below 2^k for the streams run.
      sq_hdr 31:23 is bits 15:7 of the header's `first` field, which is at most
      2 x LimitMax.  sq_hdr 63:55 is bits 15:7 of the packet sequence number, which
      are counter headroom: fewer than 128 packets a run.
    approved_by: verification lead
  - what:
      - "code:match_engine:toggle:*:d1_x256"
    rationale: >-
      d1 x 256 for the ratio test (REQ-MATCH-7) is a left shift by 8, so its bits 7:0
      are constant 0.
    approved_by: verification lead
  - what:
      - "code:match_kp_filter:toggle:*:g_supp"
      - "code:match_kp_filter:toggle:*:r2"
    rationale: >-
      Bit 1 of a square: n^2 mod 4 is 0 or 1 for every integer n, so bit 1 of dx^2,
      dy^2 and radius^2 (the suppression distance test, REQ-MATCH-2) is always 0.
    approved_by: verification lead
  - what:
      - "code:prim_secded_enc:toggle:*:g_chk"
      - "code:prim_secded_dec:toggle:*:g_syn"
    rationale: >-
      `mask` of each check or syndrome bit is a row of the Hsiao parity-check matrix,
      a constant set by elaboration (REQ-HARD-3).  Its bits never change.
    approved_by: verification lead
  - what:
      - "code:match_l1_dist:toggle:*:g_lvl"
    rationale: >-
      The adder tree pads the 136 descriptor differences to 256 leaves.  Nodes 5 to 7
      of level 5 and node 3 of level 6 sum padding zeros only, so all their bits are
      constant.  Level-5 node 4, level-6 node 2 and level-7 node 1 sum 8 real leaves
      (indices 128 to 135), at most 8 x 8191 = 65,528 < 2^16, so their bits from 16
      up are 0.  A level's width (13 + level) is sized for a node of all real leaves.
    approved_by: verification lead
  - what:
      - "code:match_engine:toggle:*:l1_dist"
    rationale: >-
      Bit 20 of the distance of ways 1 to 3, which exist only in the P = 4 builds
      (top_smoke, top_upsets).  It needs a descriptor pair more than 2^20 apart, and
      only ConfigExtremesTest's all-zeros/all-8191 pair is; that test runs on the
      P = 1 build, where way 0's bit 20 toggles.  The four ways are instances of the
      same match_l1_dist, and its own top bit toggles in that test and in
      regress:l1_dist.distances.
    approved_by: verification lead
  - what:
      - "code:match_engine:toggle:*:g_tree"
      - "code:match_engine:toggle:*:row_best_q.j1"
    rationale: >-
      The engine's way-reduction tree (P = 1 and P = 4 builds).  A leaf is one way's
      candidate of the row: its d2 is the constant DistInf, and its j1 is the
      constant way number k.  A merged node's j1 is one of the ways below it, so it is
      below P.  row_best_q.j1 is a way number (0 to P - 1) held in a slot-wide field,
      so with P <= 4 its bits from 2 up are 0.
    approved_by: verification lead
  - what:
      - "code:match_fifo:toggle:*:ram_cnt_q"
      - "code:match_fifo:toggle:*:ctrl_q.ram_cnt"
      - "code:match_fifo:toggle:*:ram_cnt_d"
      - "code:match_fifo:toggle:*:ctrl_d.ram_cnt"
    rationale: >-
      Words in the FIFO's RAM, not counting the output register: when the FIFO is full
      (FifoFullTest, count_o = 64) one word sits in the output register, so the RAM
      holds at most Depth - 1 = 63 and bit 6 stays 0.
    approved_by: verification lead
  - what:
      - "code:match_ecc_ram:toggle:*:g_ecc.ctrl_d.any"
    rationale: >-
      The next-state value of match_ecc_ram's "a word was read since reset" flag is the
      constant 1 (the flop itself, ctrl_q.any, rises once after reset and is covered):
      a constant has no toggle to cover.
    approved_by: verification lead
  - what:
      - "code:match_ecc_ram:toggle:*:g_ecc.held_single"
      - "code:match_ecc_ram:toggle:*:g_ecc.held_double"
      - "code:match_ecc_ram:toggle:*:g_ecc.held_bad_q"
      - "code:match_ecc_ram:toggle:*:g_ecc.held_corr"
      - "code:match_ecc_ram:toggle:*:g_ecc.g_out_direct.unused_held"
    rationale: >-
      The output-hold path of match_ecc_ram exists only with Hold = 1 (the match FIFO,
      2 lanes).  In the bank RAMs (Hold = 0, 25 lanes, generate branch g_out_direct)
      these nets are tied off and unused, so they are constant there.  In the FIFO
      shape, ecc_ram's tests toggle them (regress:ecc_ram, FIFO parameter set).
    approved_by: verification lead

  - what:
      - "code:match_tx:toggle:*:unused_eth_err"
    rationale: >-
      eth_udp_tx's err_payload_o (a payload longer or shorter than its header said),
      taken into a lint sink by match_tx.  match_tx always sends exactly the length it
      declares, so the error never rises in the core.  eth_udp_tx's block test
      payload_tlast_mismatch raises it (regress:eth_udp_tx, make qualify).
    approved_by: verification lead

  # ---- toggle: counter headroom -------------------------------------------------------
  - what:
      - "code:match_regs:toggle:*:frames_q"
      - "code:match_regs:toggle:*:frames_d"
      - "code:match_regs:toggle:*:kp_over_q"
      - "code:match_regs:toggle:*:kp_over_d"
      - "code:match_regs:toggle:*:kp_stored_q"
      - "code:match_regs:toggle:*:kp_stored_d"
      - "code:match_regs:toggle:*:matches_q"
      - "code:match_regs:toggle:*:matches_d"
      - "code:match_regs:toggle:*:clamped_q"
      - "code:match_regs:toggle:*:clamped_d"
      - "code:match_regs:toggle:*:stream_err_q"
      - "code:match_regs:toggle:*:stream_err_d"
      - "code:match_regs:toggle:*:tx_bytes_q"
      - "code:match_regs:toggle:*:tx_bytes_d"
      - "code:match_regs:toggle:*:tx_packets_q"
      - "code:match_regs:toggle:*:tx_packets_d"
      - "code:match_regs:toggle:*:ecc_corr_q"
      - "code:match_regs:toggle:*:ecc_corr_d"
      - "code:match_regs:toggle:*:ecc_uncorr_q"
      - "code:match_regs:toggle:*:ecc_uncorr_d"
      - "code:match_regs:toggle:*:scrub_q"
      - "code:match_regs:toggle:*:scrub_d"
      - "code:match_regs:toggle:*:tmr_mism_q"
      - "code:match_regs:toggle:*:tmr_mism_d"
      - "code:match_regs:toggle:*:f_kp_over_limit_i"
      - "code:match_regs:toggle:*:ctrl_q.frames_out"
      - "code:match_regs:toggle:*:ctrl_d.frames_out"
      - "code:match_regs:toggle:*:ctrl_q.kp_over_limit"
      - "code:match_regs:toggle:*:ctrl_d.kp_over_limit"
      - "code:match_regs:toggle:*:ctrl_q.kp_stored"
      - "code:match_regs:toggle:*:ctrl_d.kp_stored"
      - "code:match_regs:toggle:*:ctrl_q.matches_out"
      - "code:match_regs:toggle:*:ctrl_d.matches_out"
      - "code:match_regs:toggle:*:ctrl_q.cfg_clamped"
      - "code:match_regs:toggle:*:ctrl_d.cfg_clamped"
      - "code:match_regs:toggle:*:ctrl_q.kp_stream_errors"
      - "code:match_regs:toggle:*:ctrl_d.kp_stream_errors"
      - "code:match_regs:toggle:*:ctrl_q.tx_bytes"
      - "code:match_regs:toggle:*:ctrl_d.tx_bytes"
      - "code:match_regs:toggle:*:ctrl_q.tx_packets"
      - "code:match_regs:toggle:*:ctrl_d.tx_packets"
      - "code:match_regs:toggle:*:ctrl_q.ecc_uncorrectable"
      - "code:match_regs:toggle:*:ctrl_d.ecc_uncorrectable"
      - "code:match_regs:toggle:*:ctrl_q.scrub_passes"
      - "code:match_regs:toggle:*:ctrl_d.scrub_passes"
      - "code:match_regs:toggle:*:ctrl_q.kp_in"
      - "code:match_regs:toggle:*:ctrl_d.kp_in"
      - "code:match_regs:toggle:*:ctrl_q.kp_suppressed"
      - "code:match_regs:toggle:*:ctrl_d.kp_suppressed"
      - "code:match_regs:toggle:*:corr_q.ecc_corrected"
      - "code:match_regs:toggle:*:corr_d.ecc_corrected"
      - "code:match_regs:toggle:*:corr_q.tmr_mismatch"
      - "code:match_regs:toggle:*:corr_d.tmr_mismatch"
      - "code:match_regs:toggle:*:f_kp_in_i"
      - "code:match_regs:toggle:*:f_kp_suppressed_i"
      - "code:match_kp_filter:toggle:*:kp_in_o"
      - "code:match_kp_filter:toggle:*:kp_in_q"
      - "code:match_kp_filter:toggle:*:ctrl_q.kp_in"
      - "code:match_kp_filter:toggle:*:kp_in_d"
      - "code:match_kp_filter:toggle:*:ctrl_d.kp_in"
      - "code:match_kp_filter:toggle:*:kp_suppressed_o"
      - "code:match_kp_filter:toggle:*:kp_sup_q"
      - "code:match_kp_filter:toggle:*:ctrl_q.kp_sup"
      - "code:match_kp_filter:toggle:*:kp_sup_d"
      - "code:match_kp_filter:toggle:*:ctrl_d.kp_sup"
      - "code:match_kp_filter:toggle:*:kp_over_limit_o"
      - "code:match_kp_filter:toggle:*:kp_over_q"
      - "code:match_kp_filter:toggle:*:ctrl_q.kp_over"
      - "code:match_kp_filter:toggle:*:kp_over_d"
      - "code:match_kp_filter:toggle:*:ctrl_d.kp_over"
      - "code:match_top:toggle:*:f_kp_in"
      - "code:match_top:toggle:*:f_kp_sup"
      - "code:match_top:toggle:*:f_kp_over"
      - "code:match_top:toggle:*:fend.kp_suppressed"
      - "code:match_tx:toggle:*:fend_q.kp_suppressed"
      - "code:match_tx:toggle:*:ctrl_q.fend.kp_suppressed"
      - "code:match_tx:toggle:*:fend_d.kp_suppressed"
      - "code:match_tx:toggle:*:ctrl_d.fend.kp_suppressed"
      - "code:match_tx:toggle:*:ident_q"
      - "code:match_tx:toggle:*:ctrl_q.ident"
      - "code:match_tx:toggle:*:ident_d"
      - "code:match_tx:toggle:*:ctrl_d.ident"
      - "code:match_tx:toggle:*:seq_q"
      - "code:match_tx:toggle:*:ctrl_q.seq"
      - "code:match_tx:toggle:*:seq_d"
      - "code:match_tx:toggle:*:ctrl_d.seq"
    rationale: >-
      Upper bits of event counters: the 32-bit status counters (REQ-STAT-1,
      REQ-HARD-7), the 32-bit per-frame keypoint counts, and the 16-bit IP
      identification and packet sequence numbers (REQ-TX-3, REQ-TX-5).  A count
      reaches bit k only after 2^k events, and the qualification streams have at most
      65,550 keypoints, about 40 frames and a few hundred packets a run.  Each counter
      is one saturating adder whose low bits toggle.  The adders' carries into the top
      bits and their saturation at 2^32 - 1 are driven directly by regs.counters (30
      frames of random counts up to 2^20, then two frames of 2^32 - 1 keypoints),
      which make qualify runs.  KeypointFloodTest carries the per-frame keypoint
      counts past 2^16.
    approved_by: verification lead

  # ---- toggle: upset-only error nets --------------------------------------------------
  - what:
      - "code:match_ecc_ram:toggle:*:g_ecc.fix_double"
      - "code:match_regs:toggle:*:ecc_corr_i"
      - "code:match_regs:toggle:*:ecc_uncorr_i"
      - "code:match_top:toggle:*:ecc_corr_n"
      - "code:match_top:toggle:*:ecc_uncorr_n"
    rationale: >-
      The per-lane double-error flags of lanes 1 to 24 of the bank SECDED words, and
      the upper bits of the per-cycle event counts (two or more corrections, or
      uncorrectable words, in one cycle).  The upset tests strike one upset at a time
      into random words, and their double errors go into lane 0.  The 25 lanes are 25
      instances of one prim_secded_dec.  Its double-error output is checked for both
      lane codes by regress:secded_dec.matches_model (a sample of double-bit errors
      against the exhaustively checked model; make qualify runs it) and in lane 0 of
      the core.  The
      count adders are 8 bits wide for up to P + 1 = 5 simultaneous events (bits 7:3
      are 0 for any input).
    approved_by: verification lead

  - what:
      - "code:match_engine:toggle:*:l1_tmr_err"
    rationale: >-
      One TMR mismatch flag per bank way: bits 1..3 exist only in a P 4 build.  make
      qualify's P 4 build is the block regression's engine_all on the base variant
      (Tmr 0: no copies to disagree, the flags are constant 0); its hardened upset
      tests run at P 1, where the deck of every TMR register strikes way 0's L1
      register and toggles bit 0.  The four-way upsets are the nightly profile's
      top_upsets_ways (siftqual regress --profile nightly --variant hardened).
    approved_by: verification lead

  # ---- functional: outside the qualification's scope ---------------------------------
  - what:
      - "hardened.variant.tmr"
      - "hardened.variant.ecc"
    requirement: REQ-HARD-7
    rationale: >-
      make qualify regresses the two flight candidates, base and hardened (TMR and
      ECC together, HW_VARIANT 3).  The tmr-only and ecc-only builds are design-space
      points for the synthesis trade-off.  They run in make test: test_match_top_harness
      checks each variant's bytes, counters and cycle stamps against the model and the
      base variant, and its HW_VARIANT.  Their upset tests are in the nightly profile
      (siftqual regress --profile nightly --variant tmr|ecc: top_upsets and
      top_uncorrectable).  Running them in make qualify as well would take it past its
      20 minutes on two cores.
    approved_by: verification lead

  # ---- campaign cross: class x outcome combinations the design cannot produce ---------
  - what:
      - "campaign.class_x_outcome.memory/crash"
      - "campaign.class_x_outcome.descriptor/crash"
      - "campaign.class_x_outcome.configuration/crash"
    requirement: REQ-FI-4
    rationale: >-
      A crash is an illegal FSM encoding stopped by fi_checks.sv, or a simulator
      abort.  Only control-class sites hold FSM state.  A memory, descriptor or
      configuration upset changes data that the next-state functions only compare, and
      those functions produce named states only.  The control-class campaign of make
      qualify shows the crash outcome exists (control/crash covered), and
      test_known_outcomes::test_base_variant_classes predicts one.
    approved_by: verification lead
  - what:
      - "campaign.class_x_outcome.memory/hang"
      - "campaign.class_x_outcome.descriptor/hang"
    requirement: REQ-FI-4
    rationale: >-
      No loop bound depends on stored data.  A search reads prev_count rows (held in a
      control-class register), whatever the ring buffer's words say.  match_tx sends
      the counts of its control registers, whatever the FIFO records, tx buffers or
      distance pipeline hold.  The descriptor pipeline's valid and side flags were
      struck directly at five cycles each (70 directed upsets of the l1 valid, side and
      result-index registers, all masked, latent or SDC).  Hangs come from control
      state (control/hang covered).
    approved_by: verification lead
  - what:
      - "campaign.class_x_outcome.configuration/detected_uncorrectable"
    requirement: REQ-FI-4
    rationale: >-
      Detection outcomes come from the ECC and TMR status counters.  On the base
      variant, a configuration upset cannot raise them (they are control-class
      registers, and nothing feeds them).  On the hardened variant every configuration
      register is TMR (REQ-HARD-1), so a single upset is always outvoted and counted as
      corrected.
    approved_by: verification lead
  - what:
      - "campaign.class_x_outcome.configuration/hang"
    requirement: REQ-FI-4
    rationale: >-
      No configuration value can stop the core: every configuration register feeds
      comparisons (threshold, ratio, radius, feature_limit), header bytes (addresses
      and ports), or the packet plan.  The plan gives at least one keypoint and one
      match per packet for any tx_max_payload, even one below 241 that only an upset
      can produce (match_tx.sv, kp_per and match_per, REQ-TX-6).  The configuration
      campaign of make qualify (300 upsets) and the base campaign found SDC, latent and
      masked outcomes only.
    approved_by: verification lead

  # ---- the front end (receiver, demosaic, grey) and the pyramid ------------------------
  # Read against the RTL like the matching core's, on make qualify's smoke runs of
  # uvm_frontend_smoke (frontend_top at 128x64) and uvm_dog_smoke (dog_pyramid at 128x64).
  - what:
      - "code:gvsp_rx_block:line:dut/rx/rtl/gvsp_rx_block.sv:266:case"
    rationale: >-
      The `default` arm of the block engine's state case.  Its eight states fill the three
      bits of the state register, so no value reaches the arm, not even an upset (a flipped
      bit gives another legal state).  The arm keeps the case complete for lint.
    approved_by: verification lead
  - what:
      - "code:gvsp_rx_parse:branch:dut/rx/rtl/gvsp_rx_parse.sv:118:cond_then"
    rationale: >-
      The byte counter of a frame saturates at 2^17 - 1 instead of wrapping back onto
      the header positions.  Only an Ethernet frame of 128 KiB or more reaches it; a MAC
      delivers at most jumbo frames (9 to 16 KiB), and the receiver drops anything beyond
      its 16 KiB buffer as oversize (REQ-RX-18) long before.
    approved_by: verification lead
  - what:
      - "code:frontend_top:toggle:*:bayer_block_id_o"
      - "code:frontend_top:toggle:*:bayer_frame_count_o"
      - "code:frontend_top:toggle:*:m_block_id_o"
      - "code:frontend_top:toggle:*:m_frame_count_o"
      - "code:frontend_top:toggle:*:meta_q"
      - "code:frontend_top:toggle:*:rx_block_id"
      - "code:frontend_top:toggle:*:rx_frame_count"
      - "code:gvsp_rx:toggle:*:dcount"
      - "code:gvsp_rx:toggle:*:fin_cnt"
      - "code:gvsp_rx:toggle:*:fin_commit"
      - "code:gvsp_rx:toggle:*:fin_desc.packet_id"
      - "code:gvsp_rx:toggle:*:fin_est"
      - "code:gvsp_rx:toggle:*:head.block_id"
      - "code:gvsp_rx:toggle:*:head.ndata"
      - "code:gvsp_rx:toggle:*:head.packet_id"
      - "code:gvsp_rx:toggle:*:m_block_id_o"
      - "code:gvsp_rx:toggle:*:m_frame_count_o"
      - "code:gvsp_rx:toggle:*:push_desc.packet_id"
      - "code:gvsp_rx:toggle:*:used"
      - "code:gvsp_rx_block:toggle:*:chk_px_q"
      - "code:gvsp_rx_block:toggle:*:d.bid"
      - "code:gvsp_rx_block:toggle:*:d.cur.block_id"
      - "code:gvsp_rx_block:toggle:*:d.cur.ndata"
      - "code:gvsp_rx_block:toggle:*:d.cur.packet_id"
      - "code:gvsp_rx_block:toggle:*:d.fcnt"
      - "code:gvsp_rx_block:toggle:*:d.fend"
      - "code:gvsp_rx_block:toggle:*:d.last_id"
      - "code:gvsp_rx_block:toggle:*:d.p"
      - "code:gvsp_rx_block:toggle:*:d.prod"
      - "code:gvsp_rx_block:toggle:*:d.take"
      - "code:gvsp_rx_block:toggle:*:desc_i.block_id"
      - "code:gvsp_rx_block:toggle:*:desc_i.ndata"
      - "code:gvsp_rx_block:toggle:*:desc_i.packet_id"
      - "code:gvsp_rx_block:toggle:*:i1c"
      - "code:gvsp_rx_block:toggle:*:iss.bid"
      - "code:gvsp_rx_block:toggle:*:iss.fcnt"
      - "code:gvsp_rx_block:toggle:*:m_bid_q"
      - "code:gvsp_rx_block:toggle:*:m_block_id_o"
      - "code:gvsp_rx_block:toggle:*:m_fcnt_q"
      - "code:gvsp_rx_block:toggle:*:m_frame_count_o"
      - "code:gvsp_rx_block:toggle:*:oc"
      - "code:gvsp_rx_block:toggle:*:q.bid"
      - "code:gvsp_rx_block:toggle:*:q.cur.block_id"
      - "code:gvsp_rx_block:toggle:*:q.cur.ndata"
      - "code:gvsp_rx_block:toggle:*:q.cur.packet_id"
      - "code:gvsp_rx_block:toggle:*:q.fcnt"
      - "code:gvsp_rx_block:toggle:*:q.fend"
      - "code:gvsp_rx_block:toggle:*:q.last_id"
      - "code:gvsp_rx_block:toggle:*:q.p"
      - "code:gvsp_rx_block:toggle:*:q.prod"
      - "code:gvsp_rx_block:toggle:*:q.take"
      - "code:gvsp_rx_block:toggle:*:s1_q.bid"
      - "code:gvsp_rx_block:toggle:*:s1_q.fcnt"
      - "code:gvsp_rx_block:toggle:*:t1"
      - "code:gvsp_rx_block:toggle:*:take"
      - "code:gvsp_rx_desc_q:toggle:*:cnt_q"
      - "code:gvsp_rx_desc_q:toggle:*:count_o"
      - "code:gvsp_rx_desc_q:toggle:*:desc_i.packet_id"
      - "code:gvsp_rx_desc_q:toggle:*:head_o.block_id"
      - "code:gvsp_rx_desc_q:toggle:*:head_o.ndata"
      - "code:gvsp_rx_desc_q:toggle:*:head_o.packet_id"
      - "code:gvsp_rx_desc_q:toggle:*:ram_cnt_q"
      - "code:gvsp_rx_desc_q:toggle:*:rdata_q"
      - "code:gvsp_rx_parse:toggle:*:fin_cnt_o"
      - "code:gvsp_rx_parse:toggle:*:fin_commit_o"
      - "code:gvsp_rx_parse:toggle:*:fin_desc_o.packet_id"
      - "code:gvsp_rx_parse:toggle:*:fin_est_o"
      - "code:gvsp_rx_parse:toggle:*:fin_q.n"
      - "code:gvsp_rx_parse:toggle:*:fin_q.pid"
      - "code:gvsp_rx_parse:toggle:*:fin_q.total"
      - "code:gvsp_rx_parse:toggle:*:pos"
      - "code:gvsp_rx_parse:toggle:*:stored"
      - "code:gvsp_rx_parse:toggle:*:tot"
      - "code:gvsp_rx_parse:toggle:*:ulen"
      - "code:gvsp_rx_parse:toggle:*:w_d.n"
      - "code:gvsp_rx_parse:toggle:*:w_q.n"
      - "code:gvsp_rx_parse:toggle:*:w_q.pid"
      - "code:gvsp_rx_parse:toggle:*:w_q.total"
    rationale: >-
      Counters, identifiers, lengths and queue depths wider than any value the main job's
      front-end streams reach.  uvm_frontend_smoke sends 128x64 frames (8,192 pixels, at
      most 82 payload packets a block), a few dozen blocks, and payloads up to 8,192 bytes
      (one 20,000-byte jumbo packet).  So block_id and frame_count stay below 2^7, packet
      ids below 2^7 (the 2^24-1 packet_id of the faults is a block-level case, below),
      descriptor and ring counts below 2^6, byte positions below 2^15.  Sizes follow
      REQ-SYS-1 (2048x1088: 2,228,224 pixels) and the GVSP fields (16-bit block_id and
      frame_count, 24-bit packet_id).  Each of these is a counter or a copy of one:
      its low bits toggle, and its high bits are the same increment or compare.  The
      values up to full size are checked against the model by the front end's full-size
      capture (dut/frontend/dv test_full_size_capture, make test-slow) and the block tests
      in dut/rx/dv (jumbo packets, packet_id 2^24-1), which make test runs.
    approved_by: verification lead
  - what:
      - "code:dog_pyramid:toggle:*:base_col"
      - "code:dog_pyramid:toggle:*:base_row"
      - "code:dog_pyramid:toggle:*:m_col_o"
      - "code:dog_pyramid:toggle:*:m_row_o"
    rationale: >-
      The pyramid's row and column streams are sized for REQ-SYS-1's largest sensor
      (2048x1088: 11 and 12 bits in octave 0, one bit less per octave).  uvm_dog_smoke runs
      128x64 frames, so octave k's rows stay below 2^(6-k) and its columns below 2^(7-k):
      the bits above are never set.  They are counter bits whose low bits toggle, and
      full-size frames are checked layer by layer against the model by the C++ harness
      (dut/dog/dv test_dog_harness.py test_full_size and test_aspect_extremes, make
      test-slow).
    approved_by: verification lead
  - what:
      - "code:frontend_top:toggle:*:bayer_flags_o"
      - "code:frontend_top:toggle:*:m_flags_o"
      - "code:frontend_top:toggle:*:rx_flags"
      - "code:gvsp_rx:toggle:*:m_flags_o"
      - "code:gvsp_rx_block:toggle:*:m_flags_o"
    rationale: >-
      Frame flag bits 5..15: REQ-RX-14 defines bits 0..4 (MISSING_DATA, TRUNCATED,
      NO_TRAILER, OVERSIZE, DUPLICATE) and keeps the others 0.  The 16-bit field is the
      width the record and the frame metadata carry; nothing sets the reserved bits.
    approved_by: verification lead
  - what:
      - "code:frontend_top:toggle:*:cfg_max_payload_i"
      - "code:frontend_top:toggle:*:cfg_udp_port_i"
      - "code:gvsp_rx:toggle:*:cfg_max_payload_i"
      - "code:gvsp_rx:toggle:*:cfg_udp_port_i"
      - "code:gvsp_rx:toggle:*:fin_desc.max_pay"
      - "code:gvsp_rx:toggle:*:head.max_pay"
      - "code:gvsp_rx:toggle:*:push_desc.max_pay"
      - "code:gvsp_rx_block:toggle:*:d.cur.max_pay"
      - "code:gvsp_rx_block:toggle:*:desc_i.max_pay"
      - "code:gvsp_rx_block:toggle:*:q.cur.max_pay"
      - "code:gvsp_rx_desc_q:toggle:*:desc_i.max_pay"
      - "code:gvsp_rx_desc_q:toggle:*:head_o.max_pay"
      - "code:gvsp_rx_parse:toggle:*:cfg_max_payload_i"
      - "code:gvsp_rx_parse:toggle:*:cfg_udp_port_i"
      - "code:gvsp_rx_parse:toggle:*:fin_desc_o.max_pay"
    rationale: >-
      Configuration inputs (rx_udp_port, rx_max_payload) and the copies of
      rx_max_payload that travel in each packet descriptor.  The front-end environment
      programs one configuration per run (frontend_top's configuration is a port, written
      once; a register block for the whole design comes with the pipeline top), so these
      bits hold their value.  Other ports and payload limits are checked against the model
      by the block tests in dut/rx/dv (test_gvsp_rx_faults: the wrong port, and a port
      changed between blocks; test_gvsp_rx: rx_max_payload 16383 at line rate) and by
      the model tests of REQ-RX-3 and REQ-RX-9.
    approved_by: verification lead
  - what:
      - "code:gvsp_rx_parse:toggle:*:fin_q.dst_port"
      - "code:gvsp_rx_parse:toggle:*:fin_q.frag"
      - "code:gvsp_rx_parse:toggle:*:fin_q.proto"
      - "code:gvsp_rx_parse:toggle:*:fin_q.status"
      - "code:gvsp_rx_parse:toggle:*:fin_q.u"
      - "code:gvsp_rx_parse:toggle:*:w_d.frag"
      - "code:gvsp_rx_parse:toggle:*:w_d.proto"
      - "code:gvsp_rx_parse:toggle:*:w_d.u"
      - "code:gvsp_rx_parse:toggle:*:w_q.dst_port"
      - "code:gvsp_rx_parse:toggle:*:w_q.frag"
      - "code:gvsp_rx_parse:toggle:*:w_q.proto"
      - "code:gvsp_rx_parse:toggle:*:w_q.status"
      - "code:gvsp_rx_parse:toggle:*:w_q.u"
    rationale: >-
      Header fields whose bits are those of the stimulus' packets: the UDP destination
      ports used (the configured one and the wrong_port fault's) share bits 12 and 13, no
      packet is an IPv4 fragment with offset bits 1, 7, 8 or 12 set, GVSP status values
      stay below 0x1000, no IP protocol number is 128 or more (UDP is 17), and the UDP
      header's offset 14 + 4*IHL always has bit 1 set (so u[1] never falls).  The parser
      compares each field as a whole: a field that differs in one of these bits from the
      value it is compared with takes the same comparator, whose other bits toggle.
    approved_by: verification lead
  - what:
      - "code:bayer_grey:toggle:*:pr_q"
      - "code:dog_hpass:toggle:*:rounded"
      - "code:dog_mac:toggle:*:fold_q"
      - "code:dog_mac:toggle:*:prod_q"
      - "code:dog_mac:toggle:*:total"
      - "code:gvsp_rx_parse:toggle:*:fin_q.ip_sum"
      - "code:gvsp_rx_parse:toggle:*:fin_q.udp_sum"
      - "code:gvsp_rx_parse:toggle:*:hl"
      - "code:gvsp_rx_parse:toggle:*:udp_total"
      - "code:gvsp_rx_parse:toggle:*:w_d.ip_sum"
      - "code:gvsp_rx_parse:toggle:*:w_d.udp_sum"
      - "code:gvsp_rx_parse:toggle:*:w_q.ip_sum"
      - "code:gvsp_rx_parse:toggle:*:w_q.udp_sum"
    rationale: >-
      Arithmetic headroom.  The ones'-complement accumulators are wider than the sums
      they hold: the IPv4 header sum over at most 60 bytes stays below 2^20, the UDP sum
      over at most 16 KiB (the receiver's buffer) below 2^28.  hl = 4*IHL has bits 0 and 1
      always 0 and nothing above bit 5.  In the pyramid's MAC the widths are the exact sums
      of the largest U8.4 input (4,080) times the taps' constants, plus a carry bit: the
      products' top bits, the fold's and the total's carry and the rounding carry of
      dog_hpass need inputs above 4,080.  bayer_grey's pr_q = 9798 * R has bit 0 always 0
      (9798 is even).  Every value is checked bit-exact against the model.
    approved_by: verification lead
  - what:
      - "code:dog_hpass:toggle:*:age"
      - "code:dog_hpass:toggle:*:h1_age_q"
      - "code:dog_mac:toggle:*:unused_total"
      - "code:dog_octave:toggle:*:centre"
      - "code:dog_octave:toggle:*:unused_centre"
      - "code:gvsp_rx:toggle:*:eng_inc"
      - "code:gvsp_rx:toggle:*:fin_desc.eos"
      - "code:gvsp_rx_block:toggle:*:inc_o"
      - "code:gvsp_rx_parse:toggle:*:fin_desc_o.eos"
    rationale: >-
      Constant by construction.  The block engine's increment vector has the width of
      the whole counter set, but the parser's classes (bits 0..7 and 17) are raised by
      gvsp_rx_parse, never by the engine.  The parser's descriptor carries eos as 0 (the end
      of stream is marked later, in gvsp_rx).  dog_octave's centre[0] is tied to 0 (the
      first Gaussian has no DoG below it) and unused_centre, like dog_mac's unused_total,
      is the lint sink of bits that never change.  dog_hpass's tap ages: tap k's age is at
      most max(2R - k, R) < 8 for k >= 5 at the largest radius R = 6, so bit 3 of those
      taps' ages is never set (AgeW holds 2R = 12 for the first taps).
    approved_by: verification lead
  - what:
      - "code:frontend_top:toggle:*:s_tready_o"
      - "code:gvsp_rx:toggle:*:desc_ok"
      - "code:gvsp_rx:toggle:*:ring_ok"
      - "code:gvsp_rx:toggle:*:s_tready_o"
    rationale: >-
      The receiver's back-pressure: s_tready_o falls only between frames when the ring or
      the descriptor queue cannot take a frame's worst case (REQ-RX-18).  At line rate
      with the main job's packet sizes the receiver drains faster than it fills, which
      FrontendLineRateTest and FrontendPayloadDropTest require (the source never waits).
      Back-pressure itself is driven and checked against the model, with no frame lost,
      by dut/rx/dv test_gvsp_rx.py (back_pressure: 200 short packets behind a big one;
      back_pressure_jumbo), which make test runs.
    approved_by: verification lead
  - what:
      - "code:bayer_border:branch:dut/bayer/rtl/bayer_border.sv:84:if"
      - "code:bayer_border:branch:dut/bayer/rtl/bayer_border.sv:87:if"
      - "code:bayer_demosaic:line:dut/bayer/rtl/bayer_demosaic.sv:362:elsif"
      - "code:bayer_border:toggle:*:kill_i"
      - "code:bayer_demosaic:toggle:*:chk_kill_q"
      - "code:bayer_demosaic:toggle:*:early_sof"
      - "code:bayer_demosaic:toggle:*:err_sof_o"
      - "code:bayer_demosaic:toggle:*:kill"
      - "code:frontend_top:toggle:*:err_sof_o"
    rationale: >-
      The demosaic's early-sof reaction (REQ-BAYER-5): an s_sof_i before the frame's last
      pixel abandons it.  Inside frontend_top the receiver delivers every opened block as
      exactly W*H pixels (REQ-RX-13), so no early sof reaches the demosaic there.  The
      reaction is driven and checked against the model by the block test
      dut/bayer/dv/test_bayer_demosaic.py (early_sof: every position, err_sof_o pulses, the
      next frame exact), which make test runs.
    approved_by: verification lead
  - what:
      - "code:gvsp_rx_block:branch:dut/rx/rtl/gvsp_rx_block.sv:119:cond_then"
      - "code:gvsp_rx_block:branch:dut/rx/rtl/gvsp_rx_block.sv:122:cond_then"
      - "code:gvsp_rx_block:toggle:*:beyond"
    rationale: >-
      A payload packet whose offset (packet_id - 1) * P lies at or beyond W*H
      (REQ-RX-11: filled to the end, OVERSIZE).  The camera faults of the main job's
      streams never send one; the block test dut/rx/dv/test_gvsp_rx_faults.py sends
      packet_id 2^24-1 into an open block and checks frame, flags and counters against the
      model ("packet_id 2^24-1"), in make test.
    approved_by: verification lead
  - what:
      - "code:frontend_top:line:dut/frontend/rtl/frontend_top.sv:146:case"
      - "code:frontend_top:branch:dut/frontend/rtl/frontend_top.sv:134:else"
      - "code:frontend_top:branch:dut/frontend/rtl/frontend_top.sv:147:if"
      - "code:frontend_top:branch:dut/frontend/rtl/frontend_top.sv:147:else"
      - "code:frontend_top:toggle:*:used_q"
    rationale: >-
      frontend_top's metadata queue has two entries, and its second entry (used_q[1], the
      push into entry 1, a push and a pop in one cycle) is reached only if a frame's last
      pixel entered the demosaic before the previous frame's last output left it.  A frame
      lasts at least W*H cycles and the demosaic's latency is 2W + 8 cycles
      (dut/bayer/README.md), less than a frame at any legal size (REQ-SYS-1), so the
      queue never holds two entries.  The entry stays for a demosaic with a longer
      latency.
    approved_by: verification lead
  - what:
      - "code:dog_ring:toggle:*:g_slot"
      - "code:dog_vpass:toggle:*:v1_zero_q"
    rationale: >-
      Data-dependent bits.  dog_ring's words: which line-buffer word of which slot holds
      a value with a given bit set depends on the image (bit 11 is a grey of 128 or more
      in that row and column).  dog_vpass's v1_zero_q marks the taps that read the incoming
      row instead of the ring (the age-0 taps); which taps are age 0 at a 128x64 frame's
      rows depends on the octave's height against the kernel's radius.  Both feed values
      that every test checks bit-exact against the model (each layer of each octave), so
      a wrong word or tap changes a layer value and fails the test.
    approved_by: verification lead
