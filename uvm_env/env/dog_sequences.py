"""Sequences of the pyramid: grey source operations through the grey agent.

Every sequence is a list of :class:`~siftqual.uvm_env.agents.dog_items.GreyOp`
built from a :class:`~.dog_stimulus.DogStimulus` (the test's frame size,
seeded generator and photograph order) and sent item by item; the driver
queues each on the grey source without waiting, so frames with no gap leave
back to back.

* :class:`PhotoSeq`: photographs, optionally with a gap and idle cycles.
* :class:`PatternSeq`: flat black and white, checkerboard, impulses, noise.
* :class:`LongGapSeq`: long idle gaps between frames and in the middle of one.
* :class:`RandomIdleSeq`: frames with seeded idle cycles between their pixels.
* :class:`EarlySofSeq`: frames abandoned by an early ``s_sof_i`` in every position,
  and pixels outside any frame.
* :class:`ResetMidFrameSeq`: resets in the middle of frames, in a frame's tail,
  with nothing open, then clean frames.
* :class:`MixSeq`: a seeded mix of all of it.
"""

from __future__ import annotations

from collections.abc import Sequence

from siftqual.uvm_env.agents.dog_items import GreyOp, GreyOpItem, Ops

from .dog_stimulus import DogStimulus, patterns
from .dv_base_seq import OpsSeq


class GreyOpsSeq(OpsSeq):
    """Sends prepared grey operations; subclasses build them in :meth:`build`."""

    item_type = GreyOpItem
    item_name = "grey_op"

    def __init__(self, name: str = "grey_ops", ops: Ops | None = None) -> None:
        super().__init__(name, ops)


class _StimSeq(GreyOpsSeq):
    def __init__(self, name: str, stim: DogStimulus) -> None:
        super().__init__(name)
        self.stim = stim


class PhotoSeq(_StimSeq):
    """``n`` photographs, ``gap`` idle cycles before each, ``idle_percent`` inside."""

    def __init__(
        self, name: str, stim: DogStimulus, n: int = 5, gap: int = 0, idle_percent: int = 0
    ) -> None:
        super().__init__(name, stim)
        self.n, self.gap, self.idle_percent = n, gap, idle_percent

    def build(self) -> Ops:
        return [
            self.stim.photo_op(gap=self.gap, idle_percent=self.idle_percent) for _ in range(self.n)
        ]


class PatternSeq(_StimSeq):
    """Flat 0 and 255, checkerboard, impulses and noise, back to back."""

    def build(self) -> Ops:
        st = self.stim
        return [GreyOp.frame(g, label) for label, g in patterns(st.w, st.h, st.rng)]


