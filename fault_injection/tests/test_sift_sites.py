"""The keypoint core's fault sites, enumerated from sift_core's netlist (REQ-FI-1).

Every structure the campaign names has sites, each rule of dut/sift/block.yaml
files real flops or RAMs (none dead, nothing left to the catch-all), and the
netlist's shapes the injector must address whole are sites as they are: the
ring slots, the engines' two-dimensional window slots, packed arrays declared
from 1, no ROM of a function table, and no variable partly in flops.  The
tests of the whole table run Yosys on sift_core (about 1.5 minutes cold on 2
cores) and are in the slow tier with the campaign's runs; the netlist shapes
are checked on hand-written RTLIL in every tier that runs sim tests.
"""

from __future__ import annotations

import fnmatch
import re
from collections import Counter

import pytest

from siftqual.fault_injection.sites import SiteTable, classify, parse_rtlil
from siftqual.ground.errors import SiftqualError

from .sift_fixtures import SIFT, SIFT_WORKLOAD, sift_table

#: Builds or simulates RTL (Yosys): the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

RULES = SIFT.block.fault_sites
#: Every structure of the campaign and its class(es) (fault_injection/README.md).
STRUCTURES = {
    "sift_window_rings": {"memory"},
    "sift_window_control": {"control"},
    "sift_dog_lines": {"memory"},
    "sift_detect_pipeline": {"descriptor"},
    "sift_detect_fifo": {"descriptor"},
    "sift_detect_control": {"control"},
    "sift_engine_windows": {"memory"},
    "sift_histograms": {"descriptor"},
    "sift_accumulators": {"descriptor"},
    "sift_dividers": {"descriptor"},
    "sift_engine_control": {"control"},
    "sift_engine_pipeline": {"descriptor"},
    "sift_admission_queue": {"memory", "descriptor", "control"},
    "sift_in_flight": {"descriptor"},
    "sift_reorder_store": {"memory", "descriptor"},
    "sift_reorder_control": {"control"},
    "sift_copier": {"control"},
    "sift_credit": {"control"},
    "sift_counters": {"control"},
    "sift_merger": {"descriptor", "control"},
    "sift_frame_state": {"control"},
}

RTLIL = r"""
module \sift_core
  attribute \src "sift_isqrt.sv:21.3"
  wire width 54 \g_oct[0].u_octave.g_eng[0].u_engine.u_isqrt.rem_q
  cell $dff $driver$g_oct[0].u_octave.g_eng[0].u_engine.u_isqrt.rem_q[1]
    parameter \WIDTH 27
    connect \Q \g_oct[0].u_octave.g_eng[0].u_engine.u_isqrt.rem_q [26:0]
  end
  cell $dff $driver$g_oct[0].u_octave.g_eng[0].u_engine.u_isqrt.rem_q[2]
    parameter \WIDTH 27
    connect \Q \g_oct[0].u_octave.g_eng[0].u_engine.u_isqrt.rem_q [53:27]
  end
  attribute \src "sift_detect.sv:325.3"
  wire width 6 \g_oct[1].u_octave.u_detect.s3_step_q
  attribute \src "sift_detect.sv:325.3"
  cell $dff $driver$g_oct[1].u_octave.u_detect.s3_step_q[1]
    parameter \WIDTH 2
    connect \Q \g_oct[1].u_octave.u_detect.s3_step_q [1:0]
  end
  cell $dff $driver$g_oct[1].u_octave.u_detect.s3_step_q[2]
    parameter \WIDTH 2
    connect \Q \g_oct[1].u_octave.u_detect.s3_step_q [3:2]
  end
  cell $dff $driver$g_oct[1].u_octave.u_detect.s3_step_q[3]
    parameter \WIDTH 2
    connect \Q \g_oct[1].u_octave.u_detect.s3_step_q [5:4]
  end
  attribute \src "sift_pkg.sv:100.3"
  cell $mem_v2 $auto$proc_rom.cc:155:do_switch$10
    parameter \MEMID "$auto$proc_rom.cc:155:do_switch$10"
    parameter \WIDTH 38
    parameter \SIZE 8192
    parameter \WR_PORTS 0
  end
  attribute \src "sift_reorder.sv:64.3"
  cell $mem_v2 \g_oct[2].u_octave.u_results.mem
    parameter \MEMID "\\g_oct[2].u_octave.u_results.mem"
    parameter \WIDTH 1824
    parameter \SIZE 512
    parameter \WR_PORTS 1
  end
end
"""


