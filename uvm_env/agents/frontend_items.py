"""Transactions of the front end's environment (frontend_top, SPEC sections 2 and 3).

* :class:`EthOp` / :class:`EthOpItem`: one operation of the Ethernet source, in
  input order: an Ethernet frame (with the MAC's bad-frame flag, REQ-RX-16), the
  end-of-stream strobe (REQ-RX-17) or a reset (optionally cutting a frame in the
  middle, REQ-KPS-3).  The eth agent's driver performs them; its analysis port
  hands the same items to the predictor.
* :class:`StageFrameItem`: one whole frame as a stage monitor saw it leave the DUT
  (the receiver's mosaic or the demosaic's RGB and grey), never one pixel.
* :class:`StatusItem`: the REQ-RX counters and the idle flags, read at the end of
  a run or just before a reset.
* :class:`ExpectedFrameItem`: the model's frame (the predictor's output).
"""

from __future__ import annotations

from dataclasses import dataclass

from siftqual.dut.frontend.dv.frontend_harness import Frame
from siftqual.model.types import RxFrame

from .dv_base_items import EpochItem, OpItem


@dataclass(frozen=True)
class EthOp:
    """One Ethernet source operation (see the module doc).

    ``kind``: ``"frame"`` (``data``, ``mac_error``, ``gap`` idle cycles before it),
    ``"eos"`` (``delay`` cycles after the previous frame's tlast beat, 0: with it;
    ``overlap``: the following frames start at once and the strobe lands among
    their beats, always before the next tlast) or ``"reset"`` (``cycles`` of reset
    after the first ``cut_at`` bytes of ``data``, driven without tlast).
    """

    kind: str
    data: bytes = b""
    mac_error: bool = False
    gap: int = 0
    delay: int = 0
    overlap: bool = False
    cycles: int = 4
    cut_at: int = 0

    @staticmethod
    def frame(data: bytes, mac_error: bool = False, gap: int = 0) -> EthOp:
        """An Ethernet frame (no FCS); ``mac_error`` sets tuser with its tlast beat."""
        return EthOp("frame", bytes(data), bool(mac_error), gap=int(gap))

    @staticmethod
    def eos(delay: int = 0, overlap: bool = False) -> EthOp:
        """The end-of-stream strobe, ``delay`` cycles after the last tlast beat."""
        return EthOp("eos", delay=int(delay), overlap=bool(overlap))

    @staticmethod
    def reset(cycles: int = 4, cut: bytes = b"", cut_at: int = 0) -> EthOp:
        """A reset of ``cycles`` clocks, after ``cut_at`` bytes of ``cut`` (no tlast)."""
        return EthOp("reset", bytes(cut), cycles=int(cycles), cut_at=int(cut_at))

    def __str__(self) -> str:
        if self.kind == "frame":
            return f"frame {len(self.data)} B" + (" (MAC error)" if self.mac_error else "")
        if self.kind == "eos":
            return f"eos +{self.delay}" + (" overlapping" if self.overlap else "")
        return f"reset {self.cycles} cycles after {self.cut_at} B of a {len(self.data)} B frame"


Ops = list[EthOp]


class EthOpItem(OpItem):
    """One :class:`EthOp` through the eth agent's sequencer."""

    def __init__(self, name: str = "eth_op", op: EthOp | None = None) -> None:
        super().__init__(name, op if op is not None else EthOp.eos())


class StageFrameItem(EpochItem):
    """One frame leaving a stage: ``stage`` is ``"bayer"`` (mosaic bytes) or ``"rgb"``
    ((n, 4) R G B grey); ``epoch`` counts the resets before it, ``index`` the frames
    of the stage before it in the epoch."""

    def __init__(
        self,
        name: str = "stage_frame",
        stage: str = "bayer",
        frame: Frame | None = None,
        epoch: int = 0,
        index: int = 0,
    ) -> None:
        super().__init__(name, epoch, index)
        self.stage = stage
        self.frame = frame

    def __str__(self) -> str:
        f = self.frame
        meta = "" if f is None else f" fc={f.frame_count} bid={f.block_id} flags={f.flags}"
        return f"{self.stage} frame {self.index} of epoch {self.epoch}{meta}"


class StatusItem(EpochItem):
    """The REQ-RX counters (RxCounters names) and ``rx_busy_o``/``rx_block_open_o``
    at one moment; ``before_reset`` when taken just before a reset."""

    def __init__(
        self,
        name: str = "status",
        counters: dict[str, int] | None = None,
        busy: bool = False,
        block_open: bool = False,
        epoch: int = 0,
        before_reset: bool = False,
    ) -> None:
        super().__init__(name, epoch)
        self.counters = dict(counters or {})
        self.busy = busy
        self.block_open = block_open
        self.before_reset = before_reset

    def __str__(self) -> str:
        nz = {k: v for k, v in self.counters.items() if v}
        return f"status of epoch {self.epoch}: busy={self.busy} open={self.block_open} {nz}"


class ExpectedFrameItem(EpochItem):
    """A frame the model delivers: ``epoch`` as for :class:`StageFrameItem`."""

    def __init__(
        self, name: str = "expected", frame: RxFrame | None = None, epoch: int = 0, index: int = 0
    ) -> None:
        super().__init__(name, epoch, index)
        self.frame = frame