class LongGapSeq(_StimSeq):
    """A frame; a frame's worth of idle; a frame with a gap of half a frame before it;
    a frame paused for a frame's worth in its middle (its rest comes as pixels
    without ``s_sof_i``: it is still the same frame); a frame right after it.  Every
    gap is longer than a frame's tail (:func:`~.dog_stimulus.tail_cycles` bounds it;
    some 24 rows at 128 x 64): the pipeline runs dry in each."""

    def build(self) -> Ops:
        st = self.stim
        size = st.w * st.h
        half = st.w * (st.h // 2) + 5
        name, grey = st.photo()
        return [
            st.photo_op(),
            GreyOp.idle(size),
            st.photo_op(gap=size // 2),
            GreyOp.frame(grey, f"{name} paused in row {st.h // 2}", pixels=half),
            GreyOp.idle(size),
            GreyOp.stray(grey.reshape(-1)[half:], f"the rest of {name}"),
            st.photo_op(),
        ]


class RandomIdleSeq(_StimSeq):
    """A photograph at each of ``percents`` % seeded idle cycles between pixels."""

    def __init__(self, name: str, stim: DogStimulus, percents: Sequence[int]) -> None:
        super().__init__(name, stim)
        self.percents = tuple(percents)

    def build(self) -> Ops:
        return [self.stim.photo_op(idle_percent=p) for p in self.percents]


class EarlySofSeq(_StimSeq):
    """Frames abandoned by the next ``s_sof_i``: at their second pixel right after a
    complete frame (in its tail, which must still come out whole), right after pixel
    (2, 2), in row 0, in mid-frame with idle input, one pixel before the end (the
    tail never starts), two in a row; and pixels without ``s_sof_i`` after a complete
    frame (dropped).  Each abandoned frame is followed by a complete one."""

    def build(self) -> Ops:
        st = self.stim
        w, h = st.w, st.h
        cuts = [
            ("at its second pixel", 2, 0),
            ("after (2, 2)", 2 * w + 3, 0),
            ("in row 0", w // 2, 0),
            ("in mid-frame, 20 % idle", w * (h // 2) + 37, 20),
            ("one pixel before the end", w * h - 1, 0),
        ]
        ops: Ops = [st.photo_op()]
        for label, n, idle in cuts:
            ops.append(GreyOp.frame(st.noise(), f"noise cut {label}", pixels=n, idle_percent=idle))
            ops.append(st.photo_op())
        ops += [
            GreyOp.frame(st.noise(), "noise cut after 100 px", pixels=100),
            GreyOp.frame(st.noise(), "noise cut in row 5, right after a cut", pixels=5 * w + 9),
            st.photo_op(),
            GreyOp.stray(st.noise()[:3].reshape(-1), "three rows after a complete frame"),
            st.photo_op(),
        ]
        return ops


class ResetMidFrameSeq(_StimSeq):
    """A reset in the middle of the first frame; one two rows into a frame while the
    previous frame's tail is still in flight (the reset waits for the outputs, so
    it cuts only the open frame: the next frame has no vertical sum yet); one at
    once three rows and a pixel into a frame (its first vertical sum is in the
    horizontal pass of G[0][0], where the previous frame's last values then wait
    for the next sums: the reset may cut that frame too); one at once two rows into
    a frame (the previous frame's tail may be cut); pixels without ``s_sof_i``
    after it (dropped); clean frames after each; a reset with nothing open."""

    def build(self) -> Ops:
        st = self.stim
        w, h = st.w, st.h
        ops: Ops = [
            st.photo_op(pixels=w * (h // 2) + 11),
            GreyOp.reset(4),
            st.photo_op(),
            st.photo_op(pixels=w * 2 + 5),
            GreyOp.reset(3),
            st.photo_op(),
            st.photo_op(pixels=w * 3 + 1),
            GreyOp.reset(3, settle=0),
            st.photo_op(),
            st.photo_op(pixels=w * 2),
            GreyOp.reset(5, settle=0),
            GreyOp.stray(st.noise()[:2].reshape(-1), "two rows after reset"),
            st.photo_op(),
            st.photo_op(),
            GreyOp.reset(2),
            st.photo_op(),
        ]
        return ops


class MixSeq(_StimSeq):
    """``n`` seeded operations: photographs and noise, whole or cut at random, with
    random gaps and idle settings, resets (settled or not) and stray pixels; then a
    complete photograph."""

    def __init__(self, name: str, stim: DogStimulus, n: int = 24) -> None:
        super().__init__(name, stim)
        self.n = n

    def build(self) -> Ops:
        st, rng = self.stim, self.stim.rng
        size = st.w * st.h
        ops: Ops = []
        closed = True  # no frame open: nothing of a next frame can hold a tail back
        for _ in range(self.n):
            r = rng.random()
            if r < 0.08:
                # With a frame open the previous frame's last values may wait for its
                # next pixels (ResetMidFrameSeq): such a reset goes at once, allowed to
                # cut them; with none open it may wait for the outputs.
                settle = int(rng.choice([0, 32])) if closed else 0
                ops.append(GreyOp.reset(int(rng.integers(1, 6)), settle=settle))
                closed = True
                continue
            if r < 0.14:
                ops.append(GreyOp.stray(st.noise().reshape(-1)[: int(rng.integers(1, 3 * st.w))]))
                closed = False  # it may continue an open frame
                continue
            label, grey = st.photo() if rng.random() < 0.7 else ("noise", st.noise())
            cut = rng.random() < 0.25
            pixels = int(rng.integers(1, size)) if cut else size
            gap = int(rng.choice([0, 0, 1, 7, st.w, size]))
            idle = int(rng.choice([0, 0, 0, 5, 30]))
            ops.append(GreyOp.frame(grey, label, pixels=pixels, gap=gap, idle_percent=idle))
            closed = not cut
        # A complete frame last: a cut frame's pixels can hold the previous frame's last
        # values back (ResetMidFrameSeq) until more input comes.
        ops.append(st.photo_op())
        return ops
