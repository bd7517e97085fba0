# Regression testlist of siftqual (read by uvm_env/regress/runner.py).
#
# The blocks' entries are not here: each block's description (dut/<block>/block.yaml,
# key testlist) names a fragment of its own (dut/<block>/dv/testlist.yaml), whose
# tests are appended in block order.  A fragment holds `tests:` only; there an
# entry's test_dir defaults to the fragment's folder, its sources to the block's
# core and its toplevel to the block's top.  Each block's core is a source set
# named after the block.  This file keeps the defaults, the source sets of the
# libraries (eth, prim) and the libraries' own entries.
#
# sources: named source sets, each a core (vendor:library:name[:target]) whose
#   files siftqual.ground.sources lists; they are taken relative to the RTL
#   root (dut/ by default, `siftqual regress --rtl-root DIR` points them at
#   another copy).
# tests: one entry per cocotb test module and build shape.
#   name       unique, used by --test
#   module     cocotb test module: MODULE.py in test_dir, or a dotted package
#              module whose last part is the file in test_dir
#   test_dir   folder of the module, relative to the repository (dut/match/dv)
#   testcases  @cocotb.test functions of the module, one job each
#   toplevel   HDL top module
#   sources    a name under `sources:`
#   params     list of parameter sets; every set is one build
#   seeds      COCOTB_RANDOM_SEED values, one job each (--seeds N overrides)
#   profiles   smoke and/or nightly
#   timeout    seconds per job
#   internals  true: the build adds a Verilator control file opening the TMR
#              copies (prim_tmr_reg q*_q) and the RAM arrays (match_bank_ram
#              mem) to VPI for upset injection; a build of its own
#              (build/regress/<top>-<hash>-int), never shared with the
#              ports-only builds (default false)
#   variants   siftqual/variants.py names (base, tmr, ecc, hardened) the entry
#              runs on; with any other --variant it is not scheduled at all and
#              the run prints one "not scheduled on variant V" line for it (no
#              job, neither pass nor fail).  Default: every variant.
# Jobs = testcases x params x seeds; one build per (toplevel, sources, params,
# internals).
# A testcase may skip itself at run time (pytest.skip(reason), e.g. a check the
# variant does not have); its job is reported as skip with the reason, not a failure.

defaults:
  test_dir: dut/match/dv
  params: [{}]
  seeds: [1]
  profiles: [nightly]
  timeout: 600

sources:
  # Source sets are cores (their .core files list the files and dependencies);
  # each entry's toplevel picks its module.
  eth: siftqual:eth:udp_tx
  prim: siftqual:prim:all
  sift_core_tb: siftqual:sift:core_tb
  sift_detect_tb: siftqual:sift:detect_tb
  sift_engine: siftqual:sift:engine
  sift_div_tb: siftqual:sift:div_tb
  # the pipeline top with its observation ports (the pyuvm environment's top)
  top_dv: siftqual:top:dv

tests:

  # The SECDED encoder and decoder of both lane codes (bank (80,72), FIFO (72,64)):
  # every single-bit error of sampled codewords, and double errors.
  - name: secded_enc
    module: test_prim_secded
    test_dir: dut/prim/dv
    toplevel: prim_secded_enc
    sources: prim
    testcases: [matches_model]
    params: [{K: 72, R: 8}, {K: 64, R: 8}]

  - name: secded_dec
    module: test_prim_secded
    test_dir: dut/prim/dv
    toplevel: prim_secded_dec
    sources: prim
    testcases: [matches_model]
    params: [{K: 72, R: 8}, {K: 64, R: 8}]

  - name: eth_udp_tx
    module: test_eth_udp_tx
    test_dir: dut/eth/dv
    toplevel: eth_udp_tx
    sources: eth
    testcases: [frames_full_rate, frames_random_stalls, payload_tlast_mismatch, reset_mid_frame]
    seeds: [1, 2]
