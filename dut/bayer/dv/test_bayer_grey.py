"""bayer_grey: Y = (9798 R + 19235 G + 3735 B + 16384) >> 15 (REQ-GREY-1).

One RGB a clock into the two-stage pipeline, Y compared with the model's
``rgb_to_grey`` two clocks later: every grey level (R = G = B), every channel
alone, the extremes, random pixels, and pixels on the rounding edge (the
weighted sum plus 16384 is a multiple of 2^15, or one under), where a wrong
rounding constant or coefficient shows first.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.ground import sources as manifest
from siftqual.model.demosaic import GREY_B, GREY_G, GREY_R, GREY_SHIFT, rgb_to_grey

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "bayer_grey"
SRCS = manifest.sources("siftqual:bayer:demosaic")
LATENCY = 2
N_RANDOM = 20_000
N_EDGE = 6_000


def _vectors() -> np.ndarray:
    """(n, 3) uint8 RGB vectors."""
    rng = np.random.default_rng(23)
    v = np.arange(256)
    z = np.zeros(256, np.int64)
    parts = [np.stack([v, v, v], 1), np.stack([v, z, z], 1), np.stack([z, v, z], 1)]
    parts += [np.stack([z, z, v], 1), rng.integers(0, 256, (N_RANDOM, 3))]
    # The rounding edge over all 2^24 inputs, sampled.
    r, g, b = (a.ravel() for a in np.meshgrid(v, v, v, indexing="ij"))
    s = (GREY_R * r + GREY_G * g + GREY_B * b + (1 << (GREY_SHIFT - 1))) & ((1 << GREY_SHIFT) - 1)
    edge = np.flatnonzero((s == 0) | (s == (1 << GREY_SHIFT) - 1))
    pick = rng.choice(edge, min(N_EDGE, len(edge)), replace=False)
    parts.append(np.stack([r[pick], g[pick], b[pick]], 1))
    return np.concatenate(parts).astype(np.uint8)


@watchdog.test()
async def grey_matches_the_model(dut) -> None:  # noqa: ANN001
    """REQ-GREY-1: Y of every vector equals the model's, LATENCY clocks after its RGB."""
    vec = _vectors()
    exp = rgb_to_grey(vec[None])[0].tolist()
    watchdog.expect(watchdog.bound(len(vec) + LATENCY), f"{len(vec)} pixels")
    clock.start_clock(dut)
    packed = [(int(r) << 16) | (int(g) << 8) | int(b) for r, g, b in vec]
    for i in range(len(vec) + LATENCY):
        await FallingEdge(dut.clk_i)
        if i >= LATENCY:
            got, k = int(dut.y_o.value), i - LATENCY
            assert got == exp[k], f"RGB {vec[k].tolist()}: Y {got}, model {exp[k]}"
        dut.rgb_i.value = packed[i] if i < len(vec) else 0


def test_bayer_grey() -> None:
    """REQ-GREY-1: the grey conversion, rounding edge included."""
    build.run(TOP, SRCS, "test_bayer_grey", DV, n_tests=1)


def test_lint() -> None:
    """Verilator -Wall clean."""
    build.lint(TOP, SRCS)
