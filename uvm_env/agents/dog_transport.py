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

from cocotb.triggers import FallingEdge

from siftqual.dut.dv import clock

from .dog_layers import LayerStreams
from .dog_source import GreySource
from .pin_transport import PinTransport, open_signal

#: The grey inputs, idle out of reset.
INPUTS = ("s_valid_i", "s_sof_i", "s_data_i")


class DogSignalTransport(PinTransport):
    """dog_pyramid's pins from Python: the grey source and the layer collector."""

    def __init__(self, dut: Any, width: int, height: int, seed: int) -> None:
        super().__init__(dut)
        self.width, self.height = width, height
        self.layers = LayerStreams(dut, width, height)
        self.source = GreySource(dut, seed, on_reset=self.layers.cut, quiet=self._quiet)
        self.start([self.layers], self.source)

    def _quiet(self) -> int:
        return self.layers.quiet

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
    why = "full-size frames: the C++ harness, dut/dog/dv/dog_harness.py"
    await open_signal(dut, "pyramid", name, INPUTS, clock.PULSE_LONG, why)
    return DogSignalTransport(dut, width, height, seed)
