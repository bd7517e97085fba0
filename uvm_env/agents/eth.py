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

from pyuvm import ConfigDB, uvm_agent, uvm_analysis_port, uvm_driver, uvm_monitor, uvm_sequencer

from .frontend_items import EthOpItem
from .items import EthFrameItem
from .transport import Transports


def _cfg(comp: object, key: str, default: object) -> object:
    try:
        return ConfigDB().get(comp, "", key)
    except Exception:  # pyuvm raises UVMConfigItemNotFound; a default is the point
        return default


class EthDriver(uvm_driver):
    """SOURCE mode: frames, end-of-stream strobes and resets out to an EthSource;
    every item performed is published on ``ap``."""

    def build_phase(self) -> None:
        self.ap = uvm_analysis_port("ap", self)
        self.tp: Transports = ConfigDB().get(self, "", "transports")

    async def run_phase(self) -> None:
        source = getattr(self.tp, "eth_source", None)
        while True:
            item: EthFrameItem | EthOpItem = await self.seq_item_port.get_next_item()
            if source is None:
                raise RuntimeError(f"transport {self.tp.name} has no Ethernet source")
            if isinstance(item, EthOpItem):
                source.push_op(item.op)
            else:
                source.push([item.data])
                await source.drained()
            self.ap.write(item)
            self.seq_item_port.item_done()


class EthMonitor(uvm_monitor):
    """SINK mode: every complete output frame, numbered, on ``ap``."""

    def build_phase(self) -> None:
        self.ap = uvm_analysis_port("ap", self)
        self.tp: Transports = ConfigDB().get(self, "", "transports")
        self.fault = str(_cfg(self, "fault", ""))
        self.fault_frame = int(_cfg(self, "fault_frame", 1))  # type: ignore[arg-type]
        self.count = 0

    async def run_phase(self) -> None:
        index = 0
        while True:
            data = await self.tp.eth.frame()
            self.count += 1
            if index == self.fault_frame and self.fault == "drop_frame":
                self.fault = ""
                continue
            if index == self.fault_frame and self.fault == "corrupt_byte":
                off = min(len(data) - 1, 60)  # past the headers: a payload byte
                data = data[:off] + bytes([data[off] ^ 0x10]) + data[off + 1 :]
            self.ap.write(EthFrameItem("eth_frame", data, index))
            index += 1


class EthAgent(uvm_agent):
    """Sequencer and driver (source mode) or monitor (sink mode)."""

    def build_phase(self) -> None:
        self.mode = str(_cfg(self, "eth_mode", "sink"))
        if self.mode == "sink":
            self.monitor = EthMonitor("monitor", self)
        if self.mode == "source":
            self.seqr = uvm_sequencer("seqr", self)
            self.driver = EthDriver("driver", self)

    def connect_phase(self) -> None:
        if self.mode == "source":
            self.driver.seq_item_port.connect(self.seqr.seq_item_export)
