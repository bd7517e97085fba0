"""Clock, reset and cycle waits: the idiom every block test starts with.

Every block has one clock ``clk_i`` and an active-low reset ``rst_ni``.  A
test starts the clock, drives its inputs to their idle values and pulses the
reset in one of a few shapes; the shape matters to the tests that count
cycles from the end of reset, so each is named here rather than re-typed.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, FallingEdge, Timer

#: The clock period of every block test, ns (100 MHz, the core's clock).
PERIOD_NS = 10


@dataclass(frozen=True)
class ResetShape:
    """How long ``rst_ni`` is held low and where the test resumes after it.

    The reset is asserted, held for ``hold_ns``, then ``hold_rises`` rising
    edges, then ``hold_falls`` falling edges, released, and the test resumes after ``settle_rises``
    rising edges and then ``settle_falls`` falling edges.
    """

    hold_ns: int = 0
    hold_rises: int = 0
    hold_falls: int = 0
    settle_rises: int = 0
    settle_falls: int = 0


#: 12 ns low, resume on the next falling edge, where inputs are driven.
PULSE = ResetShape(hold_ns=12, settle_falls=1)
#: Two periods and 2 ns low (the clock's edges at 0, 10 and 20 ns in reset), resume on the
#: next falling edge, where inputs are driven.
PULSE_LONG = ResetShape(hold_ns=2 * PERIOD_NS + 2, settle_falls=1)
#: 15 ns low, resume on the first rising edge after release.
PULSE_RISE = ResetShape(hold_ns=15, settle_rises=1)
#: 15 ns low, resume at once (the test waits on its own edges).
PULSE_NOW = ResetShape(hold_ns=15)
#: Low for three rising edges, resume one rising edge after release.
SYNC3 = ResetShape(hold_rises=3, settle_rises=1)
#: Low for three rising edges, resume two rising edges after release.
SYNC3_SETTLE2 = ResetShape(hold_rises=3, settle_rises=2)


def start_clock(dut: Any, clk: str = "clk_i", period_ns: int = PERIOD_NS) -> None:
    """Start the free-running clock ``clk`` of ``dut``."""
    cocotb.start_soon(Clock(getattr(dut, clk), period_ns, unit="ns").start())


def idle(dut: Any, zero: Iterable[str]) -> None:
    """Drive the inputs named in ``zero`` to 0 (no request, no valid)."""
    for name in zero:
        getattr(dut, name).value = 0


async def reset(
    dut: Any,
    shape: ResetShape = PULSE,
    zero: Iterable[str] = (),
    clk: str = "clk_i",
    rst: str = "rst_ni",
) -> None:
    """Drive ``zero`` to 0 and pulse the active-low reset ``rst`` in ``shape``."""
    idle(dut, zero)
    getattr(dut, rst).value = 0
    if shape.hold_ns:
        await Timer(shape.hold_ns, unit="ns")
    if shape.hold_rises:
        await ClockCycles(getattr(dut, clk), shape.hold_rises)
    for _ in range(shape.hold_falls):
        await FallingEdge(getattr(dut, clk))
    getattr(dut, rst).value = 1
    if shape.settle_rises:
        await ClockCycles(getattr(dut, clk), shape.settle_rises)
    for _ in range(shape.settle_falls):
        await FallingEdge(getattr(dut, clk))


async def start(
    dut: Any,
    shape: ResetShape = PULSE,
    zero: Iterable[str] = (),
    clk: str = "clk_i",
    period_ns: int = PERIOD_NS,
) -> None:
    """Start the clock and reset: what every clocked block test does first."""
    start_clock(dut, clk, period_ns)
    await reset(dut, shape, zero, clk)


def hold_reset(dut: Any, rst: str = "rst_ni") -> None:
    """Assert the active-low reset (a mid-run reset test checks the block while held)."""
    getattr(dut, rst).value = 0


def release_reset(dut: Any, rst: str = "rst_ni") -> None:
    """Release the active-low reset."""
    getattr(dut, rst).value = 1


async def pulse_reset(dut: Any, hold_ns: int, rst: str = "rst_ni") -> None:
    """A reset in the middle of a test: ``rst`` low for ``hold_ns``, then released.

    Returns right after the release; the test goes on from there on its own
    edges (the mid-run reset tests check what the block does around it).
    """
    hold_reset(dut, rst)
    await Timer(hold_ns, unit="ns")
    release_reset(dut, rst)


async def falling_edges(dut: Any, n: int, clk: str = "clk_i") -> None:
    """Wait ``n`` falling edges (where the benches drive and sample)."""
    for _ in range(n):
        await FallingEdge(getattr(dut, clk))


async def rising_edges(dut: Any, n: int, clk: str = "clk_i") -> None:
    """Wait ``n`` rising edges."""
    if n > 0:
        await ClockCycles(getattr(dut, clk), n)
