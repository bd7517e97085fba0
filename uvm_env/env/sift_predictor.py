"""Predictor of the keypoint core: ``siftqual.model.keypoint_stream`` on every frame driven.

Every :class:`~siftqual.uvm_env.agents.dog_items.GreyOpItem` the grey agent's
driver performed arrives here in input order.  The predictor keeps the input
side of sift_core_tb's rules (dog_pyramid's, which it sits behind, and the
testbench's frame metadata: ``frame_count`` counts ``s_sof_i`` since reset, the
block id is one more, the flags come with a frame's last pixel):

* a frame op opens a frame (its SOF); a frame still open then is abandoned by
  that ``s_sof_i`` (REQ-DOG-6): the core is flushed and the frame's stream ends
  with an EOF flagged KP_OVERFLOW (dut/sift/README.md, "Errors");
* pixels without ``s_sof_i`` continue the open frame, and are dropped with none;
* a frame is complete at its W*H-th pixel: the model's whole stream of it
  (:func:`~siftqual.model.keypoint_stream.keypoint_stream` with the build's
  engines, REQ-KP-1..7, REQ-ORI, REQ-DESC, REQ-REC; SOF, the records in REQ-KP-6
  order with their scores, EOF with the flags and KP_OVERFLOW when the credit
  rule dropped any, REQ-KPS-1/4) goes out on ``ap``;
* a reset cuts the open frame (no EOF, REQ-KPS-3) and starts a new epoch.

A cut frame is predicted as the model's stream of the frame completed with its
own remaining pixels: what the core sent of it must be that stream's SOF and
some of its records, in order.  The test-only fault ``corrupt_model`` (ConfigDB
``fault``, ``fault_frame``) flips q[:data:`FAULT_VALUE`] of the model's first
record of that frame: the scoreboard must report the model's own slip too.
"""

from __future__ import annotations

import numpy as np
from pyuvm import ConfigDB, uvm_analysis_port, uvm_subscriber

from siftqual.dut.sift.dv.sift_dv import EOF, KP, KP_OVERFLOW, SOF, Beat
from siftqual.model.keypoint_stream import keypoint_stream
from siftqual.model.match_core import eof_data, sof_data
from siftqual.uvm_env.agents.dog_items import GreyOp, GreyOpItem
from siftqual.uvm_env.agents.dv_base_agent import cfg_get
from siftqual.uvm_env.agents.sift_items import (
    COMPLETE,
    EARLY,
    RESET,
    ExpectedFrame,
    ExpectedFrameItem,
    KpFacts,
)
from siftqual.uvm_env.agents.sift_monitors import FAULT_VALUE


def expected_frame(
    grey: np.ndarray, frame_count: int, flags: int, contrast: int, engines: tuple[int, ...]
) -> ExpectedFrame:
    """The model's stream of one frame: SOF (``frame_count``, block id one more, flags 0
    as the core sends them, the sensor's rows), every record with its score and facts,
    EOF with ``flags`` and KP_OVERFLOW when the credit rule dropped any."""
    h, w = grey.shape
    ks = keypoint_stream(grey, contrast, w, h, engines)
    beats = [Beat(SOF, sof_data(frame_count, frame_count + 1, 0, h))]
    for rec, score in zip(ks.records, ks.det.score.tolist(), strict=True):
        beats.append(Beat(KP, int.from_bytes(bytes(rec), "big"), int(score)))
    over = KP_OVERFLOW if sum(ks.dropped) else 0
    beats.append(Beat(EOF, eof_data(flags | over)))
    d = ks.det
    facts = [
        KpFacts(int(i), int(r), int(c), int(t))
        for i, r, c, t in zip(d.layer, d.r, d.c, ks.theta, strict=True)
    ]
    return ExpectedFrame(beats, facts, dropped=[int(n) for n in ks.dropped])


class SiftPredictor(uvm_subscriber):
    """keypoint_stream in the analysis path; one epoch per reset."""

    def build_phase(self) -> None:
        self.ap = uvm_analysis_port("ap", self)
        db = ConfigDB()
        self.width, self.height = int(db.get(self, "", "width")), int(db.get(self, "", "height"))
        self.flags = int(db.get(self, "", "flags"))
        self.contrast = int(db.get(self, "", "contrast"))
        self.engines = tuple(db.get(self, "", "engines"))
        self.fault = str(cfg_get(self, "fault", ""))
        self.fault_frame = int(cfg_get(self, "fault_frame", 1))  # type: ignore[arg-type]
        self.epoch = 0
        self.eofs_due: list[int] = [0]  #: per epoch: frames whose stream ends with an EOF
        self.fates: list[list[str]] = [[]]  #: per epoch: each frame's fate
        self.frames = 0  #: frames predicted (all epochs)
        self.dropped_pixels = 0  #: pixels without s_sof_i outside a frame
        self._sofs = 0  #: s_sof_i of this epoch
        self._open: list[np.ndarray] = []
        self._open_n = 0
        self._op: GreyOp | None = None

    @property
    def expected(self) -> int:
        """EOFs due in the current epoch."""
        return self.eofs_due[self.epoch]

    def due(self, epoch: int) -> int:
        """EOFs due in ``epoch`` (so far)."""
        return self.eofs_due[epoch] if epoch < len(self.eofs_due) else 0

    def write(self, item: GreyOpItem) -> None:
        op = item.op
        size = self.width * self.height
        if op.kind == "frame":
            if op.grey.size != size:
                raise ValueError(f"{op}: {op.grey.shape} is not {self.height} x {self.width}")
            if self._open_n:
                self._close(EARLY)
            self._op, self._sofs = op, self._sofs + 1
            self._take(op.values())
        elif op.kind == "pixels":
            v = op.values()
            if not self._open_n:
                self.dropped_pixels += v.size
                return
            self.dropped_pixels += max(0, v.size - (size - self._open_n))
            self._take(v[: size - self._open_n])
        elif op.kind == "reset":
            if self._open_n:
                self._close(RESET)
            self.epoch, self._sofs = self.epoch + 1, 0
            self.eofs_due.append(0)
            self.fates.append([])

    def _take(self, values: np.ndarray) -> None:
        self._open.append(values)
        self._open_n += values.size
        if self._open_n >= self.width * self.height:
            self._close(COMPLETE)

    def _close(self, fate: str) -> None:
        """Predict the open frame with ``fate``; a cut one completed with its own rest."""
        assert self._op is not None
        own = self._op.grey.reshape(-1)
        grey = np.concatenate([*self._open, own[self._open_n :]]).reshape(self.height, self.width)
        self._open, self._open_n = [], 0
        index = self._sofs - 1
        exp = expected_frame(grey, index, self.flags, self.contrast, self.engines)
        exp.fate, exp.label = fate, self._op.label or f"frame {self.frames}"
        if self.fault == "corrupt_model" and self.frames == self.fault_frame and exp.facts:
            b = exp.beats[1]
            exp.beats[1] = Beat(b.kind, b.data ^ (1 << 13 * FAULT_VALUE), b.score)
        self.eofs_due[self.epoch] += fate != RESET
        self.fates[self.epoch].append(fate)
        self.frames += 1
        self.ap.write(ExpectedFrameItem("expected", exp, self.epoch, index))
