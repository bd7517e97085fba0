"""Cycles per frame of the RTL matching core, measured in simulation.

Each workload is two frames of N keypoints at distinct positions (nothing
suppressed, nothing over the limit) whose descriptors are one random set plus
per-frame noise: the second frame is matched against the first and every
keypoint finds its match, the most output a frame can have.  Its cycles are
the steady state of a stream at N features per frame.  The core runs in the plain Verilator C++
harness with no output backpressure; frames/s assume the 125 MHz clock.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from siftqual.bench.section import Section
from siftqual.dut.match.dv import match_harness as harness
from siftqual.ground.paths import REPO_ROOT
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Beat, MatchCore
from siftqual.model.record import pack
from siftqual.model.tx_fields import first_difference

CLOCK_HZ = 125e6
#: match_top's default P (dut/match/README.md).
DEFAULT_WAYS = 1
FEATURES = (490, 1000, 4096)
#: Targets of the matching-core issue: the camera's rate at 490, and 5 at 4096.
TARGET_FPS = {490: 24.0, 4096: 5.0}


def workload(n: int, frames: int = 2, seed: int = 0) -> list[Beat]:
    """``frames`` frames of ``n`` keypoints, positions on a grid 4 px apart."""
    rng = np.random.default_rng(seed)
    beats: list[Beat] = []
    cols = 512
    base = rng.integers(0, 600, (n, 136))
    for f in range(frames):
        desc = base + rng.integers(0, 20, (n, 136))
        idx = np.arange(n)
        x, y = (idx % cols) * 4, (idx // cols) * 4
        z = np.zeros(n, np.int64)
        recs = pack(desc, x, y, z, z, z, z)
        beats.append(Beat.sof(f, f + 1, 0))
        beats.extend(Beat.kp(bytes(r)) for r in recs)
        beats.append(Beat.eof())
    return beats


@dataclass
class CycleFigure:
    """One workload's measurement."""

    features: int
    ways: int
    cycles: int  #: SOF accepted to FRAME_END's last byte, second frame
    fps: float  #: at 125 MHz
    target_fps: float | None
    bit_exact: bool
    sim_seconds: float
    sim_cycles_per_second: float


def measure(features: tuple[int, ...] = FEATURES, ways: int = DEFAULT_WAYS) -> list[CycleFigure]:
    """Cycles per frame at each feature count, on one build (LimitMax 4096)."""
    exe = harness.build(limit_max=4096, ways=ways)
    out: list[CycleFigure] = []
    for n in features:
        cfg = PipelineConfig(width=2048, height=1088, feature_limit=n)
        beats = workload(n)
        t0 = time.perf_counter()
        work = REPO_ROOT / "build" / "bench" / f"rtl-{n}-P{ways}"
        res = harness.run(exe, harness.stimulus_for(beats, cfg), Path(work))
        secs = time.perf_counter() - t0
        expected = MatchCore(cfg).feed_all(beats)
        cycles = res.frame_end_cycles[1] - res.sof_cycles[1]
        out.append(
            CycleFigure(
                n,
                ways,
                cycles,
                CLOCK_HZ / cycles,
                TARGET_FPS.get(n),
                first_difference(expected, res.packets) is None,
                secs,
                res.total_cycles / secs,
            )
        )
    return out


def format_table(figs: list[CycleFigure]) -> str:
    """The figures with PASS/FAIL against the targets (printed, not asserted)."""
    lines = [
        f"{'features':>8s} {'P':>3s} {'cycles/frame':>13s} {'frames/s @125MHz':>17s} "
        f"{'target':>7s} {'':5s} {'bit-exact':>9s} {'sim kcycles/s':>14s}",
        "-" * 86,
    ]
    for f in figs:
        verdict = "" if f.target_fps is None else ("PASS" if f.fps >= f.target_fps else "FAIL")
        tgt = f"{f.target_fps:.0f}" if f.target_fps else "-"
        lines.append(
            f"{f.features:>8d} {f.ways:>3d} {f.cycles:>13d} {f.fps:>17.1f} {tgt:>7s} {verdict:5s} "
            f"{'yes' if f.bit_exact else 'NO':>9s} {f.sim_cycles_per_second / 1e3:>14.0f}"
        )
    return "\n".join(lines)


def to_dict(figs: list[CycleFigure]) -> list[dict]:
    return [asdict(f) for f in figs]


#: Printed above the section's table (siftqual/bench/section.py).
TITLE = "RTL matching core (match_top, Verilator C++ harness, no backpressure):"
#: Sections this one reads: none.
AFTER: tuple[str, ...] = ()


def section(full: bool, earlier: Mapping[str, Section]) -> Section:
    """The matching core's cycles at the paper's feature counts (four ways beside one
    in the full bench: the speed/area trade-off)."""
    figs = measure(FEATURES if full else (490, 1000), ways=DEFAULT_WAYS)
    if full:
        figs += measure(FEATURES, ways=4)
    return Section(figs, format_table(figs), to_dict(figs))
