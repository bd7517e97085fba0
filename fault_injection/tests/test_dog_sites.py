"""The pyramid's fault sites, enumerated from dog_pyramid's netlist (REQ-FI-1, REQ-FI-9)."""

from __future__ import annotations

import fnmatch
import re
import subprocess
import sys
from collections import Counter

import pytest

from siftqual.fault_injection.plugin import choice
from siftqual.fault_injection.sites import SiteTable, classify, enumerate_sites, parse_rtlil

from .dog_fixtures import DOG, DOG_WORKLOAD

#: The pyramid's class rules (dut/dog/block.yaml).
DOG_CLASS_RULES = DOG.block.fault_sites

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

RTLIL = r"""
module \dog_pyramid
  attribute \src "dog_hpass.sv:120.3"
  wire width 110 \g_oct[1].u_octave.g_layer[2].u_blur.u_hpass.sr_q
  attribute \src "dog_hpass.sv:120.3"
  cell $dff $driver$g_oct[1].u_octave.g_layer[2].u_blur.u_hpass.sr_q
    parameter \WIDTH 110
    connect \Q \g_oct[1].u_octave.g_layer[2].u_blur.u_hpass.sr_q
  end
  attribute \src "dog_vpass.sv:99.3"
  wire width 3 \u_init.u_vpass.ptr_q
  attribute \src "dog_vpass.sv:99.3"
  cell $adff $driver$u_init.u_vpass.ptr_q
    parameter \WIDTH 3
    connect \Q \u_init.u_vpass.ptr_q
  end
  attribute \src "dog_ring.sv:36.5"
  cell $mem_v2 \g_oct[3].u_octave.g_layer[5].u_blur.u_vpass.u_ring.g_slot[11].mem
    parameter \MEMID "\\g_oct[3].u_octave.g_layer[5].u_blur.u_vpass.u_ring.g_slot[11].mem"
    parameter \WIDTH 12
    parameter \SIZE 20
  end
end
"""


def test_parse_dog_netlist() -> None:
    """A ring slot RAM, a shift register and a ring pointer, with the pyramid's rules
    (REQ-FI-1)."""
    sites = {s.path: s for s in parse_rtlil(RTLIL, "dog_pyramid", DOG_CLASS_RULES)}
    ram = sites["g_oct[3].u_octave.g_layer[5].u_blur.u_vpass.u_ring.g_slot[11].mem"]
    assert (ram.kind, ram.module, ram.width, ram.depth) == ("mem", "dog_ring", 12, 20)
    assert (ram.site_class, ram.structure) == ("memory", "dog_line_buffers_o3")
    sr = sites["g_oct[1].u_octave.g_layer[2].u_blur.u_hpass.sr_q"]
    assert (sr.module, sr.site_class) == ("dog_hpass", "descriptor")
    assert sr.structure == "dog_shift_registers"
    assert sites["u_init.u_vpass.ptr_q"].structure == "dog_ring_pointers"


@pytest.fixture(scope="module")
def table() -> SiteTable:
    return enumerate_sites(DOG.block, DOG.parameters("base", DOG_WORKLOAD, {}))


def _shape(path: str) -> str:
    return re.sub(r"\[\d+\]", "[*]", path)


def test_every_ring_slot_is_a_site(table: SiteTable) -> None:
    """Every dog_ring slot RAM of every blur of every octave is a memory site, one word
    per column of its octave, 2R slots per blur (REQ-FI-1, REQ-DOG-4)."""
    w, h = DOG_WORKLOAD.width, DOG_WORKLOAD.height
    assert table.top == "dog_pyramid" and table.parameters == {"W": w, "H": h}
    rams = [s for s in table.sites if s.kind == "mem"]
    assert all(s.module == "dog_ring" and s.site_class == "memory" for s in rams)
    assert all(s.path.endswith(".mem") and ".u_ring.g_slot[" in s.path for s in rams)
    slots = Counter(s.path[: s.path.rindex(".g_slot[")] for s in rams)
    radii = {1: 2, 2: 3, 3: 4, 4: 5, 5: 6}  # K_1..K_5 (REQ-DOG-3)
    want = {"u_init.u_vpass.u_ring": 6}  # K_init, radius 3
    for k in range(4):
        for i, r in radii.items():
            want[f"g_oct[{k}].u_octave.g_layer[{i}].u_blur.u_vpass.u_ring"] = 2 * r
    assert dict(slots) == want and len(rams) == 166
    for s in rams:
        k = int(s.path[6]) if s.path.startswith("g_oct[") else 0
        assert s.depth == w >> k
        assert s.width == (8 if s.path.startswith("u_init.") else 12)  # grey in, U8.4 layers
    assert sum(s.bits for s in rams) == 6 * 8 * w + sum(40 * 12 * (w >> k) for k in range(4))


