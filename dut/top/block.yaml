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
testplan: dv/testplan.yaml
plugins:
  sim: siftqual.sim_top
