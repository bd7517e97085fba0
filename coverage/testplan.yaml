# Testplan of the pipeline (siftqual coverage closure; format in
# siftqual/coverage/testplan.py).  One entry per requirement of dut/SPEC.md, in SPEC order:
#   tests:       regress:<testlist entry>.<cocotb testcase>   (JUnit of `siftqual regress`)
#                pytest:<path>::<test>                        (JUnit of pytest --junitxml)
#                synth:<test of siftqual/tests/test_synth.py>, lint:<dv test file> (RTL-structural)
#   coverpoints: <covergroup>[.<coverpoint>[.<bin>]] of functional.json (siftqual coverage merge)
#                code:<module> of the Verilator code coverage summary.json: every module a
#                test here builds is one (siftqual/coverage/modules.py checks it in make
#                test-fast), or is kept out by a module waiver code:<module>
# tests: the qualification evidence, every one run by `make qualify` (smoke regress
# entries on both variants, the fast pytest suites, small cocotb block builds);
# also: the development evidence of `make test` and the nightly regress profile,
# counted when given, not required.  Both lists come from the tests whose
# docstrings cite the requirement (the traceability test keeps those honest).
requirements:
- id: REQ-SYS-1
  tests:
  - pytest:siftqual/tests/test_config.py::test_legal_sizes
  - pytest:siftqual/tests/test_config.py::test_illegal_sizes
  - pytest:siftqual/model/tests/test_pipeline.py::test_frame_size_must_match_config
  - pytest:siftqual/model/tests/test_pipeline.py::test_legal_sizes
  - pytest:dut/dog/dv/test_dog_lint.py::test_illegal_size_is_an_error
  - lint:dut/dog/dv/test_dog_lint.py
  also:
  - pytest:siftqual/tests/test_full_size.py::test_full_size_stream
  - pytest:dut/dog/dv/test_dog_harness.py::test_aspect_extremes
  - pytest:dut/dog/dv/test_dog_harness.py::test_full_size
- id: REQ-SYS-2
  tests:
  - synth:test_bank_ram_maps_to_ramb36
  - synth:test_bank_ram_maps_to_nx_ram_with_read_first_in_fabric
  - lint:dut/match/dv/test_match_top.py
  - regress:uvm_smoke.SparseStreamTest
  - lint:dut/dog/dv/test_dog_lint.py
  - pytest:dut/dog/dv/test_dog_pyramid.py::test_dog_pyramid_small
  - pytest:dut/dog/dv/test_dog_harness.py::test_harness_small
  - synth:test_pyramid_line_buffers_map_to_block_ram
  also:
  - synth:test_core_synthesizes_and_every_cell_is_counted
  - regress:uvm_dog_smoke.DogBackToBackTest
  - regress:uvm_dog_smoke.DogRandomIdleTest
  - regress:uvm_dog_smoke.DogLongGapTest
- id: REQ-SYS-3
  tests:
  - regress:uvm_smoke.RegisterChangeTest
  - regress:top_smoke.real_images
  - regress:uvm_smoke.ConfigExtremesTest
  - regress:uvm_smoke.RegisterReadbackTest
  - regress:regs.reset_values
  - regress:regs.saturation
  also:
  - pytest:dut/match/dv/test_match_regs.py::test_match_regs
  - regress:top.registers_at_sof
  - regress:top_default.defaults_modest
  coverpoints:
  - config.match_threshold
  - config.feature_limit
  - config.suppress_radius
  - config.ratio
  - code:match_regs
  - config.threshold_x_ratio
