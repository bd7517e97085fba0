# Regression entries of the pyramid (dog_pyramid): a fragment of the central testlist
# (uvm_env/regress/testlist.yaml, where the keys are described), named by this
# block's description (block.yaml: testlist).  In a fragment, test_dir defaults to
# this folder, sources to the block's core and toplevel to the block's top.

tests:

  # ---- pyuvm tests of dog_pyramid (uvm_env/env/dog_cocotb_tests.py): the signal
  # transport runs Python every clock, so small frames only (full-size frames go
  # through the C++ harness, dut/dog/dv/dog_harness.py).  The pyramid has no TMR or
  # ECC parameters, so one run on base.
  - name: uvm_dog_smoke
    module: siftqual.uvm_env.env.dog_cocotb_tests
    test_dir: uvm_env/env
    toplevel: dog_pyramid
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
    testcases:
      [DogSmokeTest, DogBackToBackTest, DogLongGapTest, DogRandomIdleTest,
       DogRandomIdleLongTest, DogEarlySofTest, DogResetTest, DogMixTest]
    params: [{W: 128, H: 64}, {W: 144, H: 80}]
    seeds: [1, 2, 3]
    variants: [base]
    profiles: [nightly]
    timeout: 1800
