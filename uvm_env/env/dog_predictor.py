"""Predictor of the pyramid: the model's ``build_pyramid`` on every complete driven frame.

Every :class:`~siftqual.uvm_env.agents.dog_items.GreyOpItem` the grey agent's
driver performed arrives here in input order, and the predictor keeps the
input side of dog_pyramid's rules (its error reaction included):

* a frame op opens a frame with its pixels (``s_sof_i`` with the first); a frame
  still open then is abandoned by that ``s_sof_i`` (``err_sof_o`` is due);
* pixels without ``s_sof_i`` continue the open frame; with none open (after a
  frame's last pixel, after reset) they are dropped;
* a frame is complete at its W*H-th pixel: :func:`~siftqual.model.pyramid.build_pyramid`
  on it (REQ-DOG-1..6) goes out on ``ap`` as an :class:`ExpectedPyramidItem`;
* a reset cuts the open frame (no further output, REQ-KPS-3) and starts a new
  epoch.  A reset without ``settle`` may also cut the outputs of the epoch's
  last complete frame, still in flight: that frame is marked ``may_cut``.

:attr:`DogPredictor.epochs` keeps each ended epoch's :class:`EpochInputs` for the
scoreboard.  The test-only fault ``corrupt_model`` (ConfigDB ``fault``,
``fault_frame``) adds 1 to G[2][4] at (3, 5) of that expected frame: the
scoreboard must report the model's own slip too.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pyuvm import ConfigDB, uvm_analysis_port, uvm_subscriber

from siftqual.model.pyramid import build_pyramid
from siftqual.uvm_env.agents.dog_items import ExpectedPyramidItem, GreyOpItem
from siftqual.uvm_env.agents.dog_monitors import FAULT_COL, FAULT_ROW
from siftqual.uvm_env.agents.dv_base_agent import cfg_get

#: An input frame's fate: complete (its layers are due), abandoned (at most a cut
#: raster prefix of each layer, never a complete one), or complete with its
#: outputs possibly cut by an unsettled reset.
COMPLETE, ABANDONED, MAY_CUT = "complete", "abandoned", "may_cut"


@dataclass
class EpochInputs:
    """The input frames of one epoch (the run between two resets), in order."""

    fates: list[str] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    sof_abandoned: int = 0  #: frames abandoned by an early s_sof_i (err_sof_o pulses due)
    dropped_pixels: int = 0  #: pixels without s_sof_i outside a frame

    @property
    def complete(self) -> int:
        """Complete input frames (an expected pyramid each)."""
        return sum(f != ABANDONED for f in self.fates)


class DogPredictor(uvm_subscriber):
    """build_pyramid in the analysis path; one epoch per reset."""

    def build_phase(self) -> None:
        self.ap = uvm_analysis_port("ap", self)
        self.width = int(ConfigDB().get(self, "", "width"))
        self.height = int(ConfigDB().get(self, "", "height"))
        self.fault = str(cfg_get(self, "fault", ""))
        self.fault_frame = int(cfg_get(self, "fault_frame", 1))  # type: ignore[arg-type]
        self.epoch = 0
        self.inputs = EpochInputs()
        self.epochs: list[EpochInputs] = []
        self.frame_ops = 0  #: frame ops seen (each one s_sof_i)
        self.abandoning: list[int] = []  #: the frame ops whose s_sof_i abandoned a frame
        self.published = 0
        self._open: list[np.ndarray] = []
        self._open_n = 0
        self._label = ""

    @property
    def expected(self) -> int:
        """Complete frames expected in the current epoch."""
        return self.inputs.complete

    def write(self, item: GreyOpItem) -> None:
        op = item.op
        size = self.width * self.height
        if op.kind == "frame":
            if op.grey.size != size:
                raise ValueError(f"{op}: {op.grey.shape} is not {self.height} x {self.width}")
            if self._open_n:
                self._abandon()
                self.inputs.sof_abandoned += 1
                self.abandoning.append(self.frame_ops)
            self.frame_ops += 1
            self._label = op.label or f"frame {self.frame_ops - 1}"
            self._take(op.values())
        elif op.kind == "pixels":
            v = op.values()
            if not self._open_n:
                self.inputs.dropped_pixels += v.size
                return
            room = size - self._open_n
            self.inputs.dropped_pixels += max(0, v.size - room)
            self._take(v[:room])
        elif op.kind == "reset":
            if self._open_n:
                self._abandon()
            fates = self.inputs.fates
            if op.settle == 0 and COMPLETE in fates:
                # Only the last complete frame's tail can still be in flight: the
                # streams deliver frames back to back, a frame's tail is shorter
                # than a frame.
                fates[len(fates) - 1 - fates[::-1].index(COMPLETE)] = MAY_CUT
            self.epochs.append(self.inputs)
            self.inputs = EpochInputs()
            self.epoch += 1

    def _abandon(self) -> None:
        self.inputs.fates.append(ABANDONED)
        self.inputs.labels.append(self._label)
        self._open, self._open_n = [], 0

    def _take(self, values: np.ndarray) -> None:
        self._open.append(values)
        self._open_n += values.size
        if self._open_n < self.width * self.height:
            return
        grey = np.concatenate(self._open).reshape(self.height, self.width)
        self._open, self._open_n = [], 0
        octaves = build_pyramid(grey)
        if self.fault == "corrupt_model" and self.published == self.fault_frame:
            octaves[2].gauss[4][FAULT_ROW, FAULT_COL] += 1
        index = self.inputs.complete
        self.inputs.fates.append(COMPLETE)
        self.inputs.labels.append(self._label)
        self.ap.write(ExpectedPyramidItem("expected", octaves, self.epoch, index, self._label))
        self.published += 1

    def current(self) -> EpochInputs:
        """The running epoch's inputs, the frame still open counted as abandoned (its
        outputs are a cut prefix at most: the collector's flush closes them cut)."""
        if not self._open_n:
            return self.inputs
        return EpochInputs(
            [*self.inputs.fates, ABANDONED],
            [*self.inputs.labels, self._label],
            self.inputs.sof_abandoned,
            self.inputs.dropped_pixels,
        )