- id: REQ-RX-1
  tests:
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_extra_malformed_packet_counts_once
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_malformed_payload_packet_lost_and_filled
  - pytest:siftqual/net/tests/test_packets.py::test_header_dataclasses_round_trip
  - pytest:siftqual/net/tests/test_packets.py::test_unpack_rejects_non_udp
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_parse
- id: REQ-RX-2
  tests:
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_extra_malformed_packet_counts_once
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_malformed_payload_packet_lost_and_filled
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_accepts_padding_options_short_udp_length_and_zero_checksum
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_udp_length_shorter_than_slot_fills
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_parse
- id: REQ-RX-3
  tests:
  - pytest:siftqual/camera/tests/test_camera.py::test_udp_checksum_off_and_other_port
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_extra_malformed_packet_counts_once
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_malformed_payload_packet_lost_and_filled
  - pytest:siftqual/net/tests/test_packets.py::test_header_dataclasses_round_trip
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_parse
- id: REQ-RX-4
  tests:
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_extra_malformed_packet_counts_once
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_malformed_payload_packet_lost_and_filled
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_accepts_padding_options_short_udp_length_and_zero_checksum
  - pytest:siftqual/net/tests/test_checksum.py::test_rfc1071_example
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_parse
- id: REQ-RX-5
  tests:
  - pytest:siftqual/camera/tests/test_camera.py::test_udp_checksum_off_and_other_port
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/camera/tests/test_faults.py::test_faults_on_a_stream_without_udp_checksums
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_hand_built_capture_1000_byte_payload_udp_checksum_zero
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_extra_malformed_packet_counts_once
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_parse
- id: REQ-RX-6
  tests:
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_extra_malformed_packet_counts_once
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_malformed_payload_packet_lost_and_filled
  - pytest:siftqual/net/tests/test_packets.py::test_gvsp_header_bit_layout
  - pytest:siftqual/net/tests/test_packets.py::test_gvsp_trailer_and_payload_layout
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_parse
- id: REQ-RX-7
  tests:
  - pytest:siftqual/tests/test_cli.py::test_model_on_hand_built_capture
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_duplicate_leader
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_bad_leader_opens_nothing_and_next_leader_recovers
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_unchecked_leader_fields
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_block
- id: REQ-RX-8
  tests:
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_bad_leader_opens_nothing_and_next_leader_recovers
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_packets_without_leader
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_block
- id: REQ-RX-9
  tests:
  - pytest:siftqual/tests/test_cli.py::test_model_on_hand_built_capture
  - pytest:siftqual/camera/tests/test_camera.py::test_receiver_reassembles_camera_stream
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_hand_built_capture_1000_byte_payload_udp_checksum_zero
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_slot_size_learned_when_packet_1_lost
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  - regress:uvm_frontend_smoke.FrontendSmokeTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_block
- id: REQ-RX-10
  tests:
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_malformed_payload_packet_lost_and_filled
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_slot_size_learned_when_packet_1_lost
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_late_and_duplicate_payload
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_block
- id: REQ-RX-11
  tests:
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_malformed_payload_packet_lost_and_filled
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_udp_length_shorter_than_slot_fills
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_rx_max_payload_caps_slot
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_oversize_within_and_beyond_frame
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_block
- id: REQ-RX-12
  tests:
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/camera/tests/test_faults.py::test_missing_trailer_on_last_image_closes_at_end_of_stream
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_new_leader_closes_open_block
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_end_of_stream_closes_block
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_trailer_before_end_is_truncated
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  - regress:uvm_frontend_smoke.FrontendEosTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_block
- id: REQ-RX-13
  tests:
  - pytest:siftqual/tests/test_cli.py::test_model_on_hand_built_capture
  - pytest:siftqual/camera/tests/test_camera.py::test_receiver_reassembles_camera_stream
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_clean_blocks
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  - regress:uvm_frontend_smoke.FrontendSmokeTest
  - regress:uvm_frontend_smoke.FrontendResetTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  - pytest:siftqual/tests/test_full_size.py::test_full_size_stream
  coverpoints:
  - code:gvsp_rx_block
- id: REQ-RX-14
  tests:
  - pytest:siftqual/camera/tests/test_faults.py::test_flag_values_agree_with_receiver
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_block
- id: REQ-RX-15
  tests:
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_clean_blocks
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_extra_malformed_packet_counts_once
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_counters_saturate
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  - regress:uvm_frontend_smoke.FrontendResetTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_error_class_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx_faults.py::test_gvsp_rx_faults
  coverpoints:
  - code:gvsp_rx_cnt
- id: REQ-RX-16
  tests:
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_mac_error_drops_the_frame_before_any_check
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  coverpoints:
  - code:gvsp_rx
  - code:frontend_top
- id: REQ-RX-17
  tests:
  - pytest:siftqual/model/tests/test_gvsp_rx.py::test_end_of_stream_is_one_event_in_order
  - pytest:siftqual/tests/test_sim_capture.py::test_sim_capture_exits_0
  - regress:uvm_frontend_smoke.FrontendErrorClassesTest
  - regress:uvm_frontend_smoke.FrontendFuzzTest
  - regress:uvm_frontend_smoke.FrontendEosTest
  coverpoints:
  - code:gvsp_rx
- id: REQ-RX-18
  tests:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_clean_capture_equals_model
  - pytest:dut/rx/dv/test_gvsp_rx.py::test_gvsp_rx
  - regress:uvm_frontend_smoke.FrontendLineRateTest
  - regress:uvm_frontend_smoke.FrontendPayloadDropTest
  also:
  - pytest:dut/frontend/dv/test_frontend_top.py::test_full_size_capture
  - pytest:uvm_env/env/tests_pytest/test_frontend_env.py::test_pyuvm_test_passes
  coverpoints:
  - code:gvsp_rx
  - code:gvsp_rx_desc_q
  - code:gvsp_rx_ram
- id: REQ-RX-19
  tests:
  - pytest:dut/rx/dv/test_gvsp_rx.py::test_gvsp_rx
  - regress:uvm_frontend_smoke.FrontendResetTest
  coverpoints:
  - code:gvsp_rx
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
- id: REQ-KP-1
  tests:
  - pytest:siftqual/model/tests/test_detect.py::test_margin
  - pytest:siftqual/model/tests/test_detect.py::test_octave_smaller_than_margin_has_no_keypoints
  - pytest:siftqual/model/tests/test_detect.py::test_margin_is_descriptor_radius_plus_one
  - pytest:siftqual/model/tests/test_detect.py::test_real_image_exhaustive
  - pytest:siftqual/model/tests/test_detect.py::test_real_image_keypoints_loop_check
