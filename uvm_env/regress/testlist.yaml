# Regression testlist of siftqual (read by uvm_env/regress/runner.py).
#
# sources: named source sets, each a core (vendor:library:name[:target]) whose
#   files siftqual.ground.sources lists; they are taken relative to the RTL
#   root (dut/ by default, `siftqual regress --rtl-root DIR` points them at
#   another copy).
# tests: one entry per cocotb test module and build shape.
#   name       unique, used by --test
#   module     cocotb test module: MODULE.py in test_dir, or a dotted package
#              module whose last part is the file in test_dir
#   test_dir   folder of the module, relative to the repository (dut/match/dv)
#   testcases  @cocotb.test functions of the module, one job each
#   toplevel   HDL top module
#   sources    a name under `sources:`
#   params     list of parameter sets; every set is one build
#   seeds      COCOTB_RANDOM_SEED values, one job each (--seeds N overrides)
#   profiles   smoke and/or nightly
#   timeout    seconds per job
#   internals  true: the build adds a Verilator control file opening the TMR
#              copies (prim_tmr_reg q*_q) and the RAM arrays (match_bank_ram
#              mem) to VPI for upset injection; a build of its own
#              (build/regress/<top>-<hash>-int), never shared with the
#              ports-only builds (default false)
#   variants   siftqual/variants.py names (base, tmr, ecc, hardened) the entry
#              runs on; with any other --variant it is not scheduled at all and
#              the run prints one "not scheduled on variant V" line for it (no
#              job, neither pass nor fail).  Default: every variant.
# Jobs = testcases x params x seeds; one build per (toplevel, sources, params,
# internals).
# A testcase may skip itself at run time (pytest.skip(reason), e.g. a check the
# variant does not have); its job is reported as skip with the reason, not a failure.

defaults:
  test_dir: dut/match/dv
  params: [{}]
  seeds: [1]
  profiles: [nightly]
  timeout: 600

sources:
  # Source sets are cores (their .core files list the files and dependencies);
  # each entry's toplevel picks its module.
  match: siftqual:match:top
  eth: siftqual:eth:udp_tx
  prim: siftqual:prim:all
  frontend: siftqual:frontend:top
  dog: siftqual:dog:pyramid

