"""The transport of dog_pyramid (SPEC section 4): grey in, 24 layer streams out.

:class:`DogSignalTransport` drives and samples the pins from Python, one
coroutine and one trigger per clock: at each falling edge the layer collector
samples the outputs (``dog_layers``), then the grey source (``dog_source``)
drives the inputs for the next rising edge.  That costs Python work every
clock, which is fine for small frames (128x64 and similar: some 10,000 cycles
a frame); full-size frames go through the C++ harness (dut/dog/dv/dog_harness.py),
which has no Python in the loop.

The contract the agents use:

* ``source``: ``push(op)``, ``await drained()``, ``sof_cycles``, ``resets``
  (:class:`~.dog_source.GreySource`);
* ``layers``: ``await next() -> LayerFrameItem``, ``await next_err()``,
  ``flush()`` (:class:`~.dog_layers.LayerStreams`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, Timer

from siftqual.dut.dv.clock import PERIOD_NS

from .dog_layers import LayerStreams
from .dog_source import GreySource


class DogSignalTransport:
    """dog_pyramid's pins from Python: the grey source and the layer collector."""

    name = "signal"

    def __init__(self, dut: Any, width: int, height: int, seed: int) -> None:
        self.dut = dut
        self.width, self.height = width, height
        self.cycle = 0
        self.layers = LayerStreams(dut, width, height)
        self.source = GreySource(dut, seed, on_reset=self.layers.cut, quiet=self._quiet)
        cocotb.start_soon(self._loop())

    def _quiet(self) -> int:
        return self.layers.quiet

    async def _loop(self) -> None:
        fall = FallingEdge(self.dut.clk_i)
        layers, src = self.layers, self.source
        while True:
            await fall
            self.cycle += 1
            layers.sample(self.cycle)
            src.step(self.cycle)

    async def wait_idle(self, expected: Callable[[], int], settle: int, quiet_limit: int) -> bool:
        """Until the source is drained, every stream has completed ``expected()`` frames
        in this epoch and the outputs have been quiet for ``settle`` cycles (True: an
        extra frame would have begun by then), or the outputs have been quiet for
        ``quiet_limit`` cycles with frames missing (False; the scoreboard names them)."""
        fall = FallingEdge(self.dut.clk_i)
        while True:
            await fall
            if not self.source.is_drained():
                continue
            # done() decodes what the collector holds: asked only once quiet.
            quiet = self.layers.quiet
            if quiet >= settle and self.layers.done() >= expected():
                return True
            if quiet >= quiet_limit:
                return False


async def open_dog_transport(
    dut: Any, width: int, height: int, seed: int, name: str = "signal"
) -> DogSignalTransport:
    """Start the clock, reset, and build the transport ``name`` (only ``"signal"``)."""
    if name != "signal":
        raise ValueError(
            f"transport {name!r}: the pyramid has only the 'signal' transport "
            "(full-size frames: the C++ harness, dut/dog/dv/dog_harness.py)"
        )
    cocotb.start_soon(Clock(dut.clk_i, PERIOD_NS, unit="ns").start())
    dut.s_valid_i.value = 0
    dut.s_sof_i.value = 0
    dut.s_data_i.value = 0
    dut.rst_ni.value = 0
    await Timer(2 * PERIOD_NS + 2, unit="ns")
    dut.rst_ni.value = 1
    await FallingEdge(dut.clk_i)
    return DogSignalTransport(dut, width, height, seed)
