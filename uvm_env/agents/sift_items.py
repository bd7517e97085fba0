"""Transactions of the keypoint core's environment (sift_core_tb: dog_pyramid into sift_core).

The input side is the pyramid's: grey source operations
(:class:`~.dog_items.GreyOp` through :class:`~.dog_items.GreyOpItem`), since
sift_core_tb takes the same grey pixels as dog_pyramid.  This module adds
the output side and the model's expectation:

* :class:`KpBeatItem`: one beat of the keypoint stream (REQ-KPS-1: SOF, KP with
  its 1800-bit record and score, EOF) that the DUT gave and the sink took (valid
  and ready at one rising edge, out of reset), with the epoch it came in;
* :class:`ExpectedFrameItem`: the model's beats of one input frame (its SOF, every
  record in REQ-KP-6 order, its EOF), each record's detector facts the record does
  not carry (layer, octave position), and the frame's fate: complete, cut by an
  early start of the next frame (REQ-DOG-6) or cut by a reset (REQ-KPS-3).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from siftqual.dut.sift.dv.sift_dv import EOF, KP, SOF, Beat

from .dv_base_items import EpochItem

#: A frame's fate: every pixel driven; abandoned by the next frame's s_sof_i (the
#: pyramid's err_sof_o flushes the core: the frame ends with a KP_OVERFLOW EOF); cut
#: by a reset (no EOF).
COMPLETE, EARLY, RESET = "complete", "early_sof", "reset"
KINDS = {KP: "KP", SOF: "SOF", EOF: "EOF"}


@dataclass(frozen=True)
class KpFacts:
    """What the model knows of one record beyond the record: the detection layer
    (REQ-KP-1..5, not in REQ-REC-1), the integer octave position ``r``, ``c`` the
    windows are taken at, and the orientation ``theta`` (0..255, REQ-ORI-4/5)."""

    layer: int
    r: int
    c: int
    theta: int


class KpBeatItem(EpochItem):
    """A beat the DUT gave: ``kind`` (KP 0, SOF 1, EOF 2), ``data`` (the 1800-bit word),
    ``score`` (a KP's |v|), the transport ``cycle`` it was taken in; ``index`` counts
    the epoch's beats before it."""

    def __init__(
        self,
        name: str = "kp_beat",
        kind: int = KP,
        data: int = 0,
        score: int = 0,
        cycle: int = -1,
        epoch: int = 0,
        index: int = 0,
    ) -> None:
        super().__init__(name, epoch, index)
        self.kind, self.data, self.score, self.cycle = kind, data, score, cycle

    @property
    def beat(self) -> Beat:
        """The DV library's beat (``sift_dv``), for its decoders."""
        return Beat(self.kind, self.data, self.score, self.cycle)

    def __str__(self) -> str:
        return (
            f"{KINDS.get(self.kind, self.kind)} beat {self.index} of epoch {self.epoch} "
            f"in cycle {self.cycle}"
        )


@dataclass
class ExpectedFrame:
    """The model's stream of one input frame (see :class:`ExpectedFrameItem`)."""

    beats: list[Beat]
    facts: list[KpFacts]  #: one per KP beat, in order
    fate: str = COMPLETE
    label: str = ""
    dropped: list[int] = field(default_factory=lambda: [0, 0, 0, 0])  #: per octave

    @property
    def records(self) -> list[Beat]:
        """The KP beats."""
        return self.beats[1:-1]


class ExpectedFrameItem(EpochItem):
    """The model's :class:`ExpectedFrame` of input frame ``index`` (every s_sof_i of
    the epoch counts, a cut frame's too: the testbench counts frames so)."""

    def __init__(
        self,
        name: str = "expected",
        frame: ExpectedFrame | None = None,
        epoch: int = 0,
        index: int = 0,
    ) -> None:
        super().__init__(name, epoch, index)
        self.frame = frame if frame is not None else ExpectedFrame([], [])

    def __str__(self) -> str:
        f = self.frame
        return (
            f"frame {self.index} ('{f.label}') of epoch {self.epoch}: {len(f.records)} "
            f"keypoints, {f.fate}"
        )
