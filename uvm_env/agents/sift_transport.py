"""The transport of sift_core_tb (dog_pyramid into sift_core): grey in, keypoint stream out.

:class:`SiftSignalTransport` drives and samples the pins from Python, one
coroutine and one trigger per clock (:class:`~.pin_transport.PinTransport`): at
each falling edge the keypoint sink (``sift_sink``) samples the stream and
draws ``kp_ready_i``, then the grey source drives the inputs for the next rising
edge.  The grey source is the pyramid's own (:class:`~.dog_source.GreySource`:
sift_core_tb takes dog_pyramid's grey inputs and ``rst_ni``), so frames, cut
frames, stray pixels, idle cycles and resets are driven exactly as there.
Full-size frames go through ``siftqual sim --block sift`` instead.

A reset waits, when its operation asks to settle, until the epoch's complete
frames have all ended with their EOF and the stream has been quiet for the
settle cycles (:meth:`SiftSignalTransport.quiet`): the model's count comes
from the test (``due``), so the reset cuts only the frame in progress.

The contract the agents use: ``source`` (``push(op)``, ``await drained()``,
``resets``), ``sink`` (``await next()``, ``set_stall``, ``eofs``, ``quiet``), and
the constant inputs ``flags_i`` (REQ-RX-14 flags, taken with a frame's last
pixel) and ``contrast_i`` (REQ-KP-2).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from cocotb.triggers import FallingEdge

from siftqual.dut.dv import clock

from .dog_source import GreySource
from .pin_transport import PinTransport, open_signal
from .sift_sink import KpSink

#: The inputs idle out of reset: the grey source's and the stream's ready.
INPUTS = ("s_valid_i", "s_sof_i", "s_data_i")


class SiftSignalTransport(PinTransport):
    """sift_core_tb's pins from Python: the grey source and the keypoint sink."""

    def __init__(
        self, dut: Any, width: int, height: int, seed: int, flags: int, contrast: int
    ) -> None:
        super().__init__(dut)
        self.width, self.height = width, height
        self.flags, self.contrast = flags, contrast
        dut.flags_i.value = flags
        dut.contrast_i.value = contrast
        self.sink = KpSink(dut)
        #: EOFs due in an epoch (set by the test from the predictor): complete frames.
        self.due: Callable[[int], int] = lambda epoch: 0
        self.source = GreySource(dut, seed, on_reset=self.sink.cut, quiet=self.quiet)
        self.start([self.sink], self.source)

    def quiet(self) -> int:
        """Clocks the stream has been quiet, 0 while an EOF due in this epoch is missing."""
        s = self.sink
        return s.quiet if s.eofs[s.epoch] >= self.due(s.epoch) else 0

    async def wait_idle(self, expected: Callable[[], int], settle: int, quiet_limit: int) -> bool:
        """Until the source is drained, ``expected()`` EOFs of this epoch are in and the
        stream has been quiet for ``settle`` clocks (True: an extra beat would have come
        by then), or it has been quiet for ``quiet_limit`` clocks with EOFs missing
        (False; the scoreboard names them)."""
        fall = FallingEdge(self.dut.clk_i)
        s = self.sink
        while True:
            await fall
            if not self.source.is_drained():
                continue
            if s.quiet >= settle and s.eofs[s.epoch] >= expected():
                return True
            if s.quiet >= quiet_limit:
                return False


async def open_sift_transport(
    dut: Any, width: int, height: int, seed: int, flags: int, contrast: int, name: str = "signal"
) -> SiftSignalTransport:
    """Start the clock, reset, and build the transport ``name`` (only ``"signal"``)."""
    why = "full-size frames: siftqual sim --block sift, siftqual/sim_sift.py"
    dut.kp_ready_i.value = 1
    await open_signal(dut, "keypoint core", name, INPUTS, clock.PULSE_LONG, why)
    return SiftSignalTransport(dut, width, height, seed, flags, contrast)