tests:
  # ---- smoke: fast builds and the tests that catch a filter or engine slip.
  # The block entries smoke the base build; the hardened variants run them in
  # the nightly profile (the *_hardened entries).  In the smoke profile the
  # hardened filter and engine are exercised inside match_top (uvm_smoke,
  # top_smoke, top_upsets), which is where their TMR and ECC logic sits.
  - name: kp_filter
    module: test_match_kp_filter
    toplevel: match_kp_filter
    sources: match
    testcases: [suppression_and_limit, select_corners, second_orientations, feature_budget, malformed_streams, reset_mid_frame]
    params: [{LimitMax: 64}]
    seeds: [1, 2]
    variants: [base]
    profiles: [smoke, nightly]
    timeout: 300

  - name: kp_filter_hardened
    module: test_match_kp_filter
    toplevel: match_kp_filter
    sources: match
    testcases: [suppression_and_limit, select_corners, second_orientations, feature_budget, malformed_streams, reset_mid_frame]
    params: [{LimitMax: 64}]
    seeds: [1, 2]
    variants: [tmr, ecc, hardened]
    profiles: [nightly]
    timeout: 300

  - name: engine
    module: test_match_engine
    toplevel: match_engine
    sources: match
    testcases: [ties, threshold_and_ratio_corners]
    params: [{LimitMax: 64, P: 1}]
    variants: [base]
    profiles: [smoke]
    timeout: 300

  - name: engine_hardened
    module: test_match_engine
    toplevel: match_engine
    sources: match
    testcases: [ties, threshold_and_ratio_corners]
    params: [{LimitMax: 64, P: 1}]
    variants: [tmr, ecc, hardened]
    profiles: [nightly]
    timeout: 300

  - name: engine_all
    module: test_match_engine
    toplevel: match_engine
    sources: match
    testcases: [random_banks, ties, threshold_and_ratio_corners, empty_bank_and_reset]
    params: [{LimitMax: 64, P: 4}, {LimitMax: 64, P: 1}]
    seeds: [1, 2, 3]
    timeout: 600

  # The top's bit-exact check on real images; shares its build with uvm_smoke.
  - name: top_smoke
    module: test_match_top
    toplevel: match_top
    sources: match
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
    sources: match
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
    sources: match
    testcases: [uncorrectable_flagged]
    params: [{LimitMax: 64, P: 1}]
    internals: true
    variants: [ecc, hardened]
    profiles: [smoke, nightly]
    timeout: 900

  - name: top_upsets_ways
    module: test_match_top
    toplevel: match_top
    sources: match
    testcases: [upsets_repaired]
    params: [{LimitMax: 64, P: 4}]
    internals: true
    variants: [tmr, ecc, hardened]
    timeout: 900

  - name: top_uncorrectable_ways
    module: test_match_top
    toplevel: match_top
    sources: match
    testcases: [uncorrectable_flagged]
    params: [{LimitMax: 64, P: 4}]
    internals: true
    variants: [ecc, hardened]
    timeout: 900

  # ---- nightly: every block test and match_top on its three builds
  - name: l1_dist
    module: test_match_l1_dist
    toplevel: match_l1_dist
    sources: match
    testcases: [distances]
    params: [{StageLevels: 3, SideW: 12}]
    seeds: [1, 2]

  - name: bank_ram
    module: test_match_bank_ram
    toplevel: match_bank_ram
    sources: match
    testcases: [random_traffic]
    params: [{Width: 1800, Depth: 64}]
    seeds: [1, 2]

  - name: fifo
    module: test_match_fifo
    toplevel: match_fifo
    sources: match
    testcases: [random_push_pop, fall_through_latency]
    params: [{Width: 128, Depth: 6}]
    seeds: [1, 2]

  - name: regs
    module: test_match_regs
    toplevel: match_regs
    sources: match
    testcases: [reset_values, saturation, sampling, counters]
    params: [{LimitMax: 64}]
    seeds: [1, 2]

  - name: tx
    module: test_match_tx
    toplevel: match_tx
    sources: match
    testcases:
      [empty_frame, packet_boundaries, payload_and_addresses, backpressure, full_rate,
       reset_mid_packet]
    seeds: [1, 2]

  - name: ecc_ram
    module: test_match_ecc_ram
    toplevel: match_ecc_ram
    sources: match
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

  # The SECDED encoder and decoder of both lane codes (bank (80,72), FIFO (72,64)):
  # every single-bit error of sampled codewords, and double errors.
  - name: secded_enc
    module: test_prim_secded
    test_dir: dut/prim/dv
    toplevel: prim_secded_enc
    sources: prim
    testcases: [matches_model]
    params: [{K: 72, R: 8}, {K: 64, R: 8}]

  - name: secded_dec
    module: test_prim_secded
    test_dir: dut/prim/dv
    toplevel: prim_secded_dec
    sources: prim
    testcases: [matches_model]
    params: [{K: 72, R: 8}, {K: 64, R: 8}]

  - name: eth_udp_tx
    module: test_eth_udp_tx
    test_dir: dut/eth/dv
    toplevel: eth_udp_tx
    sources: eth
    testcases: [frames_full_rate, frames_random_stalls, payload_tlast_mismatch, reset_mid_frame]
    seeds: [1, 2]

  - name: top
    module: test_match_top
    toplevel: match_top
    sources: match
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
    sources: match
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
    sources: match
    testcases:
      [SmokeRealImagesTest, CornerCasesTest, MalformedStreamTest, RegisterChangeTest,
       ConfigExtremesTest, RegisterReadbackTest, SparseStreamTest, KeypointFloodTest,
       FifoFullTest]
    params: [{LimitMax: 64, P: 1}]
    profiles: [smoke]
    timeout: 1200

  - name: uvm
    module: siftqual.uvm_env.env.cocotb_tests
    test_dir: uvm_env/env
    toplevel: match_top
    sources: match
    testcases:
      [SmokeRealImagesTest, RandomStreamTest, CornerCasesTest, BackpressureTest,
       MalformedStreamTest, ConfigExtremesTest, RegisterReadbackTest, SparseStreamTest,
       KeypointFloodTest, FifoFullTest]
    params: [{LimitMax: 64, P: 1}, {LimitMax: 64, P: 4}]
    seeds: [1, 2, 3]
    profiles: [nightly]
    timeout: 1800

  # ---- pyuvm tests of frontend_top (uvm_env/env/frontend_cocotb_tests.py): the
  # signal transport runs Python every clock, so small sensors only (full-size
  # captures go through the C++ harness: `siftqual sim CAPTURE.pcap`).  The front
  # end has no TMR or ECC parameters, so one run on base.
  - name: uvm_frontend_smoke
    module: siftqual.uvm_env.env.frontend_cocotb_tests
    test_dir: uvm_env/env
    toplevel: frontend_top
    sources: frontend
    testcases:
      [FrontendSmokeTest, FrontendErrorClassesTest, FrontendFuzzTest, FrontendLineRateTest,
       FrontendPayloadDropTest, FrontendEosTest, FrontendResetTest]
    params: [{W: 128, H: 64}]
    variants: [base]
    profiles: [smoke]
    timeout: 900

  - name: uvm_frontend
    module: siftqual.uvm_env.env.frontend_cocotb_tests
    test_dir: uvm_env/env
    toplevel: frontend_top
    sources: frontend
    testcases:
      [FrontendSmokeTest, FrontendErrorClassesTest, FrontendFuzzTest, FrontendFuzzLongTest,
       FrontendLineRateTest, FrontendPayloadDropTest, FrontendEosTest, FrontendResetTest]
    params: [{W: 128, H: 64}, {W: 144, H: 80}]
    seeds: [1, 2, 3]
    variants: [base]
    profiles: [nightly]
    timeout: 1800

  # ---- pyuvm tests of dog_pyramid (uvm_env/env/dog_cocotb_tests.py): the signal
  # transport runs Python every clock, so small frames only (full-size frames go
  # through the C++ harness, dut/dog/dv/dog_harness.py).  The pyramid has no TMR or
  # ECC parameters, so one run on base.
  - name: uvm_dog_smoke
    module: siftqual.uvm_env.env.dog_cocotb_tests
    test_dir: uvm_env/env
    toplevel: dog_pyramid
    sources: dog
    testcases:
      [DogSmokeTest, DogBackToBackTest, DogLongGapTest, DogRandomIdleTest, DogEarlySofTest,
       DogResetTest]
    params: [{W: 128, H: 64}]
    variants: [base]
    profiles: [smoke]
    timeout: 900

  - name: uvm_dog
    module: siftqual.uvm_env.env.dog_cocotb_tests
    test_dir: uvm_env/env
    toplevel: dog_pyramid
    sources: dog
    testcases:
      [DogSmokeTest, DogBackToBackTest, DogLongGapTest, DogRandomIdleTest,
       DogRandomIdleLongTest, DogEarlySofTest, DogResetTest, DogMixTest]
    params: [{W: 128, H: 64}, {W: 144, H: 80}]
    seeds: [1, 2, 3]
    variants: [base]
    profiles: [nightly]
    timeout: 1800
