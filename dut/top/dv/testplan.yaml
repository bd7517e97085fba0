# Testplan entries of the pipeline top: a fragment of coverage/testplan.yaml (where
# the format is described), named by this block's description (block.yaml:
# testplan).  The qualification evidence here is the top's description and its
# predictor; the RTL runs of dut/top/dv/test_siftqual_top.py are make test's
# evidence and join the closure with the code coverage of every pipeline module.
requirements:
- id: REQ-TOP-1
  tests:
  - pytest:dut/top/dv/test_top_model.py::test_block_parameters_are_the_rtls_defaults
- id: REQ-TOP-2
  tests:
  - pytest:dut/top/dv/test_top_model.py::test_predictor_is_the_model_run
- id: REQ-TOP-3
  tests:
  - pytest:dut/top/dv/test_top_model.py::test_config_writes_cover_every_window
- id: REQ-TOP-4
  tests:
  - pytest:dut/top/dv/test_top_model.py::test_summary_of_a_flagged_frame
- id: REQ-TOP-5
  tests:
  - pytest:dut/top/dv/test_top_model.py::test_real_time_budget_at_the_paper_size
