# Testplan of the pipeline (siftqual coverage closure; format in
# siftqual/coverage/testplan.py).  One entry per requirement of dut/SPEC.md; the
# requirements of a block with RTL are in its own fragment (dut/<block>/dv/testplan.yaml,
# named by its block.yaml), read with this file and put in SPEC order:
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
- id: REQ-KP-7
  tests:
  - pytest:siftqual/model/tests/test_engine_budget.py::test_cost_counts_both_discs
  - pytest:siftqual/model/tests/test_engine_budget.py::test_a_burst_beyond_the_depth_drops_the_last_in_stream_order
  - pytest:siftqual/model/tests/test_engine_budget.py::test_refill_per_row_restores_the_credit
  - pytest:siftqual/model/tests/test_engine_budget.py::test_pipeline_flags_a_frame_that_dropped_keypoints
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
