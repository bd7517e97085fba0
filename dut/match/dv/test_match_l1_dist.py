"""match_l1_dist: the descriptor distance (REQ-MATCH-4) against matcher.search."""

from __future__ import annotations

import random
from collections import deque
from pathlib import Path

import numpy as np
import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.match.dv import match_dv
from siftqual.model.constants import DESC_BITS, DESC_LEN
from siftqual.model.matcher import search

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "match_l1_dist"
SRCS = match_dv.sources()
PARAMS = [{"StageLevels": 3, "SideW": 12}]
DMAX = (1 << DESC_BITS) - 1


def desc_int(d: np.ndarray) -> int:
    """136 values as the packed word of REQ-REC-1 (value j at bits 13j+12:13j)."""
    v = 0
    for j, q in enumerate(d.tolist()):
        v |= int(q) << (DESC_BITS * j)
    return v


def pairs(rng: np.random.Generator, n: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Random, extreme and near-equal descriptor pairs."""
    out = [
        (np.zeros(DESC_LEN, np.int64), np.zeros(DESC_LEN, np.int64)),
        (np.zeros(DESC_LEN, np.int64), np.full(DESC_LEN, DMAX, np.int64)),  # 136 * 8191
        (np.full(DESC_LEN, DMAX, np.int64), np.zeros(DESC_LEN, np.int64)),
    ]
    for k in range(n):
        a = rng.integers(0, DMAX + 1, DESC_LEN)
        if k % 3 == 0:  # model-like: small values, mostly zero
            a = np.where(rng.random(DESC_LEN) < 0.6, 0, rng.integers(0, 2048, DESC_LEN))
        b = a.copy()
        if k % 4 == 1:
            b[rng.integers(0, DESC_LEN)] ^= 1 << int(rng.integers(0, DESC_BITS))
        else:
            b = rng.integers(0, DMAX + 1, DESC_LEN)
        out.append((a, b))
    return out


@watchdog.test()
async def distances(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-4: every distance equals matcher.search's d1 for a one-slot bank; the
    sideband and valid keep order through the pipeline; latency ceil(9 / StageLevels)."""
    p = build.params()
    latency = -(-9 // p["StageLevels"])
    rng = np.random.default_rng(3)
    prng = random.Random(3)
    await clock.start(dut, clock.PULSE_NOW, ("valid_i", "a_i", "b_i", "side_i"))
    todo = pairs(rng, 200)
    # 80 % of the cycles issue a pair; the last comes out ``latency`` cycles later.
    watchdog.expect(watchdog.bound(len(todo) / 0.8 + latency), f"{len(todo)} pairs")
    expect: deque[tuple[int, int, int]] = deque()  # (distance, tag, cycle issued)
    cyc = 0
    k = 0
    checked = 0
    while k < len(todo) or expect:
        await FallingEdge(dut.clk_i)
        if int(dut.valid_o.value):
            d, tag, c0 = expect.popleft()
            assert int(dut.dist_o.value) == d, (
                f"pair {tag}: distance {int(dut.dist_o.value)} != {d}"
            )
            assert int(dut.side_o.value) == tag
            assert cyc - c0 == latency, f"latency {cyc - c0}, documented {latency}"
            checked += 1
        go = k < len(todo) and prng.random() < 0.8
        dut.valid_i.value = int(go)
        if go:
            a, b = todo[k]
            d1, _, _ = search(a[None, :], b[None, :])
            assert int(d1[0]) == int(np.abs(a - b).sum())
            dut.a_i.value = desc_int(a)
            dut.b_i.value = desc_int(b)
            dut.side_i.value = k % 4096
            expect.append((int(d1[0]), k % 4096, cyc))
            k += 1
        cyc += 1
        assert cyc < 10 * len(todo), "pipeline lost a valid"
    assert checked == len(todo)


def test_match_l1_dist() -> None:
    """REQ-MATCH-4 at the depth the engine uses (every depth is elaborated by test_lint)."""
    for p in PARAMS:
        build.run(TOP, SRCS, "test_match_l1_dist", DV, p)


def test_lint() -> None:
    """Verilator -Wall clean (REQ-MATCH-4), every StageLevels from 1 to 9, and with
    Tmr = 1 (REQ-HARD-1)."""
    for s in range(1, 10):
        build.lint(TOP, SRCS, {"StageLevels": s, "SideW": 3})
    build.lint(TOP, SRCS, {"StageLevels": 3, "SideW": 23, "Tmr": 1})
