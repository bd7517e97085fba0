# The block description (siftqual/ground/blocks.py): every layer reads it.
name: match
title: the matching core (match_top)
core: siftqual:match:top
model: siftqual.model.match_core
requirements: [KPS, MATCH, TX, STAT, REG, HARD]
# The tools' build: LimitMax 512 holds the paper's 490 features of a frame.
parameters: {LimitMax: 512, P: 1}
variants: [base, tmr, ecc, hardened]
scoreboard: [matches, tx_packets, registers]
synthesis:
  # The paper's Table 3, by key: its matching module, on the Kintex-7 410T only.
  paper:
    matching_kintex7_410t:
      {label: T3 match, lut_percent: 5.0, ff: 2781, bram18_percent: 36.0, features: 490,
       note: "Kintex-7 410T, 490 features; the paper has no matching figures for NG-Ultra"}
plugins:
  campaign: siftqual.fault_injection.blocks.match
  bench: siftqual.bench.match
  sim: siftqual.sim
# Ordered rules over the site path: [pattern, class, structure]; the first match
# wins, the last one files any other flop as control (REQ-FI-1).
fault_sites:
  - ["*.g_ecc.u_*_reg.*",             control, ecc_control]
  - ["g_way[[]*[]].u_ram.*",          memory, ring_buffer]
  - ["u_fifo.u_ram.*",                descriptor, match_fifo]
  - ["u_fifo.*",                      control, match_fifo_control]
  - ["u_filter.data_q*",              descriptor, descriptor_in_flight]
  - ["u_filter.score_q*",             descriptor, descriptor_in_flight]
  - ["u_filter.u_budget.u_side.*",    memory, budget_ram]
  - ["u_filter.u_budget.*",           control, feature_budget]
  - ["u_filter.u_hist_reg.*",         control, suppression_history]
  - ["u_engine.u_desc_reg.*",         descriptor, match_result]
  - ["u_engine.row_best_q*",          descriptor, match_result]
  - ["u_engine.g_way*",               descriptor, distance_pipeline]
  - ["u_tx.front_q*",                 descriptor, tx_buffer]
  - ["u_tx.back_q*",                  descriptor, tx_buffer]
  - ["u_regs.u_cfg_reg.*",            configuration, config_registers]
  - ["u_tx.u_cfg_reg.*",              configuration, tx_config]
  - ["u_tx.u_eth_udp_tx.u_cfg_reg.*", configuration, tx_config]
  - ["u_regs.*",                      control, status_registers]
  - ["u_filter.*",                    control, kp_filter]
  - ["u_engine.*",                    control, search_engine]
  - ["u_tx.u_eth_udp_tx.*",           control, udp_framer]
  - ["u_tx.*",                        control, tx_control]
  - ["*",                             control, top_control]
testlist: dv/testlist.yaml
testplan: dv/testplan.yaml
