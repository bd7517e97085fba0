# Regression entries of the front end (frontend_top): a fragment of the central testlist
# (uvm_env/regress/testlist.yaml, where the keys are described), named by this
# block's description (block.yaml: testlist).  In a fragment, test_dir defaults to
# this folder, sources to the block's core and toplevel to the block's top.

tests:

  # ---- pyuvm tests of frontend_top (uvm_env/env/frontend_cocotb_tests.py): the
  # signal transport runs Python every clock, so small sensors only (full-size
  # captures go through the C++ harness: `siftqual sim CAPTURE.pcap`).  The front
  # end has no TMR or ECC parameters, so one run on base.
  - name: uvm_frontend_smoke
    module: siftqual.uvm_env.env.frontend_cocotb_tests
    test_dir: uvm_env/env
    toplevel: frontend_top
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
    testcases:
      [FrontendSmokeTest, FrontendErrorClassesTest, FrontendFuzzTest, FrontendFuzzLongTest,
       FrontendLineRateTest, FrontendPayloadDropTest, FrontendEosTest, FrontendResetTest]
    params: [{W: 128, H: 64}, {W: 144, H: 80}]
    seeds: [1, 2, 3]
    variants: [base]
    profiles: [nightly]
    timeout: 1800
