# The block description (siftqual/ground/blocks.py): every layer reads it.
name: dog
title: the Gaussian and DoG pyramid (dog_pyramid)
core: siftqual:dog:pyramid
model: siftqual.model.pyramid
requirements: [DOG]
parameters: {W: 2048, H: 1088}
scoreboard: [gauss, dog]
synthesis:
  # Table 3 gives no pyramid row; its whole pipeline (receiver to matching) is the
  # nearest figure, and the pyramid its largest part.
  paper:
    pipeline_kintex7_410t:
      {label: T3 pipe, lut_percent: 90.0, ff: 57548, bram_percent: 61.0,
       note: "Kintex-7 410T, the whole pipeline: receiver to matching"}
plugins:
  campaign: siftqual.fault_injection.blocks.dog
  bench: siftqual.bench.dog
fault_sites:
  - ["u_init.u_vpass.u_ring.g_slot[[]*[]].mem", memory, dog_line_buffers_init]
  - ["g_oct[[]0[]].*.u_ring.g_slot[[]*[]].mem", memory, dog_line_buffers_o0]
  - ["g_oct[[]1[]].*.u_ring.g_slot[[]*[]].mem", memory, dog_line_buffers_o1]
  - ["g_oct[[]2[]].*.u_ring.g_slot[[]*[]].mem", memory, dog_line_buffers_o2]
  - ["g_oct[[]3[]].*.u_ring.g_slot[[]*[]].mem", memory, dog_line_buffers_o3]
  - ["*.u_ring.rdata_o",                        memory, dog_ring_read]
  - ["*.u_hpass.sr_q",                          descriptor, dog_shift_registers]
  - ["*.u_hpass.csr_q",                         descriptor, dog_shift_registers]
  - ["*.u_hpass.tsr_q",                         descriptor, dog_shift_registers]
  - ["*.u_hpass.tcsr_q",                        descriptor, dog_shift_registers]
  - ["*.u_mac.*_o",                             descriptor, dog_mac]
  - ["*.u_mac.fold_q",                          descriptor, dog_mac]
  - ["*.u_mac.prod_q",                          descriptor, dog_mac]
  - ["*.u_vpass.v1_pix_q",                      descriptor, dog_pipeline]
  - ["*win_q",                                  descriptor, dog_pipeline]
  - ["*centre_q",                               descriptor, dog_pipeline]
  - ["*.u_hpass.m_data_o",                      descriptor, dog_pipeline]
  - ["*.u_hpass.m_centre_o",                    descriptor, dog_pipeline]
  - ["*.u_octave.m_gauss_o",                    descriptor, dog_layer_out]
  - ["*.u_octave.m_dog_o",                      descriptor, dog_layer_out]
  - ["*.u_decimate.m_data_o",                   descriptor, dog_layer_out]
  - ["*.u_vpass.tail_q",                        control, dog_tail]
  - ["*.u_vpass.tv_q",                          control, dog_tail]
  - ["*.u_vpass.tcol_q",                        control, dog_tail]
  - ["*.u_hpass.tail_q",                        control, dog_tail]
  - ["*.u_hpass.tcnt_q",                        control, dog_tail]
  - ["*.u_hpass.h1_tail_q",                     control, dog_tail]
  - ["*.u_hpass.trow_q",                        control, dog_tail]
  - ["*.u_vpass.*ptr_q",                        control, dog_ring_pointers]
  - ["*.u_vpass.v1_*slot_q",                    control, dog_ring_pointers]
  - ["*.u_vpass.v1_zero_q",                     control, dog_ring_pointers]
  - ["*.u_hpass.h1_age_q",                      control, dog_ring_pointers]
  - ["*row_q",                                  control, dog_positions]
  - ["*col_q",                                  control, dog_positions]
  - ["*.m_row_o",                               control, dog_positions]
  - ["*.m_col_o",                               control, dog_positions]
  - ["*valid*",                                 control, dog_strobes]
  - ["*.v1_we_q",                               control, dog_strobes]
  - ["*.u_vpass.open_q",                        control, dog_strobes]
  - ["*.u_vpass.err_sof_o",                     control, dog_strobes]
  - ["*",                                       control, dog_control]
testlist: dv/testlist.yaml
testplan: dv/testplan.yaml
