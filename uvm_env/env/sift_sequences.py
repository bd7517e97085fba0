"""Sequences of the keypoint core: grey source operations through the pyramid's grey agent.

sift_core_tb takes dog_pyramid's grey input, so the pyramid's sequences drive it
as they are (``dog_sequences``: :class:`PhotoSeq` photographs back to back,
:class:`PatternSeq` flat frames, which give no keypoint, a checkerboard,
impulses and noise, whose burst the credit rule drops, REQ-KP-7,
:class:`RandomIdleSeq` idle cycles between pixels, :class:`LongGapSeq` idle
gaps between frames and in the middle of one).  What the core adds:

* :class:`MarginSeq`: the detector bench's margin frame (spots on the first and
  last rows and columns each layer allows, REQ-KP-1, and a row of spots,
  REQ-KP-6) between photographs;
* :class:`ResetSeq`: resets in the middle of frames (each once the frames before
  have ended with their EOF, the transport's settle), with nothing open, clean
  frames after each (REQ-KPS-3);
* :class:`EarlySofSeq`: frames cut by the next frame's start at three quarters
  and at half of their pixels, each after the previous frame's stream is out
  (an early start flushes the core, and would cut a frame still being sent),
  complete frames after each (dut/sift/README.md, "Errors").
"""

from __future__ import annotations

import numpy as np

from siftqual.dut.sift.dv.sift_frames import margin_frame
from siftqual.uvm_env.agents.dog_items import GreyOp, Ops

from .dog_sequences import GreyOpsSeq, LongGapSeq, PatternSeq, PhotoSeq, RandomIdleSeq
from .dog_stimulus import DogStimulus, tail_cycles

__all__ = [
    "EarlySofSeq",
    "GreyOpsSeq",
    "LongGapSeq",
    "MarginSeq",
    "PatternSeq",
    "PhotoSeq",
    "RandomIdleSeq",
    "ResetSeq",
    "core_tail",
]

#: Quiet stream cycles a reset waits for after the epoch's last EOF due.
RESET_SETTLE = 64


def core_tail(width: int) -> int:
    """Cycles the keypoint stream may still run after a frame's last pixel: the
    pyramid's tail, then the engines' admitted work (at most five octave rows of
    the credit, REQ-KP-7) and the merger: as much again."""
    return 2 * tail_cycles(width)


class _StimSeq(GreyOpsSeq):
    def __init__(self, name: str, stim: DogStimulus) -> None:
        super().__init__(name)
        self.stim = stim


class MarginSeq(_StimSeq):
    """A photograph, the margin frame, a photograph, back to back."""

    def build(self) -> Ops:
        st = self.stim
        grey = margin_frame(st.w, st.h, np.random.default_rng(int(st.rng.integers(1 << 16))))
        return [st.photo_op(), GreyOp.frame(grey, "margin spots"), st.photo_op()]


class ResetSeq(_StimSeq):
    """A reset in the middle of the first frame; one half way into a frame after a
    complete one; one three rows before its end; a reset with nothing
    open; clean frames after each.  ``short``: only the second and its clean frame."""

    def __init__(self, name: str, stim: DogStimulus, short: bool = False) -> None:
        super().__init__(name, stim)
        self.short = short

    def build(self) -> Ops:
        st = self.stim
        w, h = st.w, st.h
        if self.short:
            half = st.photo_op(pixels=w * h // 2)
            return [half, GreyOp.reset(3, settle=RESET_SETTLE), st.photo_op()]
        return [
            st.photo_op(pixels=w * (h // 2) + 11),
            GreyOp.reset(4, settle=RESET_SETTLE),
            st.photo_op(),
            st.photo_op(pixels=w * h // 2),
            GreyOp.reset(3, settle=RESET_SETTLE),
            st.photo_op(),
            st.photo_op(pixels=w * (h - 3) + 1),
            GreyOp.reset(5, settle=RESET_SETTLE),
            st.photo_op(),
            GreyOp.reset(2, settle=RESET_SETTLE),
            st.photo_op(),
        ]


class EarlySofSeq(_StimSeq):
    """A photograph; then for each of ``cuts`` (fractions of a frame, three quarters
    and half by default), after the core's tail, a frame cut there by the next
    frame's start and that complete frame."""

    def __init__(self, name: str, stim: DogStimulus, cuts: tuple[float, ...] = (0.75, 0.5)) -> None:
        super().__init__(name, stim)
        self.cuts = cuts

    def build(self) -> Ops:
        st = self.stim
        size, gap = st.w * st.h, core_tail(st.w)
        ops = [st.photo_op()]
        for f in self.cuts:
            ops += [st.photo_op(pixels=int(size * f), gap=gap), st.photo_op()]
        return ops
