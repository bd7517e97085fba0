# Regression entries of the keypoint core (sift_core behind dog_pyramid, through
# sift_core_tb): a fragment of the central testlist (uvm_env/regress/testlist.yaml,
# where the keys are described), named by this block's description (block.yaml:
# testlist).  Each run makes its own case in the simulator (photographs at the
# build's size through the model, siftqual.dut.sift.dv.sift_dv.default_case): per
# clock Python, so small frames on every profile and 640x480 at night.  The engine
# counts are small, so that the credit rule acts (REQ-KP-7) and the build is quick.

tests:

  - name: sift_core_small
    module: test_sift_core
    toplevel: sift_core_tb
    sources: sift_core_tb
    testcases: [stream, stream_back_pressure, idle_input, reset_mid_frame, early_sof]
    params: [{W: 256, H: 128, NE0: 2, NE1: 1, NE2: 1, NE3: 1}]
    variants: [base]
    profiles: [nightly]
    timeout: 1200

  - name: sift_core_vga
    module: test_sift_core
    toplevel: sift_core_tb
    sources: sift_core_tb
    testcases: [stream]
    params: [{W: 640, H: 480, NE0: 4, NE1: 2, NE2: 1, NE3: 1}]
    variants: [base]
    profiles: [nightly]
    timeout: 3600

  # ---- the parts on their own benches: the corners a photograph stream rarely
  # reaches (margin spots, bursts, the contrast threshold, idle input, resets, the
  # detector's overflow; every window shape of the engine, ties, flat and
  # saturating windows, back-pressure; the dividers' corners).
  - name: sift_detect_small
    module: test_sift_detect
    toplevel: sift_detect_tb
    sources: sift_detect_tb
    testcases: [photos_back_to_back, contrast_at_threshold, idle_cuts_resets, overflow_burst]
    params: [{W: 128, H: 64, FifoDepth: 16}]
    variants: [base]
    profiles: [nightly]
    timeout: 1800

  - name: sift_detect_deep
    module: test_sift_detect
    toplevel: sift_detect_tb
    sources: sift_detect_tb
    testcases: [deep_octaves]
    params: [{W: 256, H: 256, FifoDepth: 16}]
    variants: [base]
    profiles: [nightly]
    timeout: 1800

  - name: sift_engine
    module: test_sift_engine
    toplevel: sift_engine
    sources: sift_engine
    testcases: [results_and_cycles, back_pressure]
    variants: [base]
    profiles: [nightly]
    timeout: 1800

  - name: sift_div
    module: test_sift_div
    toplevel: sift_div_tb
    sources: sift_div_tb
    testcases: [quotients]
    variants: [base]
    profiles: [nightly]
    timeout: 600

  # The merger alone: the (E, k) order against empty octaves' lower bounds, ties
  # between heads, empty octaves and frames, dropped bits, back-pressure, flushes.
  # Sources: the block's core by default (sift_core's files; the top picks sift_merge).
  - name: sift_merge
    module: test_sift_merge
    toplevel: sift_merge
    testcases: [equal_key_lower_bound, ties_empty_dropped, random_back_to_back,
                random_back_pressure, flush_mid_frame]
    params: [{H: 64}]
    variants: [base]
    profiles: [nightly]
    timeout: 600

  # ---- pyuvm tests of the keypoint core (uvm_env/env/sift_cocotb_tests.py, the
  # environment on the shared skeleton): grey frames through the RTL pyramid into
  # the core, every beat against siftqual.model.keypoint_stream by the scoreboard,
  # the detector's and descriptor's functional coverage (dut/sift/dv/sift_fcov.py).
  # The signal transport runs Python every clock: small frames.  uvm_sift_smoke is
  # in the nightly profile until the block has a testplan: make qualify's smoke
  # regression runs with code coverage, and its closure requires every module it
  # covers to be a coverpoint of a requirement of coverage/testplan.yaml.
  - name: uvm_sift_smoke
    module: siftqual.uvm_env.env.sift_cocotb_tests
    test_dir: uvm_env/env
    toplevel: sift_core_tb
    sources: sift_core_tb
    testcases: [SiftMainSequencesTest, SiftPatternTest]
    params: [{W: 256, H: 128, NE0: 2, NE1: 1, NE2: 1, NE3: 1}]
    variants: [base]
    profiles: [nightly]
    timeout: 900

  - name: uvm_sift
    module: siftqual.uvm_env.env.sift_cocotb_tests
    test_dir: uvm_env/env
    toplevel: sift_core_tb
    sources: sift_core_tb
    testcases:
      [SiftSmokeTest, SiftPatternTest, SiftBackPressureTest, SiftIdleTest, SiftResetTest,
       SiftEarlySofTest, SiftLongStreamTest]
    params: [{W: 256, H: 128, NE0: 2, NE1: 1, NE2: 1, NE3: 1},
             {W: 640, H: 480, NE0: 4, NE1: 2, NE2: 1, NE3: 1}]
    seeds: [1, 2]
    variants: [base]
    profiles: [nightly]
    timeout: 3600
