"""The base of the blocks' signal transports: a block's pins from Python, once per clock.

A signal transport runs one coroutine with one trigger per clock: at each
falling edge, when the outputs (registers) have settled, its collectors
sample them (``collector.sample(cycle)``: whole frames are assembled there,
so the monitors move transactions, never pins), then its source drives the
inputs for the next rising edge (``source.step(cycle)``,
:class:`~.pin_source.PinSource`).  That costs Python work every clock, fine
for small frames; full-size runs go through the blocks' C++ harnesses.

:func:`open_signal` is how every such transport starts: the clock, the
inputs idle, a reset pulse (``siftqual.dut.dv.clock``'s named shapes), and
only the ``signal`` transport known (a block with a fast one says so itself).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, Protocol

import cocotb
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import clock


class Collector(Protocol):
    """What a transport samples at each falling edge."""

    def sample(self, cycle: int) -> None: ...


class Stepped(Protocol):
    """What a transport steps at each falling edge, after sampling."""

    def step(self, cycle: int) -> None: ...


class PinTransport:
    """The per-clock loop of a signal transport; ``cycle`` counts its falling edges."""

    name = "signal"

    def __init__(self, dut: Any) -> None:
        self.dut = dut
        self.cycle = 0

    def start(self, collectors: Sequence[Collector], source: Stepped) -> None:
        """Sample ``collectors`` (in order), then step ``source``, at every falling edge."""
        cocotb.start_soon(self._loop([c.sample for c in collectors], source.step))

    async def _loop(self, samplers: list[Any], step: Any) -> None:
        fall = FallingEdge(self.dut.clk_i)
        while True:
            await fall
            self.cycle += 1
            for sample in samplers:
                sample(self.cycle)
            step(self.cycle)


async def open_signal(
    dut: Any, block: str, name: str, zero: Iterable[str], shape: clock.ResetShape, why: str
) -> None:
    """Start the clock, drive ``zero`` idle, pulse the reset in ``shape``: a signal
    transport's start.  ``name`` must be ``"signal"`` (``why``: where a block
    without another transport runs what this one cannot)."""
    if name != "signal":
        raise ValueError(f"transport {name!r}: the {block} has only the 'signal' transport ({why})")
    await clock.start(dut, shape, zero)
