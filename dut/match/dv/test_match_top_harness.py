"""match_top through the plain Verilator C++ harness, every variant against the base.

Builds are small (LimitMax 64, P 1).  ``make test`` builds the two flight
candidates, base and hardened; the tmr-only and ecc-only design points (the
same RTL with one of the two parameters) are the nightly set's.

REQ-HARD-8: the hardened builds (siftqual/variants.py) produce the same
Ethernet frames, the same status counters and the same stream cycle stamps
(every SOF accepted, every FRAME_END sent) as the base build and the model,
with output backpressure; REQ-HARD-7 / REQ-REG-1: the hardened registers
read as the model predicts (0) and HW_VARIANT names the build, and the
scrubber has swept in the ECC builds only.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from siftqual.dut.match.dv import match_dv
from siftqual.dut.match.dv import match_harness as harness
from siftqual.ground import variants
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import MatchCore

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

LIMIT_MAX = 64
#: The flight candidates (siftqual/variants.py), built by every run of the suite.
VARIANTS = ("base", "hardened")
#: The tmr-only and ecc-only design-space points: the nightly set.
DESIGN_POINTS = ("tmr", "ecc")
CFG = PipelineConfig(width=320, height=240).replace(
    feature_limit=40, suppress_radius=2, ratio_enable=True
)


def _beats() -> list:
    """Seven frames of random descriptors, each mostly noisy copies of the previous."""
    rng = np.random.default_rng(21)
    frames, prev = [], None
    for n in (30, 45, 0, 38, 50, 12, 41):
        d = match_dv.rand_desc(rng, n)
        if prev is not None and len(prev) and n:
            src = prev[rng.integers(0, len(prev), n)]
            d = np.where((rng.random(n) < 0.7)[:, None], match_dv.near_desc(rng, src, 30), d)
        x, y = rng.integers(0, 320, n), rng.integers(0, 240, n)
        frames.append(match_dv.records(d, x, y, rng))
        prev = d
    return match_dv.kp_beats(frames)


def _run(variant: str, work: Path) -> harness.HarnessResult:
    exe = harness.build(limit_max=LIMIT_MAX, ways=1, variant=variant)
    work.mkdir(parents=True, exist_ok=True)
    stim = harness.stimulus_for(_beats(), CFG, stall_percent=30, seed=5)
    return harness.run(exe, stim, work)


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, harness.HarnessResult]:
    if "runs" not in _ONCE:
        _ONCE["runs"] = {v: _run(v, tmp_path_factory.mktemp(v)) for v in VARIANTS}
    return _ONCE["runs"]


# Cached per process: an xdist worker tears module and session fixtures down
# whenever its queue runs dry (nextitem None) and sets them up again for its
# next batch; the cache keeps the expensive run to one per worker.
_ONCE: dict[str, dict[str, harness.HarnessResult]] = {}


def _equal_model_and_base(
    runs: dict[str, harness.HarnessResult], base: harness.HarnessResult
) -> None:
    core = MatchCore(CFG, feature_limit_max=LIMIT_MAX)
    expected = core.feed_all(_beats())
    assert core.counters["matches_out"] > 20 and core.counters["kp_over_limit"] > 0
    for name, r in runs.items():
        assert not r.timed_out, name
        assert r.packets == expected, f"{name}: packets differ from the model"
        assert r.counters() == core.counters, name
        assert r.hardened() == core.hardened, name
        assert r.sof_cycles == base.sof_cycles, f"{name}: SOF cycles differ"
        assert r.frame_end_cycles == base.frame_end_cycles, f"{name}: FRAME_END cycles differ"
        assert r.total_cycles == base.total_cycles, name


def test_variants_equal_model_and_base(runs: dict[str, harness.HarnessResult]) -> None:
    """REQ-HARD-8, REQ-MATCH-1..8, REQ-TX-1..9, REQ-STAT-1: bytes and counters equal the
    model for every variant; each variant's cycle stamps equal the base's."""
    _equal_model_and_base(runs, runs["base"])


@pytest.mark.slow  # two more C++ harness builds
def test_design_points_equal_model_and_base(
    runs: dict[str, harness.HarnessResult], tmp_path: Path
) -> None:
    """REQ-HARD-8: the tmr-only and ecc-only builds, likewise."""
    more = {v: _run(v, tmp_path / v) for v in DESIGN_POINTS}
    _equal_model_and_base(more, runs["base"])


def test_variant_registers(runs: dict[str, harness.HarnessResult]) -> None:
    """REQ-HARD-7, REQ-REG-1: HW_VARIANT per build, STATUS bit 3 clear, SCRUB_PASSES 0 in
    a build without ECC and counting in one with it (timing-dependent: only > 0)."""
    reg = harness.REG
    for name, r in runs.items():
        assert set(r.registers) >= set(reg.values()), f"{name}: register dump incomplete"
        assert r.registers[reg["HW_VARIANT"]] == harness.hw_variant(name)
        assert r.registers[reg["STATUS"]] & 0x8 == 0
    for name, r in runs.items():
        scrubbing = variants.parameters(name).get("Ecc", 0)
        assert (r.registers[reg["SCRUB_PASSES"]] > 0) == bool(scrubbing), name
