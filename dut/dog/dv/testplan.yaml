# Testplan entries of the pyramid: a fragment of coverage/testplan.yaml (where
# the format is described), named by this block's description (block.yaml:
# testplan).  The closure reads the central file and every block's fragment and
# orders the requirements as dut/SPEC.md does.
requirements:
- id: REQ-DOG-1
  tests:
  - pytest:siftqual/model/tests/test_pyramid.py::test_real_image_every_layer
  - pytest:siftqual/model/tests/test_pyramid.py::test_tiny_octaves_kernel_wider_than_image
  - pytest:siftqual/model/tests/test_pyramid.py::test_octave_geometry_and_decimation
  - pytest:siftqual/model/tests/test_pyramid.py::test_layer_scales_follow_sigma_i
  - pytest:siftqual/model/tests/test_spec_tables.py::test_kernel_taps_from_the_stated_formula
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_small
  - pytest:dut/dog/dv/test_dog_harness.py::test_harness_small
  - pytest:dut/dog/dv/test_dog_pkg.py::test_counts_and_widths
  also:
  - regress:uvm_dog_smoke.DogSmokeTest
  - regress:uvm_dog_smoke.DogBackToBackTest
  - regress:uvm_dog_smoke.DogLongGapTest
  - regress:uvm_dog_smoke.DogRandomIdleTest
  - regress:uvm_dog_smoke.DogEarlySofTest
  - regress:uvm_dog_smoke.DogResetTest
  - pytest:uvm_env/env/tests_pytest/test_dog_env.py::test_pyuvm_test_passes
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_fault_is_reported
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_discrepancy_is_reported
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_equal_layers_pass
  - regress:uvm_dog.DogMixTest
  - regress:uvm_dog.DogRandomIdleLongTest
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_144x80_robustness
  - pytest:dut/dog/dv/test_dog_harness.py::test_vga
  - pytest:dut/dog/dv/test_dog_harness.py::test_full_size
  - pytest:dut/dog/dv/test_dog_harness.py::test_aspect_extremes
  - pytest:siftqual/tests/test_sim_capture.py::test_every_pyramid_layer_equals_the_model
  - pytest:uvm_env/agents/tests/test_dog_transport.py::test_all_streams_decode_and_assemble
  coverpoints:
  - code:dog_pyramid
  - code:dog_octave
- id: REQ-DOG-2
  tests:
  - pytest:siftqual/model/tests/test_pyramid.py::test_real_image_every_layer
  - pytest:siftqual/model/tests/test_pyramid.py::test_extreme_images_every_layer
  - pytest:siftqual/model/tests/test_pyramid.py::test_value_ranges
  - pytest:siftqual/model/tests/test_spec_tables.py::test_octave_layer_counts_and_scale
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_small
  - pytest:dut/dog/dv/test_dog_harness.py::test_harness_small
  - pytest:dut/dog/dv/test_dog_pkg.py::test_counts_and_widths
  also:
  - regress:uvm_dog_smoke.DogSmokeTest
  - regress:uvm_dog_smoke.DogBackToBackTest
  - regress:uvm_dog_smoke.DogLongGapTest
  - regress:uvm_dog_smoke.DogRandomIdleTest
  - regress:uvm_dog_smoke.DogEarlySofTest
  - regress:uvm_dog_smoke.DogResetTest
  - pytest:uvm_env/env/tests_pytest/test_dog_env.py::test_pyuvm_test_passes
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_fault_is_reported
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_discrepancy_is_reported
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_equal_layers_pass
  - regress:uvm_dog.DogMixTest
  - regress:uvm_dog.DogRandomIdleLongTest
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_144x80_robustness
  - pytest:dut/dog/dv/test_dog_harness.py::test_vga
  - pytest:dut/dog/dv/test_dog_harness.py::test_full_size
  - pytest:dut/dog/dv/test_dog_harness.py::test_aspect_extremes
  - pytest:siftqual/tests/test_sim_capture.py::test_every_pyramid_layer_equals_the_model
  - pytest:uvm_env/agents/tests/test_dog_transport.py::test_all_streams_decode_and_assemble
- id: REQ-DOG-3
  tests:
  - pytest:siftqual/model/tests/test_pyramid.py::test_real_image_every_layer
  - pytest:siftqual/model/tests/test_pyramid.py::test_random_every_layer
  - pytest:siftqual/model/tests/test_spec_tables.py::test_kernel_table_equals_constants
  - pytest:siftqual/model/tests/test_spec_tables.py::test_kernel_taps_from_the_stated_formula
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_small
  - pytest:dut/dog/dv/test_dog_harness.py::test_harness_small
  - pytest:dut/dog/dv/test_dog_blur.py::test_dog_blur
  - pytest:dut/dog/dv/test_dog_mac.py::test_dog_mac
  - pytest:dut/dog/dv/test_dog_pkg.py::test_kernels_equal_the_model
  also:
  - regress:uvm_dog_smoke.DogSmokeTest
  - regress:uvm_dog_smoke.DogBackToBackTest
  - regress:uvm_dog_smoke.DogLongGapTest
  - regress:uvm_dog_smoke.DogRandomIdleTest
  - regress:uvm_dog_smoke.DogEarlySofTest
  - regress:uvm_dog_smoke.DogResetTest
  - pytest:uvm_env/env/tests_pytest/test_dog_env.py::test_pyuvm_test_passes
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_fault_is_reported
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_discrepancy_is_reported
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_equal_layers_pass
  - regress:uvm_dog.DogMixTest
  - regress:uvm_dog.DogRandomIdleLongTest
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_144x80_robustness
  - pytest:dut/dog/dv/test_dog_harness.py::test_vga
  - pytest:dut/dog/dv/test_dog_harness.py::test_full_size
  - pytest:dut/dog/dv/test_dog_harness.py::test_aspect_extremes
  - pytest:siftqual/tests/test_sim_capture.py::test_every_pyramid_layer_equals_the_model
  coverpoints:
  - code:dog_mac
