# The block description (siftqual/ground/blocks.py): every layer reads it.
name: sift
title: the keypoint core (sift_core)
core: siftqual:sift:core
# Its environment takes grey frames through the RTL pyramid (sift_core_tb), as its
# block tests do: sift_core itself takes the pyramid's layer streams.
env_core: siftqual:sift:core_tb
model: siftqual.model.keypoint_stream
requirements: [KP, ORI, DESC, REC]
# NE0..NE3: orientation and descriptor engines per octave (REQ-KP-7); NR: window
# ring rows per detection layer (dut/sift/README.md).
parameters: {W: 2048, H: 1088, NE0: 12, NE1: 8, NE2: 4, NE3: 2, NR: 44}
scoreboard: [keypoints]
synthesis:
  # Table 3 gives no detector row; its whole pipeline (receiver to matching) is the
  # nearest figure.
  paper:
    pipeline_kintex7_410t:
      {label: T3 pipe, lut_percent: 90.0, ff: 57548, bram_percent: 61.0,
       note: "Kintex-7 410T, the whole pipeline: receiver to matching"}
# Ordered rules over the site path: [pattern, class, structure]; the first match
# wins, the last one files any other flop as control (REQ-FI-1).
fault_sites:
  - ["g_oct[[]*[]].u_octave.g_win[[]*[]].u_win.u_ring.g_slot[[]*[]].mem", memory, sift_window_rings]
  - ["*.u_detect.*.g_slot[[]*[]].mem",        memory, sift_dog_lines]
  - ["*.u_engine.*win*",                       memory, sift_engine_windows]
  - ["*.u_queue.mem",                          memory, sift_admission_queue]
  - ["*.u_results.mem",                        descriptor, sift_result_fifo]
  - ["*.inflight_q*",                          descriptor, sift_in_flight]
  - ["*.u_engine.*acc*",                       descriptor, sift_accumulators]
  - ["*.u_engine.*hist*",                      descriptor, sift_accumulators]
  - ["*.u_div*",                               descriptor, sift_dividers]
  - ["*.res_desc*",                            descriptor, sift_results]
  - ["*.credit_q*",                            control, sift_credit]
  - ["*.u_merge.*",                            control, sift_merger]
  - ["*",                                      control, sift_control]
plugins:
  bench: siftqual.bench.sift
  sim: siftqual.sim_sift
testlist: dv/testlist.yaml
