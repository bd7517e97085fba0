# Regression entries of the pipeline top (siftqual_top, through its DV wrapper
# siftqual_top_dv): a fragment of the central testlist (uvm_env/regress/testlist.yaml,
# where the keys are described), named by this block's description (block.yaml:
# testlist).

tests:

  # ---- pyuvm tests of the pipeline top (uvm_env/env/top_cocotb_tests.py, the
  # environment on the shared skeleton): camera captures of photographs through
  # the front end's Ethernet source, the registers through the one port, every
  # front-end frame, keypoint-stream beat, output packet and register against
  # top_compare.predict.  The signal transport runs Python every clock, so a small
  # sensor (whole captures go through the C++ harness, dut/top/dv/test_siftqual_top.py);
  # the engines are the fewest whose REQ-KP-7 depth admits the costliest keypoint
  # in every octave.  Nightly only: the build alone takes minutes, which the smoke
  # profile (make qualify's main job) cannot spare.
  - name: uvm_top_smoke
    module: siftqual.uvm_env.env.top_cocotb_tests
    test_dir: uvm_env/env
    toplevel: siftqual_top_dv
    sources: top_dv
    testcases: [TopQuickTest, TopSmokeTest, TopFaultClassesTest, TopResetTest]
    params: [{W: 256, H: 128, NE0: 4, NE1: 2, NE2: 1, NE3: 1}]
    seeds: [1, 2]
    variants: [base]
    profiles: [nightly]
    timeout: 900
