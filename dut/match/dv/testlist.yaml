# Regression entries of the matching core (match_top and its blocks): a fragment of the central testlist
# (uvm_env/regress/testlist.yaml, where the keys are described), named by this
# block's description (block.yaml: testlist).  In a fragment, test_dir defaults to
# this folder, sources to the block's core and toplevel to the block's top.

tests:
  # ---- smoke: fast builds and the tests that catch a filter or engine slip.
  # The block entries smoke the base build; the hardened variants run them in
  # the nightly profile (the *_hardened entries).  In the smoke profile the
  # hardened filter and engine are exercised inside match_top (uvm_smoke,
  # top_smoke, top_upsets), which is where their TMR and ECC logic sits.
  - name: kp_filter
    module: test_match_kp_filter
    toplevel: match_kp_filter
    testcases: [suppression_and_limit, select_corners, second_orientations, feature_budget, malformed_streams, reset_mid_frame]
    params: [{LimitMax: 64}]
    seeds: [1, 2]
    variants: [base]
    profiles: [smoke, nightly]
    timeout: 300

  - name: kp_filter_hardened
    module: test_match_kp_filter
    toplevel: match_kp_filter
    testcases: [suppression_and_limit, select_corners, second_orientations, feature_budget, malformed_streams, reset_mid_frame]
    params: [{LimitMax: 64}]
    seeds: [1, 2]
    variants: [tmr, ecc, hardened]
    profiles: [nightly]
    timeout: 300

  - name: engine
    module: test_match_engine
    toplevel: match_engine
    testcases: [ties, threshold_and_ratio_corners]
    params: [{LimitMax: 64, P: 1}]
    variants: [base]
    profiles: [smoke]
    timeout: 300

  - name: engine_hardened
    module: test_match_engine
    toplevel: match_engine
    testcases: [ties, threshold_and_ratio_corners]
    params: [{LimitMax: 64, P: 1}]
    variants: [tmr, ecc, hardened]
    profiles: [nightly]
    timeout: 300

  - name: engine_all
    module: test_match_engine
    toplevel: match_engine
    testcases: [random_banks, ties, threshold_and_ratio_corners, empty_bank_and_reset]
    params: [{LimitMax: 64, P: 4}, {LimitMax: 64, P: 1}]
    seeds: [1, 2, 3]
    timeout: 600

  # The top's bit-exact check on real images; shares its build with uvm_smoke.
  - name: top_smoke
    module: test_match_top
    toplevel: match_top
    testcases: [real_images, stream_timing]
    params: [{LimitMax: 64, P: 1}]
    profiles: [smoke]
    timeout: 600

  # Upsets struck into the TMR copies and RAM bits (REQ-HARD-1..8): needs the
  # internals build and a hardened variant.  At P 1 the smoke entries share one
  # build with top_smoke and uvm_smoke (a shape that some job needs opened is
  # opened for all its jobs); the P 4 runs (four bank ways flagging in one
  # cycle) are the *_ways entries of the nightly profile.
  - name: top_upsets
    module: test_match_top
    toplevel: match_top
    testcases: [upsets_repaired]
    params: [{LimitMax: 64, P: 1}]
    internals: true
    variants: [tmr, ecc, hardened]
    profiles: [smoke, nightly]
    timeout: 900

  # Two upsets in one SECDED lane: only where there are ECC RAMs (shares the build).
  - name: top_uncorrectable
    module: test_match_top
    toplevel: match_top
    testcases: [uncorrectable_flagged]
    params: [{LimitMax: 64, P: 1}]
    internals: true
    variants: [ecc, hardened]
    profiles: [smoke, nightly]
    timeout: 900

  - name: top_upsets_ways
    module: test_match_top
    toplevel: match_top
    testcases: [upsets_repaired]
    params: [{LimitMax: 64, P: 4}]
    internals: true
    variants: [tmr, ecc, hardened]
    timeout: 900

  - name: top_uncorrectable_ways
    module: test_match_top
    toplevel: match_top
    testcases: [uncorrectable_flagged]
    params: [{LimitMax: 64, P: 4}]
    internals: true
    variants: [ecc, hardened]
    timeout: 900

  # ---- nightly: every block test and match_top on its three builds
  - name: l1_dist
    module: test_match_l1_dist
    toplevel: match_l1_dist
    testcases: [distances]
    params: [{StageLevels: 3, SideW: 12}]
    seeds: [1, 2]

  - name: bank_ram
    module: test_match_bank_ram
    toplevel: match_bank_ram
    testcases: [random_traffic]
    params: [{Width: 1800, Depth: 64}]
    seeds: [1, 2]

  - name: fifo
    module: test_match_fifo
    toplevel: match_fifo
    testcases: [random_push_pop, fall_through_latency]
    params: [{Width: 128, Depth: 6}]
    seeds: [1, 2]

  - name: regs
    module: test_match_regs
    toplevel: match_regs
    testcases: [reset_values, saturation, sampling, counters]
    params: [{LimitMax: 64}]
    seeds: [1, 2]

  - name: tx
    module: test_match_tx
    toplevel: match_tx
    testcases:
      [empty_frame, packet_boundaries, payload_and_addresses, backpressure, full_rate,
       reset_mid_packet, late_flags]
    seeds: [1, 2]

  - name: ecc_ram
    module: test_match_ecc_ram
    toplevel: match_ecc_ram
    testcases:
      [fault_free, single_error_corrected_and_written_back, scrubber_repairs_idle_words,
       double_error_flagged_never_written_back]
    # The match FIFO's shape (two (72,64) lanes, output hold, TMR) and a bank's (25
    # (80,72) lanes); the tests strike the RAM array, so the build opens it to VPI.
    params:
      - {Width: 128, Depth: 8, Ecc: 1, Tmr: 1, LaneK: 64, LaneR: 8, Hold: 1}
      - {Width: 1800, Depth: 16, Ecc: 1, Tmr: 0, LaneK: 72, LaneR: 8, Hold: 0}
    internals: true
    seeds: [1, 2]

  - name: top
    module: test_match_top
    toplevel: match_top
    testcases:
      - real_images
      - random_streams
      - corners
      - long_run
      - malformed
      - reset_mid_frame
      - registers_at_sof
      - stream_timing
    params: [{LimitMax: 64, P: 4}, {LimitMax: 64, P: 1}]
    seeds: [1, 2]
    timeout: 1200

  - name: top_default
    module: test_match_top
    toplevel: match_top
    testcases: [defaults_modest]
    params: [{}]
    timeout: 1800

  # ---- pyuvm tests of match_top (uvm_env/env/cocotb_tests.py; the module uses a
  # relative import, so it is named as a package module; its file is looked up
  # in test_dir).  A missing module or testcase is a testlist error of that
  # entry alone.
  - name: uvm_smoke
    module: siftqual.uvm_env.env.cocotb_tests
    test_dir: uvm_env/env
    toplevel: match_top
    testcases:
      [SmokeRealImagesTest, CornerCasesTest, MalformedStreamTest, LateFlagsTest,
       RegisterChangeTest, ConfigExtremesTest, RegisterReadbackTest, SparseStreamTest, KeypointFloodTest,
       FifoFullTest]
    params: [{LimitMax: 64, P: 1}]
    profiles: [smoke]
    timeout: 1200

  - name: uvm
    module: siftqual.uvm_env.env.cocotb_tests
    test_dir: uvm_env/env
    toplevel: match_top
    testcases:
      [SmokeRealImagesTest, RandomStreamTest, CornerCasesTest, BackpressureTest,
       MalformedStreamTest, LateFlagsTest, ConfigExtremesTest, RegisterReadbackTest,
       SparseStreamTest, KeypointFloodTest, FifoFullTest]
    params: [{LimitMax: 64, P: 1}, {LimitMax: 64, P: 4}]
    seeds: [1, 2, 3]
    profiles: [nightly]
    timeout: 1800
