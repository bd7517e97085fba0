# Testplan entries of the matching core: a fragment of coverage/testplan.yaml (where
# the format is described), named by this block's description (block.yaml:
# testplan).  The closure reads the central file and every block's fragment and
# orders the requirements as dut/SPEC.md does.
requirements:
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
- id: REQ-KPS-4
  tests:
  - regress:uvm_smoke.LateFlagsTest
  - regress:kp_filter.malformed_streams
  - pytest:siftqual/model/tests/test_match_core.py::test_late_flags_reach_header_and_records
  - pytest:siftqual/model/tests/test_match_core.py::test_implicit_close_uses_the_open_frames_sof_flags
  also:
  - regress:top.malformed
  - regress:tx.late_flags
  - pytest:dut/match/dv/test_match_tx.py::test_match_tx_sim
  - pytest:siftqual/model/tests/test_pipeline.py::test_records_decode_to_detections
  coverpoints:
  - code:match_kp_filter
  - code:match_tx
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