- id: REQ-KP-2
  tests:
  - pytest:siftqual/model/tests/test_detect.py::test_contrast_threshold_boundary
  - pytest:siftqual/model/tests/test_detect.py::test_contrast_threshold_is_a_parameter
  - pytest:siftqual/model/tests/test_detect.py::test_contrast_sign_of_maxima_and_minima
  - pytest:siftqual/model/tests/test_detect.py::test_contrast_sign_positive_cases
  - pytest:siftqual/model/tests/test_detect.py::test_real_image_exhaustive
- id: REQ-KP-3
  tests:
  - pytest:siftqual/model/tests/test_descriptor.py::test_rotation_by_90_degrees
  - pytest:siftqual/model/tests/test_detect.py::test_gaussian_blob_found_at_centre
  - pytest:siftqual/model/tests/test_detect.py::test_contrast_sign_of_maxima_and_minima
  - pytest:siftqual/model/tests/test_detect.py::test_contrast_sign_positive_cases
  - pytest:siftqual/model/tests/test_detect.py::test_strictness_plateaus_give_nothing
- id: REQ-KP-4
  tests:
  - pytest:siftqual/model/tests/test_detect.py::test_edge_test_boundary
  - pytest:siftqual/model/tests/test_detect.py::test_edge_test_mixed_derivative
  - pytest:siftqual/model/tests/test_detect.py::test_real_image_exhaustive
  - pytest:siftqual/model/tests/test_detect.py::test_real_image_keypoints_loop_check
  - pytest:siftqual/model/tests/test_detect.py::test_random_dog_model_keypoints_are_spec_keypoints
- id: REQ-KP-5
  tests:
  - pytest:siftqual/model/tests/test_detect.py::test_gaussian_blob_found_at_centre
  - pytest:siftqual/model/tests/test_detect.py::test_refinement_half_rounds_away_from_zero
  - pytest:siftqual/model/tests/test_detect.py::test_refinement_independent_formula_random
  - pytest:siftqual/model/tests/test_detect.py::test_div_round_convention
  - pytest:siftqual/model/tests/test_detect.py::test_scale_step_by_hand
  - pytest:siftqual/model/tests/test_detect.py::test_scale_step_is_within_one
  - pytest:siftqual/model/tests/test_detect.py::test_real_image_exhaustive
- id: REQ-KP-6
  tests:
  - pytest:siftqual/model/tests/test_detect.py::test_order_emission_line_then_octave_column_layer
  - pytest:siftqual/model/tests/test_detect.py::test_real_image_exhaustive
  - pytest:siftqual/model/tests/test_detect.py::test_random_dog_model_keypoints_are_spec_keypoints
  - pytest:siftqual/model/tests/test_pipeline.py::test_chain_against_independent_oracles
  - pytest:siftqual/model/tests/test_spec_tables.py::test_detector_constants
- id: REQ-ORI-1
  tests:
  - pytest:siftqual/model/tests/test_descriptor.py::test_orientation_and_descriptor_equal_loop_oracle
  - pytest:siftqual/model/tests/test_descriptor.py::test_rotation_by_90_degrees
  - pytest:siftqual/model/tests/test_gradient.py::test_isqrt_exhaustive_over_gradient_range
  - pytest:siftqual/model/tests/test_gradient.py::test_isqrt_boundaries_and_random_vs_math_isqrt
  - pytest:siftqual/model/tests/test_gradient.py::test_window_gradients_match_scalar_definition
- id: REQ-ORI-2
  tests:
  - pytest:siftqual/model/tests/test_descriptor.py::test_rotation_by_90_degrees
  - pytest:siftqual/model/tests/test_gradient.py::test_atan2q_scalar_oracle_small_grid
  - pytest:siftqual/model/tests/test_gradient.py::test_atan2q_large_grid_equals_spec_definition
  - pytest:siftqual/model/tests/test_gradient.py::test_atan2q_is_nearest_unit
  - pytest:siftqual/model/tests/test_gradient.py::test_atan2q_axes_origin_diagonals
- id: REQ-ORI-3
  tests:
  - pytest:siftqual/model/tests/test_descriptor.py::test_weight_tables
  - pytest:siftqual/model/tests/test_descriptor.py::test_window_tables
  - pytest:siftqual/model/tests/test_descriptor.py::test_orientation_and_descriptor_equal_loop_oracle
  - pytest:siftqual/model/tests/test_descriptor.py::test_orientation_oracle_on_random_layers
  - pytest:siftqual/model/tests/test_descriptor.py::test_rotation_by_90_degrees
