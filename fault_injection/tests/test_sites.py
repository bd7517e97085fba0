"""Fault sites enumerated from the design (REQ-FI-1)."""

from __future__ import annotations

import fnmatch

import pytest

from siftqual.fault_injection.blocks.match import is_correction_counter
from siftqual.fault_injection.sites import CLASSES, classify, parse_rtlil

from .conftest import LIMIT_MAX, MATCH, Built

#: The matching core's class rules (dut/match/block.yaml).
RULES = MATCH.block.fault_sites

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

RTLIL = r"""
module \match_top
  attribute \src "match_top.sv:1.1"
  wire width 6 \u_f.hist_q
  attribute \src "match_top.sv:2.1"
  wire width 4 \u_f.cfg_q
  attribute \src "match_top.sv:3.1"
  wire width 4 \cfg
  attribute \src "match_kp_filter.sv:10.1"
  cell $aldff $driver$u_f.hist_q[0]
    parameter \WIDTH 3
    connect \Q \u_f.hist_q [5:3]
  end
  attribute \src "match_kp_filter.sv:10.1"
  cell $aldff $driver$u_f.hist_q[1]
    parameter \WIDTH 3
    connect \Q \u_f.hist_q [2:0]
  end
  attribute \src "match_regs.sv:5.1"
  cell $dff $driver$u_f.cfg_q.a
    parameter \WIDTH 4
    connect \Q \u_f.cfg_q
  end
  cell $buf $1
    parameter \WIDTH 4
    connect \A \u_f.cfg_q
    connect \Y \cfg
  end
  attribute \src "match_bank_ram.sv:24.21"
  cell $mem_v2 \g_way[0].u_ram.mem
    parameter \MEMID "\\g_way[0].u_ram.mem"
    parameter \WIDTH 1800
    parameter \SIZE 128
  end
end
"""


def test_parse_arrays_fields_aliases_memories() -> None:
    """Unpacked arrays of flops, struct fields, port aliases and memories (REQ-FI-1)."""
    sites = {s.path: s for s in parse_rtlil(RTLIL, "match_top", RULES)}
    assert sites["u_f.hist_q"].depth == 2 and sites["u_f.hist_q"].width == 3
    assert sites["u_f.hist_q"].module == "match_kp_filter"
    assert sites["u_f.cfg_q"].aliases == (("cfg", "match_top"),)
    mem = sites["g_way[0].u_ram.mem"]
    assert (mem.kind, mem.width, mem.depth, mem.site_class) == ("mem", 1800, 128, "memory")


def test_base_sites(base: Built) -> None:
    """Both banks of the ring buffer, every class present, bits add up (REQ-FI-1)."""
    t = base.table
    ram = [s for s in t.sites if s.structure == "ring_buffer" and s.kind == "mem"]
    assert [(s.width, s.depth) for s in ram] == [(1800, 2 * LIMIT_MAX)]
    assert {s.site_class for s in t.sites} == set(CLASSES)
    assert t.total_bits == sum(s.width * s.depth for s in t.sites)
    assert all(s.protection == "none" for s in t.sites)
    assert 'public_flat_rd -module "match_bank_ram" -var "mem"' in t.vlt()


def test_hardened_sites(hardened: Built) -> None:
    """ECC codewords in the RAMs and three copies of every TMR register.

    REQ-FI-1, REQ-HARD-1, REQ-HARD-3.
    """
    t = hardened.table
    ram = [s for s in t.sites if s.structure == "ring_buffer" and s.kind == "mem"]
    assert [(s.width, s.protection) for s in ram] == [(2000, "ecc")]
    tmr = [s.path for s in t.sites if s.protection == "tmr"]
    regs = {p.rsplit(".g_tmr.", 1)[0] for p in tmr}
    # One register per fault-site class of each module (match_regs: configuration,
    # control, correction counters, read data): 18 at LimitMax 64, P 1.
    assert len(tmr) == 3 * len(regs) >= 3 * 18
    assert any(is_correction_counter(s) for s in t.sites)


def test_every_rule_files_some_site(base: Built, hardened: Built) -> None:
    """No class rule is dead: each matches a site of one variant (REQ-FI-1)."""
    paths = [s.path for s in base.table.sites + hardened.table.sites]
    for pattern, _, _ in RULES:
        assert any(fnmatch.fnmatchcase(p, pattern) for p in paths), pattern
    assert classify("u_regs.u_cfg_reg.g_tmr.q0_q", RULES) == ("configuration", "config_registers")
    # The transmitter's and the framer's header fields are one class, the rest
    # of either block another.
    assert classify("u_tx.u_cfg_reg.g_tmr.q0_q", RULES) == ("configuration", "tx_config")
    assert classify("u_tx.u_eth_udp_tx.u_cfg_reg.g_plain.q_q", RULES) == (
        "configuration",
        "tx_config",
    )
    assert classify("u_tx.u_eth_udp_tx.u_ctrl_reg.g_plain.q_q", RULES) == ("control", "udp_framer")
    assert classify("u_engine.u_desc_reg.g_tmr.q2_q", RULES) == ("descriptor", "match_result")
    assert classify("u_engine.u_ctrl_reg.g_tmr.q2_q", RULES) == ("control", "search_engine")
