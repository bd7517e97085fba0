# The block description (siftqual/ground/blocks.py): every layer reads it.
name: top
title: the whole pipeline (siftqual_top, camera packets in, match packets out)
core: siftqual:top:pipeline
# Its environment and harness build the top with its observation ports
# (the grey and keypoint streams, busy_o).
env_core: siftqual:top:dv
model: siftqual.model.run
requirements: [TOP]
# The paper's sensor and feature budget; the keypoint core's and the matching
# core's builds (their block descriptions say why).
parameters: {W: 2048, H: 1088, NumBufs: 2, NE0: 12, NE1: 8, NE2: 4, NE3: 2, NR: 44,
             LimitMax: 512, P: 1}
scoreboard: [frames, keypoints, tx_packets, registers]
synthesis:
  # Mapped apart and counted per instance (siftqual/synth_parts.py), as the
  # keypoint core is: its 26 engines and 4 detectors, the pyramid and the
  # matching core as black boxes (in one Yosys run the whole pipeline outgrows
  # YoWASP's 4 GiB address space: "thrown Wasm exception" in ABC9's pass).
  parts: [sift_engine, sift_detect, dog_pyramid, match_top]
  paper:
    pipeline_kintex7_410t:
      {label: T3 pipe, lut_percent: 90.0, ff: 57548, bram_percent: 61.0,
       note: "Kintex-7 410T, the whole pipeline: receiver to matching"}
testplan: dv/testplan.yaml
testlist: dv/testlist.yaml
plugins:
  sim: siftqual.sim_top
  bench: siftqual.bench.top
