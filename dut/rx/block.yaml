# The block description (siftqual/ground/blocks.py): every layer reads it.
name: rx
title: the GVSP receiver (gvsp_rx)
core: siftqual:rx:gvsp
model: siftqual.model.gvsp_rx
requirements: [RX]
parameters: {W: 2048, H: 1088, NumBufs: 2}
scoreboard: [mosaic, frames, counters]
testplan: dv/testplan.yaml