def test_shift_and_pipeline_registers(table: SiteTable) -> None:
    """The horizontal passes' shift registers, the pipelines, counters, tails and ring
    pointers of all 21 blurs are sites of their own class; nothing is left to the
    catch-all rule; bits add up (REQ-FI-1, REQ-FI-9)."""
    by = Counter((_shape(s.path), s.site_class, s.structure) for s in table.sites)
    blur = "g_oct[*].u_octave.g_layer[*].u_blur"
    for var, cls, structure in [
        ("u_hpass.sr_q", "descriptor", "dog_shift_registers"),
        ("u_hpass.csr_q", "descriptor", "dog_shift_registers"),
        ("u_vpass.v2_win_q", "descriptor", "dog_pipeline"),
        ("u_hpass.h2_win_q", "descriptor", "dog_pipeline"),
        ("u_vpass.u_mac.prod_q", "descriptor", "dog_mac"),
        ("u_vpass.row_q", "control", "dog_positions"),
        ("u_vpass.col_q", "control", "dog_positions"),
        ("u_hpass.h1_col_q", "control", "dog_positions"),
        ("u_vpass.tv_q", "control", "dog_tail"),
        ("u_hpass.tcnt_q", "control", "dog_tail"),
        ("u_vpass.ptr_q", "control", "dog_ring_pointers"),
        ("u_vpass.tptr_q", "control", "dog_ring_pointers"),
        ("u_hpass.h1_age_q", "control", "dog_ring_pointers"),
        ("u_vpass.open_q", "control", "dog_strobes"),
        ("u_vpass.u_ring.rdata_o", "memory", "dog_ring_read"),
    ]:
        assert by[(f"{blur}.{var}", cls, structure)] == 20, var  # 5 blurs x 4 octaves
        assert by[(f"u_init.{var}", cls, structure)] == 1, var
    assert by[("g_oct[*].u_octave.m_dog_o", "descriptor", "dog_layer_out")] == 4
    assert {s.site_class for s in table.sites} == {"memory", "descriptor", "control"}
    assert "dog_control" not in {s.structure for s in table.sites}
    assert all(s.protection == "none" for s in table.sites)
    assert table.total_bits == sum(s.width * s.depth for s in table.sites)
    per_class = Counter(s.site_class for s in table.sites)
    # At 160x96 the rings are 80 % of the state bits (the rest: the shift registers
    # and their tail copies, the kernels' pipelines).
    ram_bits = sum(s.bits for s in table.sites if s.kind == "mem")
    assert 0.78 < ram_bits / table.total_bits < 0.82
    assert per_class["memory"] == 166 + 21


def test_every_dog_rule_files_some_site(table: SiteTable) -> None:
    """No rule of the pyramid is dead (REQ-FI-1); the catch-all is last."""
    paths = [s.path for s in table.sites]
    for pattern, _, _ in DOG_CLASS_RULES:
        assert any(fnmatch.fnmatchcase(p, pattern) for p in paths), pattern
    assert DOG_CLASS_RULES[-1] == ("*", "control", "dog_control")
    assert classify("u_init.u_hpass.m_data_o", DOG_CLASS_RULES) == ("descriptor", "dog_pipeline")
    assert choice("dog") == (DOG, "") and DOG.block.top == "dog_pyramid"


def test_control_file_names_the_ring_ports(table: SiteTable) -> None:
    """The control file makes the RAMs and their ports public, the trace's inputs
    (REQ-FI-3, REQ-FI-5 (c))."""
    vlt = table.vlt()
    assert 'public_flat_rd -module "dog_ring" -var "mem"' in vlt
    assert 'public_flat_rd -module "dog_ring" -var "raddr_i"' in vlt
    assert 'public_flat_rd -module "dog_hpass" -var "sr_q"' in vlt


def test_list_dog_sites(table: SiteTable) -> None:
    """--block dog --list-sites prints every site with its class and structure, and the
    totals (REQ-FI-1)."""
    r = subprocess.run(
        [sys.executable, "-m", "siftqual.cli", "campaign", "--block", "dog", "--list-sites"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert any(
        line.startswith("u_init.u_vpass.u_ring.g_slot[0].mem ") and "dog_line_buffers_init" in line
        for line in lines
    )
    assert lines[-1] == f"{len(table.sites)} sites, {table.total_bits} bits"
    assert len(lines) == len(table.sites) + 2