- id: REQ-ORI-4
  tests:
  - pytest:siftqual/model/tests/test_descriptor.py::test_orientation_and_descriptor_equal_loop_oracle
  - pytest:siftqual/model/tests/test_descriptor.py::test_orientation_oracle_on_random_layers
  - pytest:siftqual/model/tests/test_descriptor.py::test_dominant_orientation_random_histograms
  - pytest:siftqual/model/tests/test_descriptor.py::test_dominant_orientation_by_hand
  - pytest:siftqual/model/tests/test_descriptor.py::test_rotation_by_90_degrees
- id: REQ-ORI-5
  tests:
  - pytest:siftqual/model/tests/test_descriptor.py::test_orientation_and_descriptor_equal_loop_oracle
  - pytest:siftqual/model/tests/test_descriptor.py::test_second_orientation_random_histograms
  - pytest:siftqual/model/tests/test_descriptor.py::test_second_orientation_by_hand
  - pytest:siftqual/model/tests/test_pipeline.py::test_chain_against_independent_oracles
  - regress:kp_filter.second_orientations
- id: REQ-DESC-1
  tests:
  - pytest:siftqual/model/tests/test_descriptor.py::test_window_geometry_rule
  - pytest:siftqual/model/tests/test_descriptor.py::test_window_tables
  - pytest:siftqual/model/tests/test_descriptor.py::test_orientation_and_descriptor_equal_loop_oracle
  - pytest:siftqual/model/tests/test_descriptor.py::test_rotation_by_90_degrees
  - pytest:siftqual/model/tests/test_spec_tables.py::test_descriptor_geometry_table
- id: REQ-DESC-2
  tests:
  - pytest:siftqual/model/tests/test_descriptor.py::test_window_tables
  - pytest:siftqual/model/tests/test_descriptor.py::test_orientation_and_descriptor_equal_loop_oracle
  - pytest:siftqual/model/tests/test_descriptor.py::test_constant_gradient_layout
  - pytest:siftqual/model/tests/test_descriptor.py::test_sector_rotates_with_theta_k
  - pytest:siftqual/model/tests/test_descriptor.py::test_rotation_by_90_degrees
- id: REQ-DESC-3
  tests:
  - pytest:siftqual/model/tests/test_descriptor.py::test_weight_tables
  - pytest:siftqual/model/tests/test_descriptor.py::test_orientation_and_descriptor_equal_loop_oracle
  - pytest:siftqual/model/tests/test_descriptor.py::test_constant_gradient_layout
  - pytest:siftqual/model/tests/test_descriptor.py::test_rotation_by_90_degrees
  - pytest:siftqual/model/tests/test_spec_tables.py::test_descriptor_layout_and_quantisation
- id: REQ-DESC-4
  tests:
  - pytest:siftqual/model/tests/test_descriptor.py::test_orientation_and_descriptor_equal_loop_oracle
  - pytest:siftqual/model/tests/test_descriptor.py::test_normalise_random_against_oracle
  - pytest:siftqual/model/tests/test_descriptor.py::test_normalise_properties
  - pytest:siftqual/model/tests/test_descriptor.py::test_real_descriptors_properties
  - pytest:siftqual/model/tests/test_descriptor.py::test_rotation_by_90_degrees
- id: REQ-REC-1
  tests:
  - pytest:siftqual/tests/test_cli.py::test_keypoint_lines_are_consistent
  - pytest:siftqual/model/tests/test_pipeline.py::test_records_decode_to_detections
  - pytest:siftqual/model/tests/test_record.py::test_sizes
  - regress:bank_ram.random_traffic
  also:
  - pytest:dut/match/dv/test_match_bank_ram.py::test_match_bank_ram
- id: REQ-REC-2
  tests:
  - pytest:siftqual/tests/test_cli.py::test_keypoint_lines_are_consistent
  - pytest:siftqual/model/tests/test_pipeline.py::test_records_decode_to_detections
  - pytest:siftqual/model/tests/test_record.py::test_sizes
  - pytest:siftqual/model/tests/test_record.py::test_byte_zero_holds_top_bits
  - pytest:siftqual/model/tests/test_record.py::test_hex_is_450_digits_msb_first
- id: REQ-KPS-1
  tests:
  - regress:uvm_smoke.MalformedStreamTest
  - regress:kp_filter.malformed_streams
  - regress:uvm_smoke.SparseStreamTest
  also:
  - regress:uvm.BackpressureTest
  - pytest:dut/match/dv/test_match_kp_filter.py::test_match_kp_filter
  - pytest:dut/match/dv/test_match_kp_filter.py::test_lint
  coverpoints:
  - code:match_kp_filter
- id: REQ-KPS-2
  tests:
  - regress:uvm_smoke.MalformedStreamTest
  - regress:kp_filter.malformed_streams
  also:
  - pytest:dut/match/dv/test_match_kp_filter.py::test_match_kp_filter
  - pytest:dut/match/dv/test_match_kp_filter.py::test_lint
  - regress:top.malformed
  coverpoints:
  - code:match_kp_filter
  - code:match_kp_filter_cover
