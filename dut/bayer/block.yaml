# The block description (siftqual/ground/blocks.py): every layer reads it.
name: bayer
title: the demosaic and grey (bayer_demosaic)
core: siftqual:bayer:demosaic
model: siftqual.model.demosaic
requirements: [BAYER, GREY]
parameters: {W: 2048, H: 1088}
scoreboard: [rgb, grey]
synthesis:
  # The paper's Table 3 reports on NG-Ultra just its Bayer module.
  paper:
    bayer_ng_ultra:
      {label: Bayer, lut: 2514, lut_percent: 0.43, nx_ram: 12,
       note: "NG-Ultra, NX-RAM; no figures for the receiver"}
testplan: dv/testplan.yaml
