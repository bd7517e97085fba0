"""sift_atan2q: the angle of REQ-ORI-2 without trigonometry, exactly.

Against a Python atan2q (the SPEC's steps on integers; the thresholds T[n]
reach the simulator as JSON from ``siftqual/model/constants.py``): the zero
vector, the axes and diagonals of every octant (each octant boundary), for
every threshold operands whose t = (mn << 16) // mx is T[n] - 1 and T[n]
(found by search over the 13-bit range) in all eight octants, the largest
magnitudes and random vectors; a new vector every clock, theta AtanLat clocks
later.  At 6 bits (the engine's phi of its disc offsets) every operand pair.
Its lint is sift_engine's (test_sift_engine.py): alone, the package's other
tables would all be unused.
"""

from __future__ import annotations

import json
import os
import random
from pathlib import Path
from typing import Any

import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.sift.dv import gen_sift_pkg
from siftqual.ground import sources as manifest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "sift_atan2q"
SRCS = [p for p in manifest.sources("siftqual:sift:engine") if p.stem in ("sift_pkg", TOP)]
LATENCY = gen_sift_pkg.ATAN_LAT
TABLE_ENV = "SIFT_ATAN_T"
WIDTH_ENV = "SIFT_ATAN_W"
RANDOM = 3000


def atan2q(y: int, x: int, table: list[int]) -> int:
    """REQ-ORI-2 step by step."""
    if x == 0 and y == 0:
        return 0
    ax, ay = abs(x), abs(y)
    mx, mn = max(ax, ay), min(ax, ay)
    t = (mn << 16) // mx
    j = sum(t >= v for v in table)
    q = 64 - j if ay > ax else j
    quadrant = {(True, True): q, (False, True): 128 - q, (False, False): 128 + q}
    return quadrant.get((x >= 0, y >= 0), 256 - q) & 255


def _octants(mn: int, mx: int) -> list[tuple[int, int]]:
    """(y, x) of the magnitudes (mn, mx) in all eight octants."""
    out = []
    for a, b in ((mn, mx), (mx, mn)):
        for sy in (1, -1):
            for sx in (1, -1):
                out.append((sy * a, sx * b))
    return out


def vectors(table: list[int], w: int) -> list[tuple[int, int]]:
    """Operands of ``w`` signed bits: all of them when few, else the corners and random."""
    lim = (1 << (w - 1)) - 1
    if w <= 6:  # the engine's disc offsets (phi of REQ-DESC-2): every pair
        return [(y, x) for y in range(-lim - 1, lim + 1) for x in range(-lim - 1, lim + 1)]
    low = -(1 << (w - 1))
    out = [(0, 0), (low, 0), (0, low), (low, low)]
    for m in (1, 2, 7, 4080, lim):
        out += _octants(0, m) + _octants(m, m)
    rng = random.Random(3)
    for tn in table:
        for want in (tn - 1, tn):
            hits = 0
            for mx in rng.sample(range(1, lim + 1), lim):
                mn = -(-want * mx // 65536)  # smallest mn with (mn << 16) // mx >= want
                if mn <= mx and (mn << 16) // mx == want:
                    out += _octants(mn, mx)
                    hits += 1
                    if hits == 2:
                        break
            assert hits, f"no operands with t = {want}"
    out += [(rng.randint(-lim - 1, lim), rng.randint(-lim - 1, lim)) for _ in range(RANDOM)]
    out += [(rng.randint(-9, 9), rng.randint(-9, 9)) for _ in range(300)]
    return out


@watchdog.test()
async def angles(dut: Any) -> None:
    """REQ-ORI-2: theta_o = atan2q(y_i, x_i) of LATENCY clocks before, every clock."""
    table = json.loads(os.environ[TABLE_ENV])
    vecs = vectors(table, int(os.environ[WIDTH_ENV]))
    watchdog.expect(watchdog.bound(len(vecs) + LATENCY), f"{len(vecs)} vectors")
    clock.start_clock(dut)
    for t in range(len(vecs) + LATENCY):
        await FallingEdge(dut.clk_i)
        if t >= LATENCY:
            y, x = vecs[t - LATENCY]
            got, want = int(dut.theta_o.value), atan2q(y, x, table)
            assert got == want, f"atan2q({y}, {x}): {got}, expected {want}"
        y, x = vecs[t] if t < len(vecs) else (0, 0)
        dut.y_i.value = y
        dut.x_i.value = x


@pytest.mark.parametrize("w", [13, 6])
def test_sift_atan2q(w: int) -> None:
    """REQ-ORI-2: boundaries, every threshold step, zero and random vectors (13 bits, the
    gradient's); every operand pair (6 bits, the disc offsets' phi)."""
    from siftqual.model.constants import ATAN_T
    from siftqual.model.gradient import atan2q as model_atan2q

    table = [int(v) for v in ATAN_T]
    vecs = vectors(table, w)  # the Python reference is the model's on these vectors
    ys, xs = zip(*vecs, strict=True)
    assert list(model_atan2q(list(ys), list(xs))) == [atan2q(y, x, table) for y, x in vecs]
    env = {TABLE_ENV: json.dumps(table), WIDTH_ENV: str(w)}
    build.run(TOP, SRCS, "test_sift_atan2q", DV, parameters={"W": w}, extra_env=env, n_tests=1)