- id: REQ-KPS-3
  tests:
  - regress:kp_filter.reset_mid_frame
  - regress:engine_all.empty_bank_and_reset
  - regress:eth_udp_tx.reset_mid_frame
  also:
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_eth_udp_tx_sim
  - pytest:dut/match/dv/test_match_kp_filter.py::test_match_kp_filter
  - pytest:dut/match/dv/test_match_kp_filter.py::test_lint
  coverpoints:
  - code:match_kp_filter
- id: REQ-MATCH-1
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:uvm_smoke.FifoFullTest
  - regress:bank_ram.random_traffic
  also:
  - regress:uvm.RandomStreamTest
  - pytest:dut/match/dv/test_match_bank_ram.py::test_match_bank_ram
  - pytest:dut/match/dv/test_match_bank_ram.py::test_lint
  coverpoints:
  - banks.write
  - code:match_bank_ram
  - code:match_kp_filter_cover
- id: REQ-MATCH-2
  tests:
  - regress:uvm_smoke.CornerCasesTest
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:kp_filter.suppression_and_limit
  - regress:kp_filter.select_corners
  - regress:kp_filter.second_orientations
  - pytest:siftqual/model/tests/test_budget.py::test_suppression_history_includes_dropped_candidates
  - pytest:siftqual/model/tests/test_budget.py::test_second_orientation_shares_its_firsts_fate
  - pytest:siftqual/model/tests/test_budget.py::test_second_orientation_as_a_frames_first_kp_is_compared
  - pytest:siftqual/model/tests/test_budget.py::test_second_orientations_stay_out_of_the_history
  also:
  - regress:uvm.RandomStreamTest
  coverpoints:
  - suppression.frame
  - code:match_kp_filter
  - code:match_kp_filter_cover
- id: REQ-MATCH-3
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:kp_filter.suppression_and_limit
  - regress:kp_filter.select_corners
  - regress:kp_filter.feature_budget
  - regress:uvm_smoke.KeypointFloodTest
  - pytest:siftqual/model/tests/test_budget.py::test_band_edges_are_eighths_of_the_rows
  - pytest:siftqual/model/tests/test_budget.py::test_held_set_is_each_bands_strongest_then_the_rest
  - pytest:siftqual/model/tests/test_budget.py::test_every_band_keeps_its_guarantee
  - pytest:siftqual/model/tests/test_budget.py::test_victim_is_the_lowest_score_at_the_highest_slot
  - pytest:siftqual/model/tests/test_budget.py::test_a_band_under_its_guarantee_evicts_whatever_its_score
  also:
  - regress:uvm.RandomStreamTest
  - pytest:dut/match/dv/test_match_kp_filter.py::test_match_kp_filter
  coverpoints:
  - features.count
  - budget.decision
  - code:match_kp_filter
  - code:match_kp_filter_cover
  - code:match_budget
- id: REQ-MATCH-4
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:engine_all.random_banks
  also:
  - regress:uvm.RandomStreamTest
  - pytest:dut/match/dv/test_match_engine.py::test_match_engine
  - pytest:dut/match/dv/test_match_engine.py::test_lint
  coverpoints:
  - code:match_l1_dist
- id: REQ-MATCH-5
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:engine.ties
  - regress:engine_all.random_banks
  - regress:engine_all.ties
  also:
  - regress:uvm.RandomStreamTest
  coverpoints:
  - ties.d2
  - code:match_engine
  - code:match_engine_cover
- id: REQ-MATCH-6
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:engine.threshold_and_ratio_corners
  - regress:engine_all.random_banks
  - regress:engine_all.threshold_and_ratio_corners
  also:
  - regress:uvm.RandomStreamTest
  coverpoints:
  - threshold.d1
  - code:match_engine
  - code:match_engine_cover
- id: REQ-MATCH-7
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:engine.threshold_and_ratio_corners
  - regress:engine_all.random_banks
  - regress:engine_all.threshold_and_ratio_corners
  also:
  - regress:uvm.RandomStreamTest
  coverpoints:
  - config.ratio
  - config.threshold_x_ratio
  - code:match_engine
- id: REQ-MATCH-8
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:top_smoke.real_images
  - regress:uvm_smoke.FifoFullTest
  - regress:fifo.random_push_pop
  also:
  - regress:uvm.RandomStreamTest
  - pytest:dut/match/dv/test_match_fifo.py::test_match_fifo
  coverpoints:
  - code:match_fifo
- id: REQ-TX-1
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:top_smoke.real_images
  - regress:uvm_smoke.SparseStreamTest
  also:
  - regress:uvm.BackpressureTest
  - regress:top.real_images
  - regress:top.long_run
  coverpoints:
  - transport.eth_stall
  - transport.kp_wait
  - code:match_tx
