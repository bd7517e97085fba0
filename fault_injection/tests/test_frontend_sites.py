"""The front end's fault sites, enumerated from frontend_top's netlist (REQ-FI-1)."""

from __future__ import annotations

import fnmatch
import json
import subprocess
import sys

import pytest

from siftqual.fault_injection.plugin import choice
from siftqual.fault_injection.sites import (
    CACHE,
    CLASSES,
    SiteTable,
    classify,
    field_layout,
    parse_rtlil,
)

from .conftest import FRONTEND, MATCH, FrontendBuilt, match_table

#: The front end's class rules (dut/frontend/block.yaml).
FRONTEND_CLASS_RULES = FRONTEND.block.fault_sites

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

RTLIL = r"""
module \frontend_top
  wire width 96 \meta_q
  attribute \src "gvsp_rx_block.sv:1.1"
  wire width 5 \u_rx.u_block.q
  attribute \src "gvsp_rx_block.sv:279.3"
  cell $aldff $driver$u_rx.u_block.q.st
    parameter \WIDTH 3
    connect \Q \u_rx.u_block.q [4:2]
  end
  attribute \src "gvsp_rx_block.sv:279.3"
  cell $aldff $driver$u_rx.u_block.q.open
    parameter \WIDTH 2
    connect \Q \u_rx.u_block.q [1:0]
  end
  cell $aldff $driver$meta_q[0]
    parameter \WIDTH 48
    connect \Q \meta_q [47:0]
  end
  cell $aldff $driver$meta_q[1]
    parameter \WIDTH 48
    connect \Q \meta_q [95:48]
  end
  attribute \src "gvsp_rx_ram.sv:24.3"
  cell $mem_v2 \u_rx.u_ram.mem
    parameter \MEMID "\\u_rx.u_ram.mem"
    parameter \WIDTH 8
    parameter \SIZE 32768
  end
end
"""


def test_parse_frontend_netlist() -> None:
    """The top's own flops, struct fields and RAMs, with the front end's rules (REQ-FI-1)."""
    sites = {s.path: s for s in parse_rtlil(RTLIL, "frontend_top", FRONTEND_CLASS_RULES)}
    meta = sites["meta_q"]
    assert (meta.module, meta.width, meta.depth, meta.structure) == (
        "frontend_top",
        48,
        2,
        "frontend_meta_queue",
    )
    assert sites["u_rx.u_block.q"].structure == "rx_block_state"
    ram = sites["u_rx.u_ram.mem"]
    assert (ram.kind, ram.site_class, ram.structure) == ("mem", "memory", "rx_frame_buffer")
    assert field_layout(RTLIL) == {"u_rx.u_block.q": {"st": (2, 3), "open": (0, 2)}}


def test_frontend_sites(frontend: FrontendBuilt) -> None:
    """Every flop and memory of frontend_top is a site; the four RAMs are memory, the
    rest classed and structured by the rules; bits add up (REQ-FI-1, REQ-FI-8)."""
    t = frontend.table
    assert t.top == "frontend_top" and t.parameters == {"W": 256, "H": 128, "NumBufs": 2}
    mems = {s.path: (s.width, s.depth) for s in t.sites if s.kind == "mem"}
    # The receiver's ring (two 16 KiB buffers) and packet queue, and the
    # demosaic's two line buffers, one word per column: two mosaic rows, and
    # an RGB row.
    assert mems == {
        "u_rx.u_ram.mem": (8, 32768),
        "u_rx.u_desc_q.mem": (74, 512),
        "u_bayer.u_raw.mem": (16, 256),
        "u_bayer.u_row.mem": (24, 256),
    }
    assert all(s.site_class == "memory" for s in t.sites if s.kind == "mem")
    assert all(s.protection == "none" for s in t.sites)
    assert t.total_bits == sum(s.width * s.depth for s in t.sites)
    by = {s.path: s for s in t.sites}
    # State machines and counters are control, pixels in flight descriptor.
    assert by["u_rx.u_block.q"].site_class == "control"
    assert (by["u_rx.u_cnt.cnt_q"].width, by["u_rx.u_cnt.cnt_q"].depth) == (32, 18)
    assert by["u_bayer.row_q"].structure == "bayer_position"
    assert by["u_bayer.win_m_q"].site_class == "descriptor"
    assert by["meta_q"].structure == "frontend_meta_queue"
    # The front end samples its configuration only into descriptor and state
    # fields: no configuration site (fault_injection/README.md).
    assert {s.site_class for s in t.sites} == set(CLASSES) - {"configuration"}
    structures = {s.structure for s in t.sites}
    assert {
        "rx_frame_buffer",
        "rx_parser",
        "rx_block_state",
        "rx_counters",
        "bayer_line_buffers",
        "bayer_pipeline",
        "frontend_meta_queue",
    } <= structures
    assert "top_control" not in structures  # every flop has a rule of its own
    vlt = t.vlt()
    assert 'public_flat_rd -module "gvsp_rx_ram" -var "mem"' in vlt
    assert 'public_flat_rd -module "bayer_line_ram" -var "raddr_i"' in vlt


def test_every_frontend_rule_files_some_site(frontend: FrontendBuilt) -> None:
    """No rule of the front end is dead (REQ-FI-1)."""
    paths = [s.path for s in frontend.table.sites]
    for pattern, _, _ in FRONTEND_CLASS_RULES:
        assert any(fnmatch.fnmatchcase(p, pattern) for p in paths), pattern
    assert classify("u_bayer.u_border.d_rgb_q", FRONTEND_CLASS_RULES) == (
        "descriptor",
        "bayer_pipeline",
    )
    assert classify("u_bayer.u_border.d_cnt_q", FRONTEND_CLASS_RULES) == (
        "control",
        "bayer_pipeline",
    )


def test_parts_select_their_sites(frontend: FrontendBuilt) -> None:
    """--block rx and --block bayer select the sites under u_rx. and u_bayer. (REQ-FI-1)."""
    t = frontend.table
    rx = t.select(None, None, choice("rx")[1])
    bayer = t.select(None, None, choice("bayer")[1])
    assert rx and all(s.path.startswith("u_rx.") for s in rx)
    assert bayer and all(s.path.startswith("u_bayer.") for s in bayer)
    top_own = {s.path for s in t.sites} - {s.path for s in rx + bayer}
    assert top_own == {"meta_q", "used_q"}
    assert choice("frontend") == (choice("rx")[0], "") and choice("rx")[0] is FRONTEND


def test_site_tables_name_their_block(frontend: FrontendBuilt) -> None:
    """A site table names its top and survives its JSON form (a Dask task's input); each
    block's tables are cached under its own name, its rules' hash beside (REQ-FI-1)."""
    for table, plug in ((match_table("base"), MATCH), (frontend.table, FRONTEND)):
        assert table.top == plug.block.top and json.loads(table.to_json())["top"] == table.top
        assert SiteTable.from_json(table.to_json()) == table
        assert any(d.name.startswith(f"{plug.block.name}-") for d in CACHE.iterdir())


def test_list_frontend_sites() -> None:
    """--list-sites --block rx prints the receiver's sites only (REQ-FI-1)."""
    r = subprocess.run(
        [sys.executable, "-m", "siftqual.cli", "campaign", "--block", "rx", "--list-sites"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert any(line.startswith("u_rx.u_ram.mem ") and "rx_frame_buffer" in line for line in lines)
    assert not any(line.startswith("u_bayer.") for line in lines)
    assert lines[-1].endswith("bits") and "sites" in lines[-1]
