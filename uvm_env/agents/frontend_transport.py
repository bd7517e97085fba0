"""The transport of frontend_top (SPEC sections 2 and 3): Ethernet in, two stages out.

:class:`FrontendSignalTransport` drives and samples the pins from Python, one
coroutine and one trigger per clock: at each falling edge the stage collectors
sample the outputs (``frontend_stages``), then the Ethernet source
(``eth_source``) drives the inputs for the next rising edge.  That costs Python
work every clock, which is fine for small frames (128x64 and similar, a few
hundred thousand cycles); full-size captures go through the C++ harness
(``siftqual sim CAPTURE.pcap``, dut/frontend/README.md).  No fast transport
exists for the front end yet; :func:`open_frontend_transport` says so.

The contract the agents use:

* ``eth_source``: ``push(frames)``, ``eos()``, ``reset()``, ``set_gap()``,
  ``await drained()`` (:class:`~.eth_source.SignalEthSource`);
* ``bayer`` / ``rgb``: ``await frame() -> (epoch, index, Frame)``;
* ``status``: ``await next() -> StatusItem`` (a snapshot taken by
  :meth:`FrontendStatus.request`, and one just before each reset).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import fields
from typing import Any

from cocotb.queue import Queue
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import clock
from siftqual.model.config import PipelineConfig
from siftqual.model.types import RxCounters

from .eth_source import SignalEthSource
from .frontend_items import StatusItem
from .frontend_stages import BayerStage, RgbStage
from .pin_transport import PinTransport, open_signal

#: The REQ-RX counters in ``rx_cnt_o`` order (RxCounters, rx_mac_error last).
COUNTER_NAMES = tuple(f.name for f in fields(RxCounters))
_INPUTS = ("s_tvalid_i", "s_tlast_i", "s_tuser_i", "eos_i", "s_tdata_i")


class FrontendStatus:
    """``rx_cnt_o``, ``rx_busy_o`` and ``rx_block_open_o`` (REQ-RX-15, REQ-RX-7)."""

    def __init__(self, dut: Any, epoch: Callable[[], int]) -> None:
        self.dut = dut
        self._epoch = epoch
        self._items: Queue[StatusItem] = Queue()

    def counters(self) -> dict[str, int]:
        """Every counter, by name."""
        v = int(self.dut.rx_cnt_o.value)
        return {n: (v >> (32 * i)) & 0xFFFF_FFFF for i, n in enumerate(COUNTER_NAMES)}

    def busy(self) -> bool:
        """The receiver holds or delivers a frame, or an eos is pending."""
        return bool(self.dut.rx_busy_o._handle.get_signal_val_long())

    def block_open(self) -> bool:
        """A block is open (the model's ``block_open``)."""
        return bool(int(self.dut.rx_block_open_o.value))

    def request(self, before_reset: bool = False) -> StatusItem:
        """Take a snapshot now and queue it for the status monitor."""
        item = StatusItem(
            "status",
            self.counters(),
            self.busy(),
            self.block_open(),
            self._epoch(),
            before_reset,
        )
        self._items.put_nowait(item)
        return item

    async def next(self) -> StatusItem:
        """The next snapshot, in order."""
        return await self._items.get()


class FrontendSignalTransport(PinTransport):
    """frontend_top's pins from Python: the source, the two stages, the status."""

    def __init__(self, dut: Any, cfg: PipelineConfig) -> None:
        super().__init__(dut)
        self.cfg = cfg
        self.bayer = BayerStage(dut, cfg.width, cfg.height)
        self.rgb = RgbStage(dut, cfg.width, cfg.height)
        self.status = FrontendStatus(dut, lambda: self.bayer.epoch)
        self.eth_source = SignalEthSource(dut, on_reset=self._on_reset, quiet=self._rx_quiet)
        self.start([self.bayer, self.rgb], self.eth_source)

    def _rx_quiet(self) -> int:
        return self.bayer.quiet

    def _on_reset(self) -> None:
        """Just before the source asserts reset: the counters of the ending epoch, and
        the frames in delivery cut."""
        self.status.request(before_reset=True)
        self.bayer.cut()
        self.rgb.cut()

    def violations(self) -> list[str]:
        """Every stream-rule violation seen at the pins (the scoreboard reports them)."""
        return [*self.eth_source.violations, *self.bayer.violations, *self.rgb.violations]

    async def wait_idle(self, expected: Callable[[], int], quiet_limit: int) -> bool:
        """Until the source is drained, ``rx_busy_o`` is low and both stages have
        completed ``expected()`` frames in this epoch (True), or nothing moved for
        ``quiet_limit`` cycles with the receiver idle (False: frames are missing)."""
        fall = FallingEdge(self.dut.clk_i)
        idle = 0
        while True:
            await fall
            if not self.eth_source.is_drained() or self.status.busy():
                idle = 0
                continue
            want = expected()
            if self.bayer.done >= want and self.rgb.done >= want:
                idle += 1
                if idle >= 4:
                    return True
            elif min(self.bayer.quiet, self.rgb.quiet) >= quiet_limit:
                return False


async def open_frontend_transport(
    dut: Any, cfg: PipelineConfig, name: str = "signal"
) -> FrontendSignalTransport:
    """Start the clock, drive the configuration inputs (REQ-SYS-3), reset, and build
    the transport ``name`` (only ``"signal"`` exists for the front end)."""
    dut.cfg_udp_port_i.value = cfg.rx_udp_port
    dut.cfg_max_payload_i.value = cfg.rx_max_payload
    why = "full-size captures: `siftqual sim CAPTURE.pcap`, the C++ harness"
    await open_signal(dut, "front end", name, _INPUTS, clock.PULSE, why)
    return FrontendSignalTransport(dut, cfg)
