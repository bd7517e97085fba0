"""eth agent: Ethernet/IPv4/UDP(/GVSP) frames, as a SINK (match_top's output) or a
SOURCE (the front end's GVSP input, frontend_top).

ConfigDB ``eth_mode``: ``"sink"`` (default) or ``"source"``.  As a sink the
monitor numbers and publishes every complete frame the transport's EthSink
delivers (REQ-TX-1); the decoded view (:attr:`EthFrameItem.view`) uses the
siftqual/net codecs.  As a source the driver performs each item on the
transport's ``eth_source`` and publishes it on its ``ap`` (the predictor's
input): an :class:`EthFrameItem` is pushed and waited for (``push([data])``,
``await drained()``); an :class:`EthOpItem` (a frame with the MAC's bad-frame
flag, the end-of-stream strobe, a reset) is queued without waiting, so that
frames leave back to back at line rate.  The front end's signal transport
(``frontend_transport``) has an Ethernet source; match_top's transports have
none (it has no Ethernet input), and the driver says so.

Test-only fault injection (ConfigDB ``fault``: ``"corrupt_byte"`` or
``"drop_frame"``, ``fault_frame`` the frame number) proves the scoreboard
reports such bugs; it sits here because the monitor is the DUT's last word.
"""

from __future__ import annotations

from .dv_base_agent import BlockAgent, BlockDriver, BlockMonitor, cfg_get
from .frontend_items import EthOpItem
from .items import EthFrameItem


class EthDriver(BlockDriver):
    """SOURCE mode: frames, end-of-stream strobes and resets out to an EthSource;
    every item performed is published on ``ap``."""

    async def perform(self, item: EthFrameItem | EthOpItem) -> None:
        source = getattr(self.tp, "eth_source", None)
        if source is None:
            raise RuntimeError(f"transport {self.tp.name} has no Ethernet source")
        if isinstance(item, EthOpItem):
            source.push_op(item.op)
        else:
            source.push([item.data])
            await source.drained()


class EthMonitor(BlockMonitor):
    """SINK mode: every complete output frame, numbered, on ``ap``."""

    def build_phase(self) -> None:
        super().build_phase()
        self.index = 0  #: frames published (a dropped one is not)

    async def collect(self) -> bytes:
        return await self.tp.eth.frame()

    def inject(self, data: bytes) -> list[EthFrameItem]:
        if self.index == self.fault_frame and self.fault == "drop_frame":
            self.fault = ""
            return []
        if self.index == self.fault_frame and self.fault == "corrupt_byte":
            off = min(len(data) - 1, 60)  # past the headers: a payload byte
            data = data[:off] + bytes([data[off] ^ 0x10]) + data[off + 1 :]
        self.index += 1
        return [EthFrameItem("eth_frame", data, self.index - 1)]


class EthAgent(BlockAgent):
    """Sequencer and driver (source mode) or monitor (sink mode)."""

    def build_phase(self) -> None:
        self.mode = str(cfg_get(self, "eth_mode", "sink"))
        self.driver_type = EthDriver if self.mode == "source" else None
        self.monitor_type = EthMonitor if self.mode == "sink" else None
        super().build_phase()
