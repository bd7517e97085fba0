"""Transactions of the pyramid's environment (dog_pyramid, SPEC section 4).

* :class:`GreyOp` / :class:`GreyOpItem`: one operation of the grey source, in
  input order: a grey frame (whole, or cut after its first ``pixels`` pixels so
  that the next ``s_sof_i`` abandons it), pixels without ``s_sof_i`` (they
  continue an open frame or are dropped), idle cycles, or a reset.  The grey
  agent's driver performs them; its analysis port hands the same items to the
  predictor.
* :class:`LayerFrameItem`: one frame of one of the 24 layer streams as the layer
  monitor saw it leave the DUT (complete, or cut by a new frame, a reset or the
  end of the run), with every value the stream delivered off its raster
  position; never one value.
* :class:`ExpectedPyramidItem`: the model's pyramid of one complete input frame
  (the predictor's output).
* :class:`ErrSofItem`: one cycle of ``err_sof_o`` (a frame abandoned).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from siftqual.dut.dog.dv.dog_harness import LayerFrame, OrderError
from siftqual.model.pyramid import Octave

from .dv_base_items import EpochItem, OpItem


def _check_idle(percent: int) -> None:
    if not 0 <= percent <= 95:  # 100 would never drive the pixel
        raise ValueError(f"idle_percent {percent} is not in 0..95")


@dataclass(frozen=True, eq=False)
class GreyOp:
    """One grey source operation (see the module doc).

    ``kind``: ``"frame"`` (``grey`` (H, W) uint8; ``pixels`` of it in raster order
    are driven, all of them by default, the first with ``s_sof_i``; ``gap`` idle
    cycles before it; ``idle_percent``: before each later pixel, idle cycles while
    a seeded draw falls below it), ``"pixels"`` (``grey`` flat, driven without
    ``s_sof_i``, with ``idle_percent`` as for a frame), ``"idle"`` (``cycles``) or
    ``"reset"`` (``rst_ni`` low for ``cycles``, once the outputs have been quiet
    for ``settle`` cycles with the input idle; ``settle`` 0: at once).
    """

    kind: str
    grey: np.ndarray = field(default_factory=lambda: np.zeros(0, np.uint8))
    pixels: int = -1
    gap: int = 0
    idle_percent: int = 0
    cycles: int = 0
    settle: int = 0
    label: str = ""

    @staticmethod
    def frame(
        grey: np.ndarray, label: str = "", pixels: int = -1, gap: int = 0, idle_percent: int = 0
    ) -> GreyOp:
        """A frame; ``pixels`` < H*W cuts it (its rest is never driven)."""
        g = np.ascontiguousarray(grey, np.uint8)
        n = g.size if pixels < 0 else int(pixels)
        if not 0 < n <= g.size:
            raise ValueError(f"a frame drives 1..{g.size} pixels, not {n}")
        _check_idle(idle_percent)
        return GreyOp("frame", g, n, int(gap), int(idle_percent), label=label)

    @staticmethod
    def stray(values: np.ndarray, label: str = "", idle_percent: int = 0) -> GreyOp:
        """Pixels without ``s_sof_i``: the rest of an open frame, or dropped."""
        v = np.ascontiguousarray(values, np.uint8).reshape(-1)
        if not v.size:
            raise ValueError("at least one pixel")
        _check_idle(idle_percent)
        return GreyOp("pixels", v, v.size, idle_percent=int(idle_percent), label=label)

    @staticmethod
    def idle(cycles: int) -> GreyOp:
        """``cycles`` clocks without a pixel."""
        return GreyOp("idle", cycles=max(1, int(cycles)))

    @staticmethod
    def reset(cycles: int = 4, settle: int = 32) -> GreyOp:
        """A reset of ``cycles`` clocks after ``settle`` quiet output cycles."""
        return GreyOp("reset", cycles=max(1, int(cycles)), settle=max(0, int(settle)))

    @property
    def cut(self) -> bool:
        """A frame driven short of its last pixel."""
        return self.kind == "frame" and self.pixels < self.grey.size

    def values(self) -> np.ndarray:
        """The pixels driven, in order (flat)."""
        return self.grey.reshape(-1)[: max(0, self.pixels)]

    def __str__(self) -> str:
        what = f" {self.label}" if self.label else ""
        if self.kind == "frame":
            part = f" cut after {self.pixels} px" if self.cut else ""
            idle = f" {self.idle_percent} % idle" if self.idle_percent else ""
            gap = f" after {self.gap} idle" if self.gap else ""
            return f"frame{what}{part}{idle}{gap}"
        if self.kind == "pixels":
            return f"{self.pixels} pixels without sof{what}"
        if self.kind == "idle":
            return f"idle {self.cycles}"
        return f"reset {self.cycles} cycles (settle {self.settle})"


Ops = list[GreyOp]


class GreyOpItem(OpItem):
    """One :class:`GreyOp` through the grey agent's sequencer."""

    def __init__(self, name: str = "grey_op", op: GreyOp | None = None) -> None:
        super().__init__(name, op if op is not None else GreyOp.idle(1))


class LayerFrameItem(EpochItem):
    """One frame of stream (``octave``, ``layer``): G[k][layer] and, for layer >= 1,
    D[k][layer-1] in raster order (``frame``); ``complete`` when it holds all
    W_k*H_k values; ``order_errors``: the values of this stream the monitor saw at
    another position than the next one since the previous frame (not taken in);
    ``epoch`` counts the resets before it, ``index`` the stream's frames before it
    in the epoch."""

    def __init__(
        self,
        name: str = "layer_frame",
        frame: LayerFrame | None = None,
        complete: bool = False,
        order_errors: list[OrderError] | None = None,
        epoch: int = 0,
        index: int = 0,
    ) -> None:
        super().__init__(name, epoch, index)
        self.frame = frame if frame is not None else LayerFrame(0, 0, 0, 0, np.zeros(0), None)
        self.complete = complete
        self.order_errors = list(order_errors or [])

    @property
    def stream(self) -> tuple[int, int]:
        """(octave, layer)."""
        return self.frame.octave, self.frame.layer

    def __str__(self) -> str:
        f = self.frame
        state = "complete" if self.complete else "cut"
        return (
            f"G[{f.octave}][{f.layer}] frame {self.index} of epoch {self.epoch}: "
            f"{f.gauss.size} values ({state}), cycles {f.first}..{f.last}"
        )


class ExpectedPyramidItem(EpochItem):
    """The model's pyramid of a complete input frame: ``index`` counts the complete
    frames before it in ``epoch``; ``label`` names the frame."""

    def __init__(
        self,
        name: str = "expected",
        octaves: list[Octave] | None = None,
        epoch: int = 0,
        index: int = 0,
        label: str = "",
    ) -> None:
        super().__init__(name, epoch, index)
        self.octaves = list(octaves or [])
        self.label = label


class ErrSofItem(EpochItem):
    """A cycle ``err_sof_o`` was high (a frame was abandoned by an early ``s_sof_i``)."""

    def __init__(self, name: str = "err_sof", epoch: int = 0, cycle: int = 0) -> None:
        super().__init__(name, epoch)
        self.cycle = cycle

    def __str__(self) -> str:
        return f"err_sof_o in cycle {self.cycle} of epoch {self.epoch}"
