"""Predictor of the front end: the model's receiver on the eth driver's operations.

Every :class:`~siftqual.uvm_env.agents.frontend_items.EthOpItem` the eth agent's
driver performed arrives here in input order: a frame is fed to
:class:`~siftqual.model.gvsp_rx.GvspReceiver` (with the MAC's flag,
REQ-RX-16), the end-of-stream strobe is ``finish()`` (REQ-RX-17), a reset starts
a new epoch with a fresh receiver (REQ-KPS-3: every counter 0, frame_count 0;
the cut frame and the open block yield nothing).  Each frame the model delivers
goes out on ``ap`` as an :class:`ExpectedFrameItem`; the demosaic's expectation
(REQ-BAYER, REQ-GREY) is computed from it by the comparison
(``frontend_compare``).  :attr:`FrontendPredictor.epochs` keeps each ended
epoch's counters and block state for the scoreboard.

ConfigDB: ``cfg`` (the PipelineConfig: W, H, rx_udp_port, rx_max_payload).
"""

from __future__ import annotations

from dataclasses import dataclass

from pyuvm import ConfigDB, uvm_analysis_port, uvm_subscriber

from siftqual.model.config import PipelineConfig
from siftqual.model.gvsp_rx import GvspReceiver, counters_dict
from siftqual.uvm_env.agents.frontend_items import EthOp, EthOpItem, ExpectedFrameItem
from siftqual.uvm_env.agents.items import EthFrameItem


@dataclass
class EpochEnd:
    """What the model holds when an epoch ends (at a reset, or at the end of the run)."""

    counters: dict[str, int]
    block_open: bool
    frames: int


class FrontendPredictor(uvm_subscriber):
    """GvspReceiver in the analysis path; one epoch per reset."""

    def build_phase(self) -> None:
        self.ap = uvm_analysis_port("ap", self)
        self.cfg: PipelineConfig = ConfigDB().get(self, "", "cfg")
        self.rx = GvspReceiver(self.cfg)
        self.epoch = 0
        self.expected = 0  #: frames expected in the current epoch
        self.epochs: list[EpochEnd] = []
        self.ops = 0

    def write(self, item: EthOpItem | EthFrameItem) -> None:
        op = item.op if isinstance(item, EthOpItem) else EthOp.frame(item.data)
        self.ops += 1
        if op.kind == "frame":
            self._publish(self.rx.feed(op.data, mac_error=op.mac_error))
        elif op.kind == "eos":
            self._publish(self.rx.finish())
        else:
            self.epochs.append(self.current())
            self.rx = GvspReceiver(self.cfg)
            self.epoch += 1
            self.expected = 0

    def _publish(self, frames: list) -> None:
        for f in frames:
            self.ap.write(ExpectedFrameItem("expected", f, self.epoch, self.expected))
            self.expected += 1

    def current(self) -> EpochEnd:
        """The running epoch's counters, block state and frame count."""
        return EpochEnd(counters_dict(self.rx.counters), self.rx.block_open, self.expected)