- id: REQ-TX-2
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:top_smoke.real_images
  - regress:uvm_smoke.ConfigExtremesTest
  - regress:eth_udp_tx.frames_full_rate
  - regress:eth_udp_tx.frames_random_stalls
  also:
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_eth_udp_tx_sim
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_lint
  - regress:top.real_images
  coverpoints:
  - code:eth_udp_tx
- id: REQ-TX-3
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:top_smoke.real_images
  - regress:uvm_smoke.ConfigExtremesTest
  - regress:eth_udp_tx.frames_full_rate
  - regress:eth_udp_tx.frames_random_stalls
  also:
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_eth_udp_tx_sim
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_lint
  - regress:top.real_images
  coverpoints:
  - code:eth_udp_tx
- id: REQ-TX-4
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:top_smoke.real_images
  - regress:uvm_smoke.ConfigExtremesTest
  - regress:eth_udp_tx.frames_full_rate
  - regress:eth_udp_tx.frames_random_stalls
  also:
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_eth_udp_tx_sim
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_lint
  - regress:top.real_images
  coverpoints:
  - code:eth_udp_tx
- id: REQ-TX-5
  tests:
  - regress:uvm_smoke.CornerCasesTest
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:top_smoke.real_images
  - regress:uvm_smoke.FifoFullTest
  also:
  - regress:top.real_images
  - regress:top_default.defaults_modest
  coverpoints:
  - code:match_tx
- id: REQ-TX-6
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:top_smoke.real_images
  - regress:uvm_smoke.ConfigExtremesTest
  also:
  - regress:uvm.RandomStreamTest
  - regress:top.real_images
  - regress:top.random_streams
  coverpoints:
  - code:match_tx
- id: REQ-TX-7
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:top_smoke.real_images
  also:
  - regress:top.real_images
  - regress:top_default.defaults_modest
  - pytest:dut/match/dv/test_match_top.py::test_match_top
  coverpoints:
  - code:match_tx
- id: REQ-TX-8
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:top_smoke.real_images
  - regress:uvm_smoke.KeypointFloodTest
  also:
  - regress:top.real_images
  - regress:top_default.defaults_modest
  - pytest:dut/match/dv/test_match_top.py::test_match_top
  coverpoints:
  - code:match_tx
- id: REQ-TX-9
  tests:
  - regress:uvm_smoke.CornerCasesTest
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:fifo.random_push_pop
  - regress:fifo.fall_through_latency
  - regress:eth_udp_tx.frames_random_stalls
  - regress:eth_udp_tx.payload_tlast_mismatch
  also:
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_eth_udp_tx_sim
  coverpoints:
  - code:eth_udp_tx
  - code:match_tx_cover
- id: REQ-STAT-1
  tests:
  - regress:uvm_smoke.SmokeRealImagesTest
  - regress:uvm_smoke.KeypointFloodTest
  - regress:regs.reset_values
  - regress:regs.saturation
  - regress:regs.counters
  also:
  - pytest:dut/match/dv/test_match_regs.py::test_match_regs
  coverpoints:
  - code:match_regs
- id: REQ-REG-1
  tests:
  - regress:uvm_smoke.RegisterChangeTest
  - regress:uvm_smoke.ConfigExtremesTest
  - regress:uvm_smoke.RegisterReadbackTest
  - regress:regs.reset_values
  - regress:regs.saturation
  - regress:regs.counters
  also:
  - pytest:dut/match/dv/test_match_regs.py::test_match_regs
  coverpoints:
  - config.match_threshold
  - config.feature_limit
  - code:match_regs
  - config.suppress_radius
  - config.ratio
  - config.threshold_x_ratio
- id: REQ-REG-2
  tests:
  - regress:uvm_smoke.RegisterChangeTest
  - regress:uvm_smoke.ConfigExtremesTest
  - regress:regs.sampling
  also:
  - pytest:dut/match/dv/test_match_regs.py::test_match_regs
  - regress:top.registers_at_sof
  - pytest:dut/match/dv/test_match_top.py::test_match_top
  coverpoints:
  - code:match_regs
  - code:match_top
- id: REQ-CAM-1
  tests:
  - pytest:siftqual/camera/tests/test_capture.py::test_images_to_pcap_round_trip
  - pytest:siftqual/camera/tests/test_capture.py::test_load_image_formats
  - pytest:siftqual/camera/tests/test_capture.py::test_load_image_errors
  - pytest:siftqual/camera/tests/test_capture.py::test_builtin_images
  - pytest:siftqual/camera/tests/test_fit_mosaic.py::test_fit_geometry
- id: REQ-CAM-2
  tests:
  - pytest:siftqual/camera/tests/test_capture.py::test_images_to_pcap_round_trip
  - pytest:siftqual/camera/tests/test_fit_mosaic.py::test_mosaic_sampling
