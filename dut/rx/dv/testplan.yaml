# Testplan entries of the GVSP receiver: a fragment of coverage/testplan.yaml (where
# the format is described), named by this block's description (block.yaml:
# testplan).  The closure reads the central file and every block's fragment and
# orders the requirements as dut/SPEC.md does.
requirements:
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
