#!/bin/sh
# OBJCACHE of every Verilator build (see compiler_cache_env in toolchain.py):
# verilated.mk puts "$(OBJCACHE)" in front of each C++ compile.
#
# The runtime objects (verilated.cpp, the VPI, coverage and thread libraries,
# cocotb's main) are the same in every build of one flag set: they go through
# sccache.  A model's own objects read its precompiled header ("-include
# Vtop__pch.h.fast"), which sccache cannot hash (it preprocesses the source,
# and the preprocessor cannot read a .gch); they and the header itself are
# compiled directly, so that the header is made once per build and read by
# every model object instead of each parsing verilated.h again.
for arg in "$@"; do
  case "$arg" in
    *__pch.h*) exec "$@" ;;
  esac
done
exec "$SIFTQUAL_SCCACHE" "$@"
