"""Scoreboard of the keypoint core: the keypoint stream bit-exact with the model's, per epoch.

Per epoch (the run between two resets) the beats the monitor saw are walked
against the predictor's frames in input order (:func:`compare_epoch`):

* a complete frame gives exactly the model's beats: its SOF, every record with
  its score in REQ-KP-6 order, its EOF (REQ-KPS-1, REQ-KPS-4, REQ-KP-7);
* a frame abandoned by an early start gives the model's SOF, some of its
  records in their order, and an EOF flagged KP_OVERFLOW (dut/sift/README.md,
  "Errors"); one cut by a reset the SOF and some records, no EOF (REQ-KPS-3);
* nothing else: a beat after the last frame's is extra, and so is a beat of an
  epoch the model never saw (:meth:`~.dv_base_scoreboard.BlockScoreboard.late`).

The first difference names the frame, the keypoint (the model's column X and row
Y, octave, layer, orientation, first or second) and what differs: a record
field, the FIRST differing descriptor value q[j] with both values (decoded by
``siftqual.model.record.unpack``), the score, or a keypoint missing or extra.
Every frame checked (observed records with the model's facts) goes out on
``ap``: the coverage samples what the scoreboard saw.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pyuvm import uvm_analysis_port

from siftqual.dut.sift.dv.sift_dv import EOF, KP, KP_OVERFLOW, SOF, Beat
from siftqual.model.record import RECORD_BYTES, unpack
from siftqual.uvm_env.agents.sift_items import (
    COMPLETE,
    EARLY,
    KINDS,
    ExpectedFrameItem,
    KpBeatItem,
    KpFacts,
)

from .dv_base_scoreboard import BlockScoreboard


@dataclass
class CheckedFrame:
    """One frame as the scoreboard found it equal to the model: its fate, the records
    that came with the model's facts of each, its EOF's flags (None: no EOF)."""

    fate: str
    records: list[tuple[int, KpFacts]] = field(default_factory=list)
    eof_flags: int | None = None
    model_records: int = 0


def decode(data: int) -> dict[str, int | np.ndarray]:
    """The fields of one 1800-bit record (REQ-REC-1)."""
    r = unpack(np.frombuffer(data.to_bytes(RECORD_BYTES, "big"), np.uint8)[None, :])
    names = ("x", "y", "octave", "orient", "polarity", "flagged", "second")
    out: dict[str, int | np.ndarray] = {k: int(getattr(r, k)[0]) for k in names}
    out["desc"] = r.desc[0]
    return out


def keypoint(n: int, data: int, facts: KpFacts) -> str:
    """Keypoint ``n`` of a frame as the model has it: position, octave, layer, orientation."""
    f = decode(data)
    which = ", second orientation" if f["second"] else ""
    return (
        f"keypoint {n} (column X {f['x']}, row Y {f['y']}, octave {f['octave']}, layer "
        f"{facts.layer}, orientation {f['orient']} (theta {facts.theta}){which})"
    )


def observed(data: int) -> str:
    """A record the RTL sent, by its own fields (the model has no facts of it)."""
    f = decode(data)
    return (
        f"a record at column X {f['x']}, row Y {f['y']}, octave {f['octave']}, orientation "
        f"{f['orient']}"
    )


def record_difference(got: Beat, want: Beat) -> str:
    """What differs between two KP beats: fields, the first descriptor value, the score."""
    g, w = decode(got.data), decode(want.data)
    out = [f"{k} RTL {g[k]}, model {w[k]}" for k in g if k != "desc" and g[k] != w[k]]
    bad = np.nonzero(g["desc"] != w["desc"])[0]
    if bad.size:
        j = int(bad[0])
        out.append(
            f"first differing descriptor value q[{j}]: RTL {int(g['desc'][j])}, model "
            f"{int(w['desc'][j])} ({bad.size} values differ)"
        )
    if got.score != want.score:
        out.append(f"score RTL {got.score}, model {want.score}")
    return "; ".join(out) or "equal"


def _same(g: Beat, w: Beat) -> bool:
    return (g.kind, g.data, g.score) == (w.kind, w.data, w.score)


def _complete(
    name: str, exp: ExpectedFrameItem, beats: list[Beat], p: int, out: CheckedFrame
) -> tuple[int, str | None]:
    """Frame ``exp`` complete from beat ``p``: the next beat index, or the difference."""
    want, facts = exp.frame.beats, exp.frame.facts
    for i, w in enumerate(want):
        k = i - 1  # the keypoint's number in the frame
        what = keypoint(k, w.data, facts[k]) if w.kind == KP else KINDS[w.kind]
        if p >= len(beats):
            return p, f"{name}: {what} never came ({len(want) - i} beat(s) of the frame missing)"
        g = beats[p]
        if _same(g, w):
            if w.kind == KP:
                out.records.append((g.data, facts[k]))
            p += 1
            continue
        if w.kind == KP and g.kind == KP:
            if i + 1 < len(want) and _same(g, want[i + 1]):
                return p, f"{name}: {what} missing (the RTL sent the model's next one)"
            if p + 1 < len(beats) and _same(beats[p + 1], w):
                return p, f"{name}: an extra keypoint before {what}: {observed(g.data)}"
            return p, f"{name}: {what}: {record_difference(g, w)}"
        if g.kind != w.kind:
            return p, f"{name}: RTL {KINDS.get(g.kind, g.kind)} where the model has {what}"
        return p, f"{name}: {what} data RTL {g.data:#x}, model {w.data:#x}"
    out.eof_flags = want[-1].data & 0xFFFF
    return p, None


def _cut(
    name: str, exp: ExpectedFrameItem, beats: list[Beat], p: int, out: CheckedFrame
) -> tuple[int, str | None]:
    """Frame ``exp`` cut (early start or reset) from beat ``p``."""
    want, facts, fate = exp.frame.beats, exp.frame.facts, exp.frame.fate
    if p >= len(beats) or beats[p].kind != SOF:
        return p, None if fate != EARLY else f"{name}, cut by an early start: no SOF"
    if not _same(beats[p], want[0]):
        return p, f"{name}: SOF data RTL {beats[p].data:#x}, model {want[0].data:#x}"
    p += 1
    keys = [(b.data, b.score) for b in want[1:-1]]
    at = 0
    while p < len(beats) and beats[p].kind == KP:
        g = beats[p]
        if (g.data, g.score) not in keys[at:]:
            return p, f"{name}, cut ({fate}): {observed(g.data)} not among the model's next ones"
        at = keys.index((g.data, g.score), at) + 1
        out.records.append((g.data, facts[at - 1]))
        p += 1
    has_eof = p < len(beats) and beats[p].kind == EOF
    if fate == EARLY and not (has_eof and beats[p].data & KP_OVERFLOW):
        return p, f"{name}, cut by an early start: no EOF flagged KP_OVERFLOW after its records"
    if fate != EARLY and has_eof:
        return p, f"{name}, cut by a reset: an EOF came"
    if has_eof:
        out.eof_flags = beats[p].data & 0xFFFF
        p += 1
    return p, None


def compare_epoch(
    frames: list[ExpectedFrameItem], beats: list[KpBeatItem]
) -> tuple[str | None, list[CheckedFrame]]:
    """The first difference of one epoch (or None) and the frames found equal."""
    items = sorted(beats, key=lambda b: b.index)
    got = [b.beat for b in items]
    checked: list[CheckedFrame] = []
    p = 0
    for exp in sorted(frames, key=lambda e: e.index):
        name = f"frame {exp.index} ('{exp.frame.label}')"
        out = CheckedFrame(exp.frame.fate, model_records=len(exp.frame.records))
        check = _complete if exp.frame.fate == COMPLETE else _cut
        p, diff = check(name, exp, got, p, out)
        if diff:
            return diff, checked
        checked.append(out)
    if p < len(got):
        extra = f"{len(got) - p} beat(s) beyond the model's {len(frames)} frame(s)"
        return f"{extra}; the first: {items[p]}", checked
    return None, checked


class SiftScoreboard(BlockScoreboard):
    """Expected frames from the predictor; beats from the keypoint-stream monitor."""

    block = "sift"
    inputs = ("exp", "beat")

    def build_phase(self) -> None:
        super().build_phase()
        self.ap = uvm_analysis_port("ap", self)
        self.beats: list[KpBeatItem] = []  #: every beat seen (for the tests)
        self.checked: list[CheckedFrame] = []  #: every frame found equal
        self.epochs = self.expected = self.keypoints = 0

    def compare(self, got: dict[str, list]) -> list[str]:
        exp: list[ExpectedFrameItem] = got["exp"]
        self.beats = got["beat"]
        self.epochs, self.expected = self.predictor.epoch + 1, len(exp)

        def epoch(e: int, _: object) -> str | None:
            diff, checked = compare_epoch(
                [x for x in exp if x.epoch == e], [b for b in self.beats if b.epoch == e]
            )
            for c in checked:
                self.compared += 1
                self.keypoints += len(c.records)
                self.checked.append(c)
                self.ap.write(c)
            return diff

        errors = self.by_epoch(range(self.epochs), epoch)
        return errors + self.late(self.beats, self.epochs, "beat(s)")

    def summary(self) -> str:
        return (
            f"{self.compared} of {self.expected} frames and {self.keypoints} keypoints "
            f"bit-exact in {self.epochs} epoch(s); {len(self.beats)} beats seen"
        )