def test_parse_sift_shapes() -> None:
    """A pipeline's registers declared [1:2] are one site of 2 elements; a packed array
    declared [3:1] is 3 elements; a ROM is no site; the reorder store is a memory site
    (REQ-FI-1)."""
    sites = {s.path: s for s in parse_rtlil(RTLIL, "sift_core", RULES)}
    rem = sites["g_oct[0].u_octave.g_eng[0].u_engine.u_isqrt.rem_q"]
    assert (rem.width, rem.depth, rem.structure) == (27, 2, "sift_engine_pipeline")
    step = sites["g_oct[1].u_octave.u_detect.s3_step_q"]
    assert (step.width, step.depth, step.structure) == (2, 3, "sift_detect_pipeline")
    store = sites["g_oct[2].u_octave.u_results.mem"]
    assert (store.kind, store.width, store.depth) == ("mem", 1824, 512)
    assert (store.site_class, store.structure) == ("memory", "sift_reorder_store")
    assert not any(p.startswith("$") for p in sites)


def test_a_variable_partly_in_flops_is_refused() -> None:
    """An array whose element 0 is a wire (a pipeline's stage 0 assigned from its
    input) is not a site: a flip of it would be a fault no flop can have, counted
    masked (REQ-FI-1)."""
    one_flop = RTLIL.replace(
        """  cell $dff $driver$g_oct[0].u_octave.g_eng[0].u_engine.u_isqrt.rem_q[1]
    parameter \\WIDTH 27
    connect \\Q \\g_oct[0].u_octave.g_eng[0].u_engine.u_isqrt.rem_q [26:0]
  end
""",
        "",
    )
    with pytest.raises(SiftqualError, match="rem_q has 27 of 54 bits in flops"):
        parse_rtlil(one_flop, "sift_core", RULES)


@pytest.fixture(scope="module")
def table() -> SiteTable:
    return sift_table()


def _shape(path: str) -> str:
    return re.sub(r"\[\d+\]", "[*]", path)


@pytest.mark.slow  # Yosys on sift_core
def test_every_structure_has_sites(table: SiteTable) -> None:
    """Each structure the campaign names is filed with its class and has sites; nothing
    is left to the catch-all (REQ-FI-1)."""
    by = {}
    for s in table.sites:
        by.setdefault(s.structure, set()).add(s.site_class)
    assert by == STRUCTURES
    assert table.top == "sift_core" and all(s.protection == "none" for s in table.sites)
    assert table.parameters == SIFT.parameters("base", SIFT_WORKLOAD, {})


@pytest.mark.slow  # Yosys on sift_core
def test_every_rule_files_some_site(table: SiteTable) -> None:
    """No rule is dead: each rule but the catch-all is the first match of a site (REQ-FI-1)."""
    paths = [s.path for s in table.sites]
    for pattern, _, structure in RULES[:-1]:
        hits = [p for p in paths if fnmatch.fnmatchcase(p, pattern)]
        assert any(classify(p, RULES)[1] == structure for p in hits), pattern
    assert RULES[-1] == ("*", "control", "sift_control")


@pytest.mark.slow  # Yosys on sift_core
def test_rings_lines_store_engines(table: SiteTable) -> None:
    """The window rings (3 layers x NR slots per octave, a word per column), the
    detector's line RAMs (dog_ring slots), the reorder stores, the engines' window
    RAMs (a word a patch column), accumulator banks and histograms, at the
    build's shape (REQ-FI-1, REQ-KP-7)."""
    p = table.parameters
    nr, w = p["NR"], p["W"]
    rams = Counter((_shape(s.path), s.module, s.width) for s in table.sites if s.kind == "mem")
    ring = "g_oct[*].u_octave.g_win[*].u_win.u_ring.g_slot[*].mem"
    assert rams[(ring, "dog_ring", 12)] == 4 * 3 * nr
    for s in table.sites:
        if fnmatch.fnmatchcase(s.path, ring.replace("[*]", "[[]*[]]")):
            assert s.depth == w >> int(s.path[6]), s.path
    lines = [s for s in table.sites if ".u_lines.g_slot[" in s.path]
    assert lines and all(s.module == "dog_ring" and s.structure == "sift_dog_lines" for s in lines)
    store = [s for s in table.sites if s.path.endswith("u_results.mem")]
    assert len(store) == 4 and all(s.depth == 512 for s in store)  # sift_core's ResDepth
    engines = sum(p[f"NE{k}"] for k in range(4))
    win = [s for s in table.sites if s.path.endswith("u_engine.mem_q")]
    assert len(win) == engines and all((s.width, s.depth) == (nr * 12, 2 * 37) for s in win)
    # The descriptor's accumulators: four banks of two buffers of 34 bins each.
    acc = [s for s in table.sites if ".u_desc.g_bank[" in s.path and s.path.endswith(".h_q")]
    assert len(acc) == 4 * engines and all((s.width, s.depth) == (41, 68) for s in acc)
    hists = Counter(s.structure for s in table.sites if s.path.endswith(("u_ori.h_q", "hs_q")))
    assert hists == {"sift_histograms": 2 * engines}
    # The reorder stores are most of the state: four of 512 records of 1,824 bits.
    assert sum(s.bits for s in store) / table.total_bits > 0.6
