"""match_top through the plain Verilator C++ harness, every variant against the base.

Builds are small (LimitMax 64, P 1); base and hardened only, to keep the
quick suite quick (tmr and ecc are the same RTL with one of the two
parameters, linted in test_match_top.py and exercised per block).

REQ-HARD-8: the hardened builds (siftqual/variants.py) produce the same
Ethernet frames, the same status counters and the same stream cycle stamps
(every SOF accepted, every FRAME_END sent) as the base build and the model,
with output backpressure; REQ-HARD-7 / REQ-REG-1: the hardened registers
read as the model predicts (0) and HW_VARIANT names the build, and the
scrubber has swept in the ECC builds only.
"""

from __future__ import annotations

import numpy as np
import pytest

from siftqual.dut.match.dv import match_dv
from siftqual.dut.match.dv import match_harness as harness
from siftqual.ground import variants
from siftqual.uvm_env.model.config import PipelineConfig
from siftqual.uvm_env.model.match_core import MatchCore

LIMIT_MAX = 64
#: Every build variant (siftqual/variants.py): the flight candidates base and hardened,
#: and the tmr-only and ecc-only design-space points.
VARIANTS = ("base", "tmr", "ecc", "hardened")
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


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, harness.HarnessResult]:
    beats = _beats()
    out = {}
    for variant in VARIANTS:
        exe = harness.build(limit_max=LIMIT_MAX, ways=1, variant=variant)
        stim = harness.stimulus_for(beats, CFG, stall_percent=30, seed=5)
        out[variant] = harness.run(exe, stim, tmp_path_factory.mktemp(variant))
    return out


def test_variants_equal_model_and_base(runs: dict[str, harness.HarnessResult]) -> None:
    """REQ-HARD-8, REQ-MATCH-1..8, REQ-TX-1..9, REQ-STAT-1: bytes and counters equal the
    model for every variant; each variant's cycle stamps equal the base's."""
    core = MatchCore(CFG, feature_limit_max=LIMIT_MAX)
    expected = core.feed_all(_beats())
    base = runs["base"]
    assert core.counters["matches_out"] > 20 and core.counters["kp_over_limit"] > 0
    for name, r in runs.items():
        assert not r.timed_out, name
        assert r.packets == expected, f"{name}: packets differ from the model"
        assert r.counters() == core.counters, name
        assert r.hardened() == core.hardened, name
        assert r.sof_cycles == base.sof_cycles, f"{name}: SOF cycles differ"
        assert r.frame_end_cycles == base.frame_end_cycles, f"{name}: FRAME_END cycles differ"
        assert r.total_cycles == base.total_cycles, name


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
