"""The keypoint core's judgement of one injection, at keypoint level (REQ-FI-4).

The core's output is the keypoint stream of REQ-KPS-1: per frame a SOF
(frame count, block id), its records (REQ-REC: position, octave,
orientation, polarity, the 17 x 8 descriptor; with a score) and an EOF with
the frame's flags, ``KP_OVERFLOW`` when the credit rule dropped keypoints
or a window was lost; beside it the status counters ``dropped_o``,
``lost_o`` and ``det_overflow_o`` per octave.  The harness
(harness/fi_sift_tb.cpp) gives every beat with the counters at its cycle.
:func:`effect` splits both streams into frames, pairs them in order and
names the effect; :func:`classify` maps it to the outcome classes of
siftqual/ground/outcomes.py, first rule that applies:

===========  ==============================================  ======================
effect       what the run delivered                          outcome
===========  ==============================================  ======================
``crash``    the child died (a signal)                       crash
``hang``     no end within the bound (REQ-FI-4)              hang
``stream``   SOF/EOF structure wrong: a frame lost, extra,   sdc
             unterminated, a beat outside a frame, or a
             SOF's frame count or block id wrong
``records``  records lost, extra or changed (same position,  sdc
             another orientation, descriptor or score), or
             an EOF's flags wrong, in a frame not flagged
``flagged``  every differing frame is flagged: its EOF       detected_uncorrectable
             gained ``KP_OVERFLOW``; or only counters
             differ
``none``     every beat and counter as the golden run's      masked (final state
                                                             equal) or latent
===========  ==============================================  ======================

Why: ``KP_OVERFLOW`` and the counters are how the core reports that a
frame's keypoints are incomplete (REQ-KP-7); a consumer that reads them
knows the frame is bad, as the pyramid's ``err_sof_o`` (REQ-FI-9) and the
front end's flags (REQ-FI-8) say so of theirs.  A record that changed, or
one lost or gained in a frame the upset did not flag, reaches the matcher as
a good one: a frame that the golden run flags already (the credit rule
dropped keypoints of it) tells the consumer nothing new, and counters that
step otherwise than the golden run's look to it like any others, so neither
makes a differing frame detected.  Counters alone differing (no beat) is a
status register the consumer reads wrong: detected_uncorrectable, the core's
report being wrong rather than its records.
A record is named by (octave, x, y, second orientation): the same name with
other data is ``changed``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from siftqual.fault_injection.blocks.sift_results import SiftRaw, beat_data
from siftqual.fault_injection.classify import ending, outcome_of
from siftqual.ground.outcomes import Outcome

#: Effects, in the order of the rules above.
EFFECTS = ("crash", "hang", "stream", "records", "flagged", "none")
#: Beat kinds (REQ-KPS-1) and the EOF flag of an incomplete frame (REQ-RX-14 bit 5).
KP, SOF, EOF = 0, 1, 2
KP_OVERFLOW = 1 << 5

_OUTCOME = {
    "stream": Outcome.SDC,
    "records": Outcome.SDC,
    "flagged": Outcome.DETECTED_UNCORRECTABLE,
}

#: A record's name: (octave, x, y, second orientation); its value: (data, score).
Key = tuple[int, int, int, int]


def record_key(data: int) -> Key:
    """The name of a record: its octave, position and second-orientation bit (REQ-REC)."""
    return (data >> 1790 & 3, data >> 1768 & 0x7FF, data >> 1779 & 0x7FF, data >> 1799 & 1)


@dataclass
class Frame:
    """One frame of a keypoint stream: SOF data, records, EOF data and counters."""

    sof: int
    records: dict[Key, tuple[int, int]]
    eof: int | None = None  #: None: the frame never ended
    status: tuple[int, ...] = ()  #: the counters at its EOF


def frames(beats: np.ndarray) -> tuple[list[Frame], bool]:
    """The frames of a stream, and whether its SOF/EOF structure is sound (every
    record inside a frame, every frame ended, no SOF inside a frame)."""
    out: list[Frame] = []
    sound, open_ = True, False
    for b in beats:
        kind, data = int(b["kind"]), beat_data(b)
        if kind == SOF:
            sound = sound and not open_
            out.append(Frame(data, {}))
            open_ = True
        elif kind == KP and open_:
            out[-1].records[record_key(data)] = (data, int(b["score"]))
        elif kind == EOF and open_:
            out[-1].eof, out[-1].status = data & 0xFFFF, tuple(int(x) for x in b["status"])
            open_ = False
        else:
            sound = False  # a record or an EOF outside a frame, or another kind
    return out, sound and not open_


@dataclass(frozen=True)
class SiftEffect:
    """What one injection did to the keypoint stream and the counters."""

    name: str  #: one of :data:`EFFECTS`
    frames: int = 0  #: bit j: frame j differs
    flagged: int = 0  #: bit j: frame j is flagged (KP_OVERFLOW gained, a counter moved)
    golden: int = 0  #: golden records of the differing frames
    lost: int = 0
    extra: int = 0
    changed: int = 0
    octaves: int = 0  #: bit k: a record of octave k lost, extra or changed
    counters: bool = False  #: some counter differs (at an EOF or at the end)


def _compare(want: Frame, got: Frame) -> tuple[int, int, int, int]:
    """(lost, extra, changed, octave mask) of one frame's records."""
    lost = want.records.keys() - got.records.keys()
    extra = got.records.keys() - want.records.keys()
    changed = {
        k for k in want.records.keys() & got.records.keys() if want.records[k] != got.records[k]
    }
    octaves = 0
    for k in lost | extra | changed:
        octaves |= 1 << k[0]
    return len(lost), len(extra), len(changed), octaves


