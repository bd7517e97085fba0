# Testplan entries of the demosaic and grey: a fragment of coverage/testplan.yaml (where
# the format is described), named by this block's description (block.yaml:
# testplan).  The closure reads the central file and every block's fragment and
# orders the requirements as dut/SPEC.md does.
requirements:
- id: REQ-BAYER-1
  tests:
  - pytest:siftqual/camera/tests/test_fit_mosaic.py::test_mosaic_sampling
  - pytest:siftqual/model/tests/test_demosaic.py::test_real_image_mosaic_equals_opencv
  - pytest:siftqual/model/tests/test_demosaic.py::test_real_image_sites_keep_their_own_sample
  - pytest:siftqual/model/tests/test_demosaic.py::test_tiny_mosaic_by_hand
  - regress:uvm_frontend_smoke.FrontendSmokeTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
- id: REQ-BAYER-2
  tests:
  - pytest:dut/bayer/dv/test_bayer_interp.py::test_bayer_interp
  - pytest:siftqual/model/tests/test_demosaic.py::test_random_mosaic_equals_opencv
  - pytest:siftqual/model/tests/test_demosaic.py::test_extreme_mosaics_equal_opencv
  - pytest:siftqual/model/tests/test_demosaic.py::test_real_image_mosaic_equals_opencv
  - pytest:siftqual/model/tests/test_demosaic.py::test_real_image_sites_keep_their_own_sample
  - pytest:siftqual/model/tests/test_demosaic.py::test_tiny_mosaic_by_hand
  - regress:uvm_frontend_smoke.FrontendSmokeTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  coverpoints:
  - code:bayer_interp
- id: REQ-BAYER-3
  tests:
  - pytest:dut/bayer/dv/test_bayer_border.py::test_bayer_border
  - pytest:siftqual/model/tests/test_demosaic.py::test_random_mosaic_equals_opencv
  - pytest:siftqual/model/tests/test_demosaic.py::test_extreme_mosaics_equal_opencv
  - pytest:siftqual/model/tests/test_demosaic.py::test_real_image_mosaic_equals_opencv
  - pytest:siftqual/model/tests/test_demosaic.py::test_tiny_mosaic_by_hand
  - pytest:siftqual/model/tests/test_demosaic.py::test_border_rule
  - regress:uvm_frontend_smoke.FrontendSmokeTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  coverpoints:
  - code:bayer_border
- id: REQ-BAYER-4
  tests:
  - pytest:siftqual/tests/test_cli.py::test_rgb_stage_is_the_rgb_output
  - pytest:siftqual/model/tests/test_pipeline.py::test_chain_against_independent_oracles
  - pytest:siftqual/model/tests/test_pipeline.py::test_rgb_is_an_output
  - regress:uvm_frontend_smoke.FrontendSmokeTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
- id: REQ-BAYER-5
  tests:
  - pytest:dut/bayer/dv/test_bayer_demosaic.py::test_bayer_demosaic_small
  - regress:uvm_frontend_smoke.FrontendSmokeTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/bayer/dv/test_bayer_demosaic.py::test_bayer_demosaic_mid
  - pytest:dut/bayer/dv/test_bayer_demosaic_harness.py::test_full_size
  coverpoints:
  - code:bayer_demosaic
  - code:bayer_line_ram
  - code:frontend_top
- id: REQ-GREY-1
  tests:
  - pytest:dut/bayer/dv/test_bayer_grey.py::test_bayer_grey
  - pytest:siftqual/model/tests/test_grey.py::test_all_2_24_inputs_equal_opencv
  - pytest:siftqual/model/tests/test_grey.py::test_formula_spot_values
  - pytest:siftqual/model/tests/test_grey.py::test_q14_set_would_differ
  - pytest:siftqual/model/tests/test_grey.py::test_real_image_equals_opencv
  - pytest:siftqual/model/tests/test_pipeline.py::test_chain_against_independent_oracles
  - regress:uvm_frontend_smoke.FrontendSmokeTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  coverpoints:
  - code:bayer_grey
