"""gvsp_rx_cnt: the REQ-RX-15 counters count one per increment and saturate.

Built 4 bits wide, so that the saturation (2^32 - 1 in the receiver) is
reached within a short test; the receiver instantiates the same module 32
bits wide.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.ground import sources as manifest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "gvsp_rx_cnt"
#: The counter file alone: it imports nothing.
SRCS = [p for p in manifest.sources("siftqual:rx:gvsp") if p.name == "gvsp_rx_cnt.sv"]
WIDTH = 4
N = 18
CYCLES = 400


@watchdog.test(cycles=watchdog.bound(CYCLES))
async def saturate(dut) -> None:  # noqa: ANN001
    """REQ-RX-15: each counter equals min(increments, 2^Width - 1), every cycle."""
    rng = random.Random(3)
    await clock.start(dut, clock.PULSE, ("inc_i",))
    top = (1 << WIDTH) - 1
    model = [0] * N
    for cyc in range(CYCLES):
        await FallingEdge(dut.clk_i)
        v = int(dut.cnt_o.value)
        got = [(v >> (WIDTH * i)) & top for i in range(N)]
        assert got == model, f"cycle {cyc}: counters {got}, model {model}"
        # Counter i is raised with a chance that makes some saturate early, some late.
        inc = [rng.random() < (i + 1) / (2 * N) for i in range(N)]
        dut.inc_i.value = sum(1 << i for i, b in enumerate(inc) if b)
        model = [min(top, m + b) for m, b in zip(model, inc, strict=True)]
    assert model.count(top) >= N // 2 and min(model) < top


def test_gvsp_rx_cnt() -> None:
    """REQ-RX-15 saturation, at a width the test can reach."""
    build.run(TOP, SRCS, "test_gvsp_rx_cnt", DV, {"Width": WIDTH}, n_tests=1)


def test_lint() -> None:
    """Verilator -Wall clean at the receiver's width."""
    build.lint(TOP, SRCS, {"Width": 32})