- id: REQ-CAM-3
  tests:
  - pytest:siftqual/camera/tests/test_camera.py::test_packets_cross_checked_with_dpkt
  - pytest:siftqual/camera/tests/test_camera.py::test_gvsp_layout_of_a_block
  - pytest:siftqual/camera/tests/test_camera.py::test_block_id_wraps_skipping_zero_and_ids_continue
  - pytest:siftqual/camera/tests/test_camera.py::test_line_rate_schedule
  - pytest:siftqual/camera/tests/test_camera.py::test_receiver_reassembles_camera_stream
- id: REQ-CAM-4
  tests:
  - pytest:siftqual/camera/tests/test_capture.py::test_images_to_pcap_round_trip
  - pytest:siftqual/camera/tests/test_faults.py::test_fault_produces_its_counter_and_flag
  - pytest:siftqual/camera/tests/test_faults.py::test_missing_trailer_on_last_image_closes_at_end_of_stream
  - pytest:siftqual/camera/tests/test_faults.py::test_faults_are_pure_and_seeded
  - pytest:siftqual/camera/tests/test_faults.py::test_faults_compose
- id: REQ-HARD-1
  tests:
  - pytest:dut/prim/dv/test_prim_tmr_reg.py::test_prim_tmr_reg
  - regress:top_smoke.real_images
  - pytest:fault_injection/tests/test_known_outcomes.py::test_hardened_variant_detects
  - regress:top_upsets.upsets_repaired
  also:
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_eth_udp_tx_sim
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_lint
  - pytest:dut/match/dv/test_match_engine.py::test_lint
  - pytest:dut/match/dv/test_match_kp_filter.py::test_lint
  - pytest:dut/match/dv/test_match_l1_dist.py::test_lint
  coverpoints:
  - code:prim_tmr_reg
  - code:match_top_cover
- id: REQ-HARD-2
  tests:
  - pytest:fault_injection/tests/test_sites.py::test_hardened_sites
  also:
  - pytest:dut/match/dv/test_match_top.py::test_match_top
  - pytest:siftqual/tests/test_synth.py::test_tmr_core_keeps_three_flops_per_voted_bit_on_xc7
- id: REQ-HARD-3
  tests:
  - regress:secded_enc.matches_model
  - regress:secded_dec.matches_model
  - pytest:dut/match/dv/test_match_ecc_ram.py::test_lint
  - pytest:dut/prim/dv/test_prim_secded.py::test_lint
  - regress:top_upsets.upsets_repaired
  - regress:ecc_ram.fault_free
  also:
  - pytest:dut/prim/dv/test_prim_secded.py::test_prim_secded
  - pytest:dut/match/dv/test_match_ecc_ram.py::test_match_ecc_ram
  - pytest:dut/match/dv/test_match_top.py::test_match_top
  coverpoints:
  - code:match_ecc_ram
  - code:prim_secded_enc
  - code:prim_secded_dec
- id: REQ-HARD-4
  tests:
  - pytest:fault_injection/tests/test_known_outcomes.py::test_hardened_variant_detects
  - regress:top_upsets.upsets_repaired
  - regress:ecc_ram.single_error_corrected_and_written_back
  also:
  - pytest:dut/match/dv/test_match_ecc_ram.py::test_match_ecc_ram
  - pytest:dut/match/dv/test_match_top.py::test_match_top
  - pytest:fault_injection/tests/test_campaign.py::test_side_by_side_report
  coverpoints:
  - code:match_ecc_ram
  - code:match_top_cover
  - code:prim_secded_dec
- id: REQ-HARD-5
  tests:
  - regress:top_upsets.upsets_repaired
  - regress:ecc_ram.scrubber_repairs_idle_words
  also:
  - pytest:dut/match/dv/test_match_ecc_ram.py::test_match_ecc_ram
  - pytest:dut/match/dv/test_match_top.py::test_match_top
  coverpoints:
  - code:match_ecc_ram
  - code:match_top_cover
- id: REQ-HARD-6
  tests:
  - pytest:fault_injection/tests/test_known_outcomes.py::test_hardened_variant_detects
  - regress:top_uncorrectable.uncorrectable_flagged
  - regress:ecc_ram.double_error_flagged_never_written_back
  also:
  - pytest:dut/match/dv/test_match_ecc_ram.py::test_match_ecc_ram
  - pytest:dut/match/dv/test_match_top.py::test_match_top
  coverpoints:
  - code:match_ecc_ram
  - code:match_top_cover
- id: REQ-HARD-7
  tests:
  - regress:top_smoke.real_images
  - pytest:fault_injection/tests/test_known_outcomes.py::test_hardened_variant_detects
  - regress:uvm_smoke.RegisterReadbackTest
  - regress:top_upsets.upsets_repaired
  - regress:top_uncorrectable.uncorrectable_flagged
  also:
  - pytest:dut/match/dv/test_match_regs.py::test_lint
  - pytest:dut/match/dv/test_match_top.py::test_match_top
  - pytest:dut/match/dv/test_match_top_harness.py::test_variant_registers
  coverpoints:
  - hardened
  - code:match_regs