def _moves(fs: list[Frame]) -> list[tuple[int, ...]]:
    """What each frame added to the counters (they count since reset): a counter moved
    in frame j when its step over frame j is not the golden run's."""
    prev = (0,) * 12
    out = []
    for f in fs:
        out.append(tuple(a - b for a, b in zip(f.status, prev, strict=True)))
        prev = f.status
    return out


def effect(raw: SiftRaw, golden_beats: np.ndarray, golden_final: Sequence[int]) -> SiftEffect:
    """The effect of ``raw`` against the golden run's beats and final counters."""
    end = ending(raw.status)
    if end:
        return SiftEffect(end)
    if raw.out_eq or raw.beats is None:
        return SiftEffect("none")
    want, _ = frames(golden_beats)
    got, sound = frames(raw.beats)
    counters = tuple(raw.final) != tuple(golden_final)
    if (
        not sound
        or len(got) != len(want)
        or any(g.sof != w.sof for g, w in zip(got, want, strict=True))
    ):
        return SiftEffect("stream", counters=counters)
    diff = flagged = golden = lost = extra = changed = octaves = 0
    moves_w, moves_g = _moves(want), _moves(got)
    for j, (w, g) in enumerate(zip(want, got, strict=True)):
        n_lost, n_extra, n_changed, octs = _compare(w, g)
        assert w.eof is not None and g.eof is not None  # sound streams end every frame
        # Flagged by the upset only when its EOF gained KP_OVERFLOW: a frame the
        # golden run flags already tells the consumer nothing new, and counters
        # that step otherwise than the golden run's look to it like any others.
        if g.eof & ~w.eof == KP_OVERFLOW:
            flagged |= 1 << j
        counters = counters or moves_g[j] != moves_w[j]
        if n_lost or n_extra or n_changed or g.eof != w.eof:
            diff |= 1 << j
            golden += len(w.records)
            lost, extra, changed = lost + n_lost, extra + n_extra, changed + n_changed
            octaves |= octs
    detail = {"frames": diff, "flagged": flagged, "golden": golden, "lost": lost}
    detail.update(extra=extra, changed=changed, octaves=octaves, counters=counters)
    if diff & ~flagged:
        return SiftEffect("records", **detail)
    if diff or flagged or counters:
        return SiftEffect("flagged", **detail)
    return SiftEffect("none", **detail)


def classify(e: SiftEffect, state_eq: bool) -> Outcome:
    """The outcome class of an effect (REQ-FI-4 at keypoint level)."""
    return outcome_of(e.name, _OUTCOME, state_eq)
