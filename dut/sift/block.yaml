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
  # Mapped apart and counted per instance (siftqual/synth_parts.py): the core with
  # its 26 engines and 4 detectors as black boxes, each distinct one once.
  parts: [sift_engine, sift_detect]
  # Table 3 gives no detector row; its whole pipeline (receiver to matching) is the
  # nearest figure.
  paper:
    pipeline_kintex7_410t:
      {label: T3 pipe, lut_percent: 90.0, ff: 57548, bram_percent: 61.0,
       note: "Kintex-7 410T, the whole pipeline: receiver to matching"}
# Ordered rules over the site path: [pattern, class, structure]; the first match
# wins, the last one files any other flop as control (REQ-FI-1).  Paths are under
# sift_core; g_oct[k].u_octave is octave k (fault_injection/README.md, "The
# keypoint core").
fault_sites:
  # window rings of G[k][1..3] (dog_ring slots) and their read registers
  - ["g_oct[[]*[]].u_octave.g_win[[]*[]].u_win.u_ring.*",            memory, sift_window_rings]
  - ["g_oct[[]*[]].u_octave.g_win[[]*[]].u_win.*",                   control, sift_window_control]
  # the detector's DoG line RAMs (dog_ring slots) and read registers
  - ["g_oct[[]*[]].u_octave.u_detect.g_layer[[]*[]].u_lines.*",      memory, sift_dog_lines]
  - ["*.u_detect.u_div_[xy].*",                                      descriptor, sift_dividers]
  - ["*.u_detect.fifo_q",                                            descriptor, sift_detect_fifo]
  - ["*.u_detect.s[1-4]_*",                                          descriptor, sift_detect_pipeline]
  - ["*.u_detect.win_q",                                             descriptor, sift_detect_pipeline]
  - ["*.u_detect.cur_q",                                             descriptor, sift_detect_pipeline]
  - ["*.u_detect.kp_*_o",                                            descriptor, sift_detect_pipeline]
  - ["*.u_detect.q[xy]_q",                                           descriptor, sift_detect_pipeline]
  - ["*.u_detect.got_[xy]_q",                                        descriptor, sift_detect_pipeline]
  - ["*.u_detect.overflow_o",                                        control, sift_counters]
  - ["*.u_detect.*",                                                 control, sift_detect_control]
  # the engines: window slots, histograms, accumulators, dividers, pipelines
  - ["*.u_engine.mem_q",                                             memory, sift_engine_windows]
  - ["*.u_engine.wc[mp0]*_q",                                        memory, sift_engine_windows]
  - ["*.u_engine.*state_q",                                          control, sift_engine_control]
  - ["*.u_engine.u_ori.hs_q",                                        descriptor, sift_histograms]
  - ["*.u_engine.u_ori.h_q",                                         descriptor, sift_histograms]
  - ["*.u_engine.u_desc.g_bank[[]*[]].*",                             descriptor, sift_accumulators]
  - ["*.u_engine.u_desc.[sw]*_q",                                    descriptor, sift_accumulators]
  - ["*.u_engine.u_norm.[cqs][lp_]*_q",                              descriptor, sift_accumulators]
  - ["*.u_engine.*u_div.*",                                          descriptor, sift_dividers]
  - ["*.u_engine.u_ori.u_off[12].*",                                 descriptor, sift_dividers]
  - ["*.u_engine.*cnt_q",                                            control, sift_engine_control]
  - ["*.u_engine.u_norm.pos_q",                                      control, sift_engine_control]
  - ["*.u_engine.*slot_q",                                           control, sift_engine_control]
  - ["*.u_engine.[cf]*_q",                                           control, sift_engine_control]
  - ["*.u_engine.*",                                                 descriptor, sift_engine_pipeline]
  # admission queue, in-flight table, reorder store
  - ["*.u_queue.mem",                                                memory, sift_admission_queue]
  - ["*.u_queue.rdata_o",                                            descriptor, sift_admission_queue]
  - ["*.u_queue.*",                                                  control, sift_admission_queue]
  - ["*.inflight_q",                                                 descriptor, sift_in_flight]
  - ["*.u_results.mem",                                              memory, sift_reorder_store]
  - ["*.u_results.head_word_q",                                      descriptor, sift_reorder_store]
  - ["*.u_results.*",                                                control, sift_reorder_control]
  # the copier, the credit rule, the status counters, the merger
  - ["*.u_octave.c[!r]*_q",                                          control, sift_copier]
  - ["*.u_octave.cr*_q",                                             control, sift_credit]
  - ["*.u_octave.[dlb][ruo]*_o",                                     control, sift_counters]
  - ["u_merge.frames_o",                                             control, sift_counters]
  - ["u_merge.out_data_q",                                           descriptor, sift_merger]
  - ["u_merge.out_score_q",                                          descriptor, sift_merger]
  - ["u_merge.*",                                                    control, sift_merger]
  - ["*.u_octave.*_q",                                               control, sift_frame_state]
  - ["flush_q",                                                      control, sift_frame_state]
  - ["*",                                                            control, sift_control]
plugins:
  bench: siftqual.bench.sift
  campaign: siftqual.fault_injection.blocks.sift
  sim: siftqual.sim_sift
testlist: dv/testlist.yaml
