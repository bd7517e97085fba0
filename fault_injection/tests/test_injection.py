"""The injection mechanism itself (REQ-FI-3)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from siftqual.fault_injection import simulator
from siftqual.fault_injection.blocks.match import classify
from siftqual.fault_injection.classify import hang_bound
from siftqual.fault_injection.simulator import FaultLine

from .conftest import MATCH, Built

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim


def test_read_only_sites_inject_as_writable_ones(base: Built, tmp_path: Path) -> None:
    """Flip + settle on read-only sites gives the outcomes of Verilator's own
    writable (public_flat_rw) variables, fault for fault (REQ-FI-3)."""
    rng = np.random.default_rng(11)
    sites = base.table.sites
    faults = []
    for i in range(40):
        k = int(rng.integers(len(sites)))  # every site equally likely: control flops too
        s = sites[k]
        faults.append(
            FaultLine(
                i,
                k,
                int(rng.integers(s.depth)),
                (int(rng.integers(s.width)),),
                int(rng.integers(base.golden.cycles)),
            )
        )
    writable = simulator.build(MATCH, base.table, frozenset(s.path for s in sites))
    assert not writable.unreachable
    gfile = tmp_path / "golden-rw.bin"
    g = simulator.run_golden(MATCH, writable, base.stimulus, gfile)
    assert (g.cycles, g.final_hash) == (base.golden.cycles, base.golden.final_hash)
    bound = hang_bound(base.golden.cycles)
    ref = {
        r.fault_id: classify(r, g.registers)
        for r in simulator.inject(MATCH, writable, base.stimulus, gfile, faults, tmp_path, bound)
    }
    by_site: dict[str, list[FaultLine]] = {}
    for f in faults:
        by_site.setdefault(sites[f.site].path, []).append(f)
    got = {}
    for path, fl in by_site.items():
        b = base.binaries[path]
        for r in simulator.inject(MATCH, b, base.stimulus, base.golden_file, fl, tmp_path, bound):
            got[r.fault_id] = classify(r, base.golden.registers)
    diff = [
        (sites[f.site].path, f, got[f.fault_id], ref[f.fault_id])
        for f in faults
        if got[f.fault_id] != ref[f.fault_id]
    ]
    assert not diff


def test_site_table_matches_the_model(base: Built) -> None:
    """Every enumerated site resolves in the Verilator model with the width
    and depth Yosys gave it (the harness refuses a mismatch) (REQ-FI-1)."""
    assert base.golden.cycles > 10_000
    # A hidden-storage site is served by a second, writable build.
    fast = simulator.build(MATCH, base.table)
    for path in fast.unreachable:
        assert base.binaries[path].exe != fast.exe