- id: REQ-DOG-4
  tests:
  - pytest:siftqual/model/tests/test_pipeline.py::test_chain_against_independent_oracles
  - pytest:siftqual/model/tests/test_pyramid.py::test_real_image_every_layer
  - pytest:siftqual/model/tests/test_pyramid.py::test_random_every_layer
  - pytest:siftqual/model/tests/test_pyramid.py::test_extreme_images_every_layer
  - pytest:siftqual/model/tests/test_pyramid.py::test_tiny_octaves_kernel_wider_than_image
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_small
  - pytest:dut/dog/dv/test_dog_harness.py::test_harness_small
  - pytest:dut/dog/dv/test_dog_blur.py::test_dog_blur
  - pytest:dut/dog/dv/test_dog_mac.py::test_dog_mac
  - pytest:dut/dog/dv/test_dog_ring.py::test_dog_ring
  - pytest:dut/dog/dv/test_dog_pkg.py::test_shifts_equal_the_model
  - pytest:dut/dog/dv/test_dog_check.py::test_a_fault_is_named
  also:
  - regress:uvm_dog_smoke.DogSmokeTest
  - regress:uvm_dog_smoke.DogBackToBackTest
  - regress:uvm_dog_smoke.DogLongGapTest
  - regress:uvm_dog_smoke.DogRandomIdleTest
  - regress:uvm_dog_smoke.DogEarlySofTest
  - regress:uvm_dog_smoke.DogResetTest
  - pytest:uvm_env/env/tests_pytest/test_dog_env.py::test_pyuvm_test_passes
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_fault_is_reported
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_discrepancy_is_reported
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_equal_layers_pass
  - regress:uvm_dog.DogMixTest
  - regress:uvm_dog.DogRandomIdleLongTest
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_144x80_robustness
  - pytest:dut/dog/dv/test_dog_harness.py::test_vga
  - pytest:dut/dog/dv/test_dog_harness.py::test_full_size
  - pytest:dut/dog/dv/test_dog_harness.py::test_aspect_extremes
  - pytest:siftqual/tests/test_sim_capture.py::test_every_pyramid_layer_equals_the_model
  - pytest:siftqual/tests/test_sim_capture.py::test_a_differing_layer_exits_1_naming_it
  coverpoints:
  - code:dog_blur
  - code:dog_vpass
  - code:dog_hpass
  - code:dog_ring
  - code:dog_mac
- id: REQ-DOG-5
  tests:
  - pytest:siftqual/model/tests/test_pyramid.py::test_real_image_every_layer
  - pytest:siftqual/model/tests/test_pyramid.py::test_random_every_layer
  - pytest:siftqual/model/tests/test_pyramid.py::test_tiny_octaves_kernel_wider_than_image
  - pytest:siftqual/model/tests/test_pyramid.py::test_octave_geometry_and_decimation
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_small
  - pytest:dut/dog/dv/test_dog_harness.py::test_harness_small
  also:
  - regress:uvm_dog_smoke.DogSmokeTest
  - regress:uvm_dog_smoke.DogBackToBackTest
  - regress:uvm_dog_smoke.DogLongGapTest
  - regress:uvm_dog_smoke.DogRandomIdleTest
  - regress:uvm_dog_smoke.DogEarlySofTest
  - regress:uvm_dog_smoke.DogResetTest
  - pytest:uvm_env/env/tests_pytest/test_dog_env.py::test_pyuvm_test_passes
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_fault_is_reported
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_discrepancy_is_reported
  - pytest:uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_equal_layers_pass
  - regress:uvm_dog.DogMixTest
  - regress:uvm_dog.DogRandomIdleLongTest
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_144x80_robustness
  - pytest:dut/dog/dv/test_dog_harness.py::test_vga
  - pytest:dut/dog/dv/test_dog_harness.py::test_full_size
  - pytest:dut/dog/dv/test_dog_harness.py::test_aspect_extremes
  - pytest:siftqual/tests/test_sim_capture.py::test_every_pyramid_layer_equals_the_model
  coverpoints:
  - code:dog_decimate
- id: REQ-DOG-6
  tests:
  - pytest:siftqual/model/tests/test_pyramid.py::test_a_frame_pyramid_depends_on_itself_only
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_small
  - pytest:dut/dog/dv/test_dog_harness.py::test_harness_small
  also:
  - regress:uvm_dog_smoke.DogBackToBackTest
  - regress:uvm_dog_smoke.DogEarlySofTest
  - regress:uvm_dog_smoke.DogResetTest
  - regress:uvm_dog_smoke.DogRandomIdleTest
  - regress:uvm_dog.DogMixTest
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_144x80_robustness
  - pytest:dut/dog/dv/test_dog_harness.py::test_full_size
  - pytest:siftqual/tests/test_sim_capture.py::test_every_pyramid_layer_equals_the_model
  coverpoints:
  - code:dog_pyramid
  - code:dog_octave
  - code:dog_vpass
  - code:dog_hpass
