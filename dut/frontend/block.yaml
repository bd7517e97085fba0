# The block description (siftqual/ground/blocks.py): every layer reads it.
name: frontend
title: the front end (frontend_top, the GVSP receiver into the demosaic and grey)
core: siftqual:frontend:top
model: siftqual.model.gvsp_rx
requirements: [RX, BAYER, GREY]
parameters: {W: 2048, H: 1088, NumBufs: 2}
variants: [base]
# Its campaign's parts: the same build and workload, the sites under a prefix.
parts: {rx: u_rx., bayer: u_bayer.}
scoreboard: [mosaic, rgb, grey, frames, counters]
synthesis:
  # The paper's Bayer module is the demosaic of this block (bayer's description).
  paper_from: [bayer]
plugins:
  campaign: siftqual.fault_injection.blocks.frontend
  bench: siftqual.bench.frontend
  sim: siftqual.sim_frontend
fault_sites:
  - ["u_rx.u_ram.*",           memory, rx_frame_buffer]
  - ["u_rx.u_desc_q.mem",      memory, rx_desc_queue]
  - ["u_rx.u_desc_q.rdata_q",  descriptor, rx_desc_queue]
  - ["u_rx.u_desc_q.*",        control, rx_desc_queue]
  - ["u_rx.u_parse.*",         control, rx_parser]
  - ["u_rx.u_block.q",         control, rx_block_state]
  - ["u_rx.u_block.m_valid_q", control, rx_pixel_out]
  - ["u_rx.u_block.m_sof_q",   control, rx_pixel_out]
  - ["u_rx.u_block.m_eof_q",   control, rx_pixel_out]
  - ["u_rx.u_block.*",         descriptor, rx_pixel_out]
  - ["u_rx.u_cnt.*",           control, rx_counters]
  - ["u_rx.*",                 control, rx_ring_control]
  - ["u_bayer.u_raw.*",        memory, bayer_line_buffers]
  - ["u_bayer.u_row.*",        memory, bayer_line_buffers]
  - ["u_bayer.open_q",         control, bayer_position]
  - ["u_bayer.emit_q",         control, bayer_position]
  - ["u_bayer.col_q",          control, bayer_position]
  - ["u_bayer.row_q",          control, bayer_position]
  - ["u_bayer.tl_*",           control, bayer_position]
  - ["u_bayer.a_pix_q",        descriptor, bayer_pipeline]
  - ["u_bayer.win_*",          descriptor, bayer_pipeline]
  - ["u_bayer.*rgb*",          descriptor, bayer_pipeline]
  - ["u_bayer.m_[rgb]_o",      descriptor, bayer_pipeline]
  - ["u_bayer.u_grey.*",       descriptor, bayer_pipeline]
  - ["u_bayer.*",              control, bayer_pipeline]
  - ["meta_q",                 descriptor, frontend_meta_queue]
  - ["used_q",                 control, frontend_meta_queue]
  - ["*",                      control, top_control]
testlist: dv/testlist.yaml
