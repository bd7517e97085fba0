"""match_fifo: the match FIFO between engine and transmitter (REQ-MATCH-8 order, REQ-TX-9)."""

from __future__ import annotations

import random
from collections import deque
from pathlib import Path

import pytest
from cocotb.triggers import ClockCycles, FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.match.dv import match_dv

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "match_fifo"
SRCS = match_dv.sources()
#: The core's FIFO shape, also hardened (REQ-HARD-1, REQ-HARD-3: same behaviour).
PARAMS = [{"Width": 128, "Depth": 6}, {"Width": 128, "Depth": 6, "Tmr": 1, "Ecc": 1}]


INPUTS = ("push_i", "pop_i", "wdata_i")
CYCLES = 3000


@watchdog.test(cycles=watchdog.bound(CYCLES))
async def random_push_pop(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-8, REQ-TX-9: order kept, nothing lost, FWFT head, full/empty/count exact.

    Inputs change on the falling edge and outputs are checked there, against a
    cycle model: count counts a push from the next cycle, the head shows a word
    two cycles after it was pushed into an empty FIFO.
    """
    p = build.params()
    width, depth = p["Width"], p["Depth"]
    rng = random.Random(11)
    await clock.start(dut, clock.PULSE_RISE, INPUTS)
    model: deque[int] = deque()
    sent = got = 0
    for cyc in range(CYCLES):
        await FallingEdge(dut.clk_i)
        count = int(dut.count_o.value)
        assert count == len(model), f"cycle {cyc}: count {count}, model {len(model)}"
        assert int(dut.full_o.value) == (len(model) == depth)
        valid = int(dut.valid_o.value)
        assert int(dut.empty_o.value) == 1 - valid
        if valid:
            assert int(dut.rdata_o.value) == model[0], f"cycle {cyc}: head differs"
        # Phases: fill to full, drain to empty, then random.
        phase = (cyc // 200) % 3
        push = rng.random() < (0.9 if phase == 0 else 0.1 if phase == 1 else 0.5)
        pop = rng.random() < (0.1 if phase == 0 else 0.9 if phase == 1 else 0.5)
        v = rng.getrandbits(width)
        dut.push_i.value = int(push)
        dut.pop_i.value = int(pop)
        dut.wdata_i.value = v
        if pop and valid:
            model.popleft()
            got += 1
        if push and count < depth:  # full_o is combinational from the same count
            model.append(v)
            sent += 1
    assert sent > 100 and got > 100


@watchdog.test(cycles=watchdog.bound(10))
async def fall_through_latency(dut) -> None:  # noqa: ANN001
    """REQ-TX-9: a word pushed into an empty FIFO is at the head two cycles later."""
    await clock.start(dut, clock.PULSE_RISE, INPUTS)
    await FallingEdge(dut.clk_i)
    dut.push_i.value = 1
    dut.wdata_i.value = 5
    await FallingEdge(dut.clk_i)
    dut.push_i.value = 0
    assert int(dut.count_o.value) == 1 and int(dut.valid_o.value) == 0
    await FallingEdge(dut.clk_i)
    assert int(dut.valid_o.value) == 1 and int(dut.rdata_o.value) == 5
    # Reset empties it.
    dut.rst_ni.value = 0
    await ClockCycles(dut.clk_i, 1)
    dut.rst_ni.value = 1
    await FallingEdge(dut.clk_i)
    assert int(dut.count_o.value) == 0 and int(dut.valid_o.value) == 0


def test_match_fifo() -> None:
    """REQ-MATCH-8, REQ-TX-9: a depth that is not a power of two (match_top tests the others);
    REQ-HARD-8: the hardened FIFO behaves the same, cycle for cycle."""
    for p in PARAMS:
        build.run(TOP, SRCS, "test_match_fifo", DV, p)


def test_lint() -> None:
    """Verilator -Wall clean (REQ-TX-9 storage)."""
    for p in [*PARAMS, {"Width": 9, "Depth": 8}]:
        build.lint(TOP, SRCS, p)