- id: REQ-HARD-8
  tests:
  - regress:top_smoke.real_images
  - regress:top_smoke.stream_timing
  - regress:top_upsets.upsets_repaired
  also:
  - pytest:dut/eth/dv/test_eth_udp_tx.py::test_eth_udp_tx_sim
  - pytest:dut/match/dv/test_match_fifo.py::test_match_fifo
  - pytest:dut/match/dv/test_match_top.py::test_match_top
  - pytest:dut/match/dv/test_match_top_harness.py::test_variants_equal_model_and_base
  - pytest:siftqual/tests/test_synth.py::test_tmr_triples_the_control_flops_of_match_regs
- id: REQ-FI-1
  tests:
  - pytest:fault_injection/tests/test_campaign.py::test_list_sites
  - pytest:fault_injection/tests/test_injection.py::test_site_table_matches_the_model
  - pytest:fault_injection/tests/test_sites.py::test_parse_arrays_fields_aliases_memories
  - pytest:fault_injection/tests/test_sites.py::test_base_sites
  - pytest:fault_injection/tests/test_sites.py::test_hardened_sites
- id: REQ-FI-2
  tests:
  - pytest:fault_injection/tests/test_faults.py::test_same_seed_same_list
  - pytest:fault_injection/tests/test_faults.py::test_uniform_over_bits_and_cycles
  - pytest:fault_injection/tests/test_faults.py::test_multi_bit_upsets_are_adjacent_in_one_word
  - pytest:fault_injection/tests/test_faults.py::test_csv_round_trip
  also:
  - pytest:fault_injection/tests/test_campaign.py::test_replay_a_fault_list
- id: REQ-FI-3
  tests:
  - pytest:fault_injection/tests/test_injection.py::test_site_table_matches_the_model
  - pytest:fault_injection/tests/test_known_outcomes.py::test_base_variant_classes
  also:
  - pytest:fault_injection/tests/test_injection.py::test_read_only_sites_inject_as_writable_ones
- id: REQ-FI-4
  tests:
  - pytest:fault_injection/tests/test_classify.py::test_rules_in_order
  - pytest:fault_injection/tests/test_classify.py::test_a_struck_counter_is_not_a_correction
  - pytest:fault_injection/tests/test_classify.py::test_hang_bound
  - pytest:fault_injection/tests/test_known_outcomes.py::test_base_variant_classes
  also:
  - pytest:fault_injection/tests/test_campaign.py::test_replay_a_fault_list
  coverpoints:
  - campaign.class_x_outcome
  - campaign.outcome
- id: REQ-FI-5
  tests:
  - pytest:fault_injection/tests/test_known_outcomes.py::test_base_variant_classes
  - pytest:fault_injection/tests/test_known_outcomes.py::test_early_decisions_equal_full_runs
- id: REQ-FI-6
  tests:
  - pytest:fault_injection/tests/test_stats.py::test_sample_size_95_percent_1_percent
  - pytest:fault_injection/tests/test_stats.py::test_intervals_match_scipy_binomtest
  - pytest:fault_injection/tests/test_stats.py::test_avf_by_structure
  - pytest:fault_injection/tests/test_stats.py::test_design_fit_known_value
  - pytest:fault_injection/tests/test_stats.py::test_upper_bound_zero_3000_trials
  also:
  - pytest:fault_injection/tests/test_campaign.py::test_side_by_side_report
- id: REQ-FI-7
  tests:
  - pytest:fault_injection/tests/test_campaign.py::test_killed_and_resumed_equals_uninterrupted
  - pytest:fault_injection/tests/test_campaign.py::test_user_mistakes_are_one_line_errors
  also:
  - pytest:fault_injection/tests/test_campaign.py::test_dask_local_cluster_equals_local_run
  - pytest:fault_injection/tests/test_campaign.py::test_an_existing_campaign_is_not_overwritten
- id: REQ-FI-8
  tests:
  - pytest:fault_injection/tests/test_frontend_classify.py::test_effect_and_outcome
  also:
  - pytest:fault_injection/tests/test_frontend_sites.py::test_frontend_sites
  - pytest:fault_injection/tests/test_frontend_campaign.py::test_known_outcomes
- id: REQ-FI-9
  tests:
  - pytest:fault_injection/tests/test_dog_classify.py::test_effect_and_outcome
  - pytest:fault_injection/tests/test_dog_classify.py::test_keypoint_level
  also:
  - pytest:fault_injection/tests/test_dog_campaign.py::test_known_outcomes
  - pytest:fault_injection/tests/test_dog_sites.py::test_every_ring_slot_is_a_site
  - pytest:fault_injection/tests/test_dog_sites.py::test_shift_and_pipeline_registers
  - pytest:fault_injection/tests/test_dog_campaign.py::test_early_decisions_equal_full_runs
  - pytest:fault_injection/tests/test_dog_campaign.py::test_small_campaign

