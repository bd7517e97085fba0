"""Scoreboard of the pyramid: every layer of every complete frame bit-exact, nothing else.

Per epoch (the run between two resets) the layer frames the monitor saw are
lined up, stream by stream, with the epoch's input frames
(:class:`~.dog_predictor.EpochInputs`): a complete input frame must give one
complete frame on each of the 24 streams, an abandoned one at most a cut
prefix (REQ-KPS-3 and dog_pyramid's early-sof rule: never a complete frame), in
order, nothing more (:func:`align`).  Then every layer,
G[k][0..5] and D[k][0..4] of each octave in SPEC order, is compared with the
model's (REQ-DOG-1..6).  The first difference names the frame, the octave and
layer, the row and column and both values (the message format of
dut/dog/dv/dog_compare.py); a value off its raster position, a missing, cut
or extra frame, and an ``err_sof_o`` count other than the frames abandoned by
an early ``s_sof_i`` fail the test too.  The verdict is given in check_phase.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np
from pyuvm import ConfigDB

from siftqual.dut.dog.dv.dog_compare import layer_names
from siftqual.dut.dog.dv.dog_harness import LayerFrame
from siftqual.uvm_env.agents.dog_items import ErrSofItem, ExpectedPyramidItem, LayerFrameItem

from .dog_predictor import ABANDONED, COMPLETE, DogPredictor, EpochInputs
from .dv_base_scoreboard import BlockScoreboard

Stream = tuple[int, int]


def _tag(s: Stream) -> str:
    k, i = s
    return f"G[{k}][{i}]" + (f" (with D[{k}][{i - 1}])" if i else "")


def align(
    s: Stream, fates: list[str], frames: list[LayerFrameItem], size: int
) -> tuple[dict[int, LayerFrame], str | None]:
    """Stream ``s``'s frames matched to the epoch's input frames ``fates``: {index of
    the complete input frame: its layer frame}, and the first violation or None."""
    out: dict[int, LayerFrame] = {}
    j = n = 0
    for fate in fates:
        nxt = frames[j] if j < len(frames) else None
        if fate == ABANDONED:
            if nxt is not None and not nxt.complete:
                j += 1  # the abandoned frame's values in flight
            continue
        if nxt is None and fate == COMPLETE:
            return out, f"frame {n} {_tag(s)}: missing ({len(frames)} frame(s) out)"
        if nxt is not None:
            if nxt.complete:
                out[n] = nxt.frame
            elif fate == COMPLETE:
                return (
                    out,
                    f"frame {n} {_tag(s)}: cut after {nxt.frame.gauss.size} of {size} values",
                )
            j += 1
        n += 1
    if j < len(frames):
        return out, (
            f"{_tag(s)}: {len(frames) - j} frame(s) more than the {len(fates)} input frame(s) "
            f"({n} complete) could give; the first: {frames[j]}"
        )
    return out, None


def compare_epoch(
    inputs: EpochInputs,
    expected: list[ExpectedPyramidItem],
    frames: list[LayerFrameItem],
    errs: list[ErrSofItem],
    width: int,
    height: int,
) -> tuple[str | None, int]:
    """The first difference of one epoch (or None) and the layers found equal."""
    off = [e for f in frames for e in f.order_errors]
    if off:
        e = off[0]
        where = (
            f"row {e.expected_row} col {e.expected_col}"
            if e.expected_row >= 0
            else "none (the frame was full)"
        )
        return (
            f"{_tag((e.octave, e.layer))}: a value at row {e.row} col {e.col} in cycle "
            f"{e.period}, expected {where} ({len(off)} value(s) off their raster position recorded)"
        ), 0
    by_stream: dict[Stream, list[LayerFrameItem]] = defaultdict(list)
    for f in sorted(frames, key=lambda f: f.index):
        if f.frame.gauss.size:
            by_stream[f.stream].append(f)
    matched: dict[Stream, dict[int, LayerFrame]] = {}
    for k, i in sorted({(k, i) for _, k, i in layer_names()} | set(by_stream)):
        size = (width >> k) * (height >> k)
        matched[(k, i)], diff = align((k, i), inputs.fates, by_stream[(k, i)], size)
        if diff:
            return diff, 0
    equal = 0
    for n, exp in enumerate(expected):
        name = f"frame {n} ('{exp.label}')"
        for kind, k, i in layer_names():
            f = matched[(k, i if kind == "gauss" else i + 1)].get(n)
            if f is None:
                continue  # an unsettled reset cut it (align allowed only that)
            want = (exp.octaves[k].gauss if kind == "gauss" else exp.octaves[k].dog)[i]
            values = f.gauss if kind == "gauss" else f.dog
            got = np.asarray(values).reshape(want.shape)
            bad = np.argwhere(got != want)
            if bad.size:
                y, x = (int(v) for v in bad[0])
                return (
                    f"{name} {'G' if kind == 'gauss' else 'D'}[{k}][{i}] row {y} col {x}: "
                    f"RTL {int(got[y, x])}, model {int(want[y, x])} ({len(bad)} values differ)"
                ), equal
            equal += 1
    if len(errs) != inputs.sof_abandoned:
        cycles = [e.cycle for e in errs[:8]]
        return (
            f"err_sof_o high in {len(errs)} cycle(s) {cycles}, "
            f"{inputs.sof_abandoned} frame(s) abandoned by an early s_sof_i"
        ), equal
    return None, equal


class DogScoreboard(BlockScoreboard):
    """Expected pyramids from the predictor; layer frames and err_sof_o pulses from the
    monitors."""

    block = "dog"
    inputs = ("exp", "layer", "err")

    def build_phase(self) -> None:
        super().build_phase()
        self.width = int(ConfigDB().get(self, "", "width"))
        self.height = int(ConfigDB().get(self, "", "height"))
        self.predictor: DogPredictor | None = None  # set by the env
        self.layers: list[LayerFrameItem] = []  #: every layer frame seen (for the tests)
        self.errs: list[ErrSofItem] = []  #: every err_sof_o cycle seen
        self.epochs = self.expected = 0

    def compare(self, got: dict[str, list]) -> list[str]:
        assert self.predictor is not None
        exp: list[ExpectedPyramidItem] = got["exp"]
        self.layers, self.errs = got["layer"], got["err"]
        ends = [*self.predictor.epochs, self.predictor.current()]
        self.epochs, self.expected = len(ends), len(exp)

        def epoch(e: int, inputs: EpochInputs) -> str | None:
            diff, equal = compare_epoch(
                inputs,
                [x for x in exp if x.epoch == e],
                [x for x in self.layers if x.epoch == e],
                [x for x in self.errs if x.epoch == e],
                self.width,
                self.height,
            )
            self.compared += equal  # layers
            return diff

        errors = self.by_epoch(ends, epoch)
        return errors + self.late([*self.layers, *self.errs], len(ends), "output(s)")

    def summary(self) -> str:
        return (
            f"{self.compared} layers of {self.expected} frames bit-exact in "
            f"{self.epochs} epoch(s); {len(self.layers)} layer frames seen"
        )
