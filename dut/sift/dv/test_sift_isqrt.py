"""sift_isqrt: floor(sqrt(n)) exactly at one operand a clock (REQ-ORI-1).

Over the full 26-bit input range (gx^2 + gy^2 <= 2 * 4095^2 < 2^26): every
square k^2, k^2 - 1 and k^2 + 2k (the last value with root k) for the roots
near 0, near every power of two and near the top, the range's ends, and
random operands; a new operand every clock, the root IsqrtLat clocks later.
"""

from __future__ import annotations

import math
import random
from pathlib import Path
from typing import Any

import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.ground import sources as manifest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "sift_isqrt"
SRCS = [p for p in manifest.sources("siftqual:sift:engine") if p.stem == "sift_isqrt"]
IN_W = 26
LATENCY = IN_W // 2
RANDOM = 6000


def operands() -> list[int]:
    """Corners around squares, then random values over the whole range."""
    top = (1 << IN_W) - 1
    roots = set(range(0, 70))
    for b in range(IN_W // 2 + 1):
        roots |= {(1 << b) + d for d in range(-2, 3)}
    roots |= set(range(math.isqrt(top) - 3, math.isqrt(top) + 1))
    out = [0, 1, 2, 3, top, top - 1]
    for k in sorted(r for r in roots if r >= 0):
        out += [v for v in (k * k - 1, k * k, k * k + 2 * k) if 0 <= v <= top]
    rng = random.Random(7)
    out += [rng.getrandbits(IN_W) >> rng.choice((0, 0, 4, 12)) for _ in range(RANDOM)]
    return out


@watchdog.test(cycles=watchdog.bound(len(operands()) + LATENCY))
async def roots(dut: Any) -> None:
    """REQ-ORI-1: root_o = isqrt(n_i) of LATENCY clocks before, every clock."""
    ops = operands()
    clock.start_clock(dut)
    for t in range(len(ops) + LATENCY):
        await FallingEdge(dut.clk_i)
        if t >= LATENCY:
            n = ops[t - LATENCY]
            got = int(dut.root_o.value)
            assert got == math.isqrt(n), f"isqrt({n}): {got}, expected {math.isqrt(n)}"
        dut.n_i.value = ops[t] if t < len(ops) else 0


def test_sift_isqrt() -> None:
    """REQ-ORI-1: corners and random operands over the full input range."""
    build.run(TOP, SRCS, "test_sift_isqrt", DV, parameters={"InW": IN_W}, n_tests=1)


def test_lint() -> None:
    """Verilator -Wall clean at the engine's width and a small one."""
    for w in (IN_W, 8):
        build.lint(TOP, SRCS, {"InW": w})
