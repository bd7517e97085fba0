"""The transport of the pipeline top (siftqual_top_dv): Ethernet in, every stage observed.

The top's pins combine what the blocks' transports each have one of, so this
transport is those pieces side by side, each the shared one:

* ``eth_source``: the front end's Ethernet source
  (:class:`~.eth_source.SignalEthSource`: frames at one byte per clock while
  ``s_tready_o``, the end-of-stream strobe, resets that cut a frame);
* ``rgb``: the front end's RGB stage collector (:class:`~.frontend_stages.RgbStage`)
  on the top's names (``rgb_*``, ``grey_o``, ``frame_count_o``, ``block_id_o``,
  ``flags_o``): whole frames of R, G, B and grey;
* ``sink``: the keypoint core's stream sink (:class:`~.sift_sink.KpSink`) as an
  observer of ``kp_fire_o`` (a beat the matching core takes): no ready of its own;
* ``eth``: match_top's output sink (:class:`~.signal_transport.SignalEthSink`) on
  ``m_t*``, with seeded back-pressure on ``m_tready_i``;
* ``reg``: match_top's register port (:class:`~.signal_transport.SignalRegPort`): the
  top's port has the same names and timing (read data one cycle after the address).

The source, the RGB stage and the keypoint sink share one coroutine and one
trigger per clock (:class:`~.pin_transport.PinTransport`); the output sink and
the register port keep their own loops, as on match_top.  A reset (the source's
operation) cuts the frame in delivery at the RGB stage and the beat not yet
taken, starts a new epoch of both, and marks how many output packets came
before it (:attr:`TopSignalTransport.packet_marks`), so every output is known
by the epoch it belongs to (REQ-KPS-3).  ``busy_o`` (the DV wrapper's: a frame
anywhere in the pipeline or an output byte waiting) says when the run is done.
"""

from __future__ import annotations

from typing import Any

from cocotb.triggers import FallingEdge

from siftqual.dut.dv import clock
from siftqual.model.config import PipelineConfig

from .eth_source import SignalEthSource
from .frontend_stages import RgbStage
from .pin_transport import PinTransport, open_signal
from .sift_sink import KpSink
from .signal_transport import SignalEthSink, SignalRegPort

#: The top's RGB stream by the roles of the front end's stage collector.
RGB_PINS = {
    "valid": "rgb_valid_o",
    "r": "rgb_r_o",
    "g": "rgb_g_o",
    "b": "rgb_b_o",
    "grey": "grey_o",
    "sof": "rgb_sof_o",
    "eol": "rgb_eol_o",
    "eof": "rgb_eof_o",
    "frame_count": "frame_count_o",
    "block_id": "block_id_o",
    "flags": "flags_o",
}
#: The inputs idle out of the first reset.
INPUTS = ("s_tvalid_i", "s_tlast_i", "s_tuser_i", "eos_i", "s_tdata_i", "reg_we_i")


class TopSignalTransport(PinTransport):
    """siftqual_top_dv's pins from Python (see the module doc)."""

    def __init__(self, dut: Any, cfg: PipelineConfig) -> None:
        super().__init__(dut)
        self.cfg = cfg
        self.rgb = RgbStage(dut, cfg.width, cfg.height, RGB_PINS)
        self.sink = KpSink(dut, valid="kp_fire_o", ready=None)
        self.eth = SignalEthSink(dut, prefix="m_t")
        self.reg = SignalRegPort(dut)
        #: Output packets delivered before each reset, in order.
        self.packet_marks: list[int] = []
        # No settle before a reset: the point of one here is to cut the pipeline mid-frame.
        self.eth_source = SignalEthSource(dut, on_reset=self._on_reset)
        self._busy = dut.busy_o._handle.get_signal_val_long
        self.start([self.rgb, self.sink], self.eth_source)

    def _on_reset(self) -> None:
        """Just before the source asserts reset: the frame in delivery and the beat on
        offer cut, the packets so far marked as the ending epoch's."""
        self.rgb.cut()
        self.sink.cut()
        self.packet_marks.append(self.eth.delivered)

    def busy(self) -> bool:
        """A frame anywhere in the pipeline, or an output byte waiting (``busy_o``)."""
        return bool(self._busy())

    def packet_epoch(self, index: int) -> int:
        """The epoch of the output packet delivered ``index``-th (from 0)."""
        return sum(1 for m in self.packet_marks if index >= m)

    def rgb_pixels(self) -> int:
        """RGB pixels delivered since the start (the progress watchdog's count)."""
        return self.rgb.total * self.cfg.width * self.cfg.height + self.rgb.pixels()

    def violations(self) -> list[str]:
        """Every stream-rule violation seen at the pins (REQ-RX-18, RGB framing)."""
        return [*self.eth_source.violations, *self.rgb.violations]

    async def wait_idle(self, quiet: int) -> None:
        """Until the source is drained and ``busy_o`` has been low ``quiet`` clocks (the
        C++ harness's end of a run): every output the pipeline makes is out."""
        fall = FallingEdge(self.dut.clk_i)
        low = 0
        while low < quiet:
            await fall
            low = low + 1 if self.eth_source.is_drained() and not self.busy() else 0


async def open_top_transport(
    dut: Any, cfg: PipelineConfig, name: str = "signal"
) -> TopSignalTransport:
    """Start the clock, reset, and build the transport ``name`` (only ``"signal"``)."""
    why = "whole captures: `siftqual sim CAPTURE.pcap`, the C++ harness"
    dut.m_tready_i.value = 1
    await open_signal(dut, "pipeline top", name, INPUTS, clock.PULSE_LONG, why)
    return TopSignalTransport(dut, cfg)
