"""dog_pyramid's checks: the monitor's records decoded, assigned to frames, compared.

REQ-DOG-1..5: every value of every Gaussian and DoG layer stream, with its
row and column, is compared with the model (``siftqual/model/pyramid.py``
``build_pyramid``).  A stream's values are cut into segments at each (0, 0)
and at each reset, and the segments are given to the input frames in order
(:func:`assign`): a complete frame takes one segment of W_k*H_k values; a
frame abandoned by an early ``s_sof_i`` takes at most one shorter segment
(the values already in flight; never a complete frame), none if it was cut
within its first ``R_INIT`` rows; the frame before a reset takes at most one
segment of any length.  Every value of a segment must be at the next raster
position and equal the model's value of its frame; a segment no frame takes
fails the test.  REQ-SYS-2: :func:`latencies` and :func:`no_overlap`.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from siftqual.dut.dog.dv.dog_dv import (
    COMPLETE,
    CUT,
    DW,
    GW,
    N_GAUSS,
    R_INIT,
    SILENT,
    STREAMS,
    Raw,
    Schedule,
    Sent,
)
from siftqual.model.pyramid import Octave, build_pyramid


@dataclass
class Values:
    """One stream's values in output order: period, row, col, G, D (0 for layer 0)."""

    period: np.ndarray
    row: np.ndarray
    col: np.ndarray
    gauss: np.ndarray
    dog: np.ndarray


def _bits(strs: list[str]) -> np.ndarray:
    """(N, L) uint8 of N binary strings of length L, least significant bit first."""
    n = len(strs[0]) if strs else 0
    a = np.frombuffer("".join(strs).encode("ascii"), np.uint8).reshape(len(strs), n)
    return a[:, ::-1] - ord("0")


def _field(bits: np.ndarray, rows: np.ndarray, lsb: int, width: int) -> np.ndarray:
    return bits[rows, lsb : lsb + width].astype(np.int64) @ (1 << np.arange(width, dtype=np.int64))


def decode(raw: Raw, W: int, H: int) -> dict[tuple[int, int], Values]:
    """The packed records split into the 24 streams (numpy on the bit strings, not per value)."""
    roww, colw = (H - 1).bit_length(), (W - 1).bit_length()
    period, valid = np.array(raw.periods, np.int64), np.array(raw.valid, np.int64)
    rows = {s: np.flatnonzero((valid >> j) & 1) for j, s in enumerate(STREAMS)}
    out: dict[tuple[int, int], list[np.ndarray]] = {s: [period[rows[s]]] for s in STREAMS}
    for strs, width in ((raw.row, roww), (raw.col, colw), (raw.gauss, GW)):
        bits = _bits(strs)
        for j, s in enumerate(STREAMS):
            out[s].append(_field(bits, rows[s], width * j, width))
    bits = _bits(raw.dog)
    for k, i in STREAMS:
        d = np.zeros(len(rows[(k, i)]), np.int64)
        if i:
            d = _field(bits, rows[(k, i)], DW * (k * (N_GAUSS - 1) + i - 1), DW)
            d -= (d >> (DW - 1)) << DW  # two's complement
        out[(k, i)].append(d)
    return {s: Values(*v) for s, v in out.items()}


@dataclass
class Segment:
    """Consecutive values of one stream from a (0, 0) on, within one epoch."""

    start: int  #: index into the stream's Values
    n: int
    first: int  #: period of its first value
    last: int


def segments(vals: Values, resets: list[int]) -> list[tuple[int, Segment]]:
    """(epoch, segment) of a stream, cut at every (0, 0) and every reset."""
    # A value of the period a reset starts in was sampled before it (epoch before).
    epoch = np.searchsorted(np.asarray(resets, np.int64), vals.period, side="left")
    cut = (vals.row == 0) & (vals.col == 0)
    if len(epoch):
        cut[0] = True
        cut[1:] |= epoch[1:] != epoch[:-1]
    starts = np.flatnonzero(cut).tolist()
    out = []
    for a, b in zip(starts, [*starts[1:], len(epoch)], strict=True):
        out.append((int(epoch[a]), Segment(a, b - a, int(vals.period[a]), int(vals.period[b - 1]))))
    return out


def _name(s: Sent, f: int) -> str:
    return f"frame {f} ({s.frame.label})"


def assign(
    sch: Schedule, segs: list[tuple[int, Segment]], full: int, tag: str
) -> dict[int, Segment]:
    """Frame index -> its segment of one stream (module docstring); fails on any other."""
    out: dict[int, Segment] = {}
    j = 0
    for f, s in enumerate(sch.sent):
        if j < len(segs) and segs[j][0] < s.epoch:
            e, seg = segs[j]
            raise AssertionError(
                f"{tag}: {seg.n} values from period {seg.first} (epoch {e}) belong to no frame"
            )
        nxt = segs[j][1] if j < len(segs) and segs[j][0] == s.epoch else None
        if s.kind == COMPLETE:
            assert nxt is not None, f"{_name(s, f)} {tag}: no values came out"
            assert nxt.n == full, f"{_name(s, f)} {tag}: {nxt.n} of {full} values"
        elif s.kind == SILENT:
            nxt = None
        elif s.kind == CUT:
            nxt = nxt if nxt is not None and nxt.n < full else None
        if nxt is not None:
            assert nxt.first > s.first, f"{_name(s, f)} {tag}: out at {nxt.first}, before its input"
            out[f] = nxt
            j += 1
    if j < len(segs):
        e, seg = segs[j]
        raise AssertionError(
            f"{tag}: {seg.n} values from period {seg.first} (epoch {e}) belong to no frame"
        )
    return out


@dataclass
class Checked:
    """What a checked run showed."""

    streams: dict[tuple[int, int], Values]
    segs: dict[tuple[int, int], dict[int, Segment]]  #: stream -> frame -> segment


def check(sch: Schedule, raw: Raw, W: int, H: int) -> Checked:
    """Every value of every stream against the model; err_sof_o in the periods due.

    The first difference names the frame, the layer (G[k][i] or D[k][i]),
    the row and the column.
    """
    streams = decode(raw, W, H)
    segs = {}
    for k, i in STREAMS:
        full = (W >> k) * (H >> k)
        segs[(k, i)] = assign(sch, segments(streams[(k, i)], sch.resets), full, f"G[{k}][{i}]")
    models: dict[int, list[Octave]] = {}
    for f, s in enumerate(sch.sent):
        model = models.setdefault(id(s.frame.grey), build_pyramid(s.frame.grey))
        for k, i in STREAMS:
            seg = segs[(k, i)].get(f)
            if seg is None:
                continue
            msg = compare(streams[(k, i)], seg, model[k], k, i)
            assert msg is None, f"{_name(s, f)} {msg}"
    assert raw.err_periods == sch.err_periods, (
        f"err_sof_o in periods {raw.err_periods[:8]}, due in {sch.err_periods[:8]}"
    )
    return Checked(streams, segs)


def compare(vals: Values, seg: Segment, octave: Octave, k: int, i: int) -> str | None:
    """None if the segment is a raster prefix of G[k][i] (and D[k][i-1]) equal to the model."""
    wk = octave.gauss[i].shape[1]
    sl = slice(seg.start, seg.start + seg.n)
    idx = np.arange(seg.n)
    row, col = vals.row[sl], vals.col[sl]
    bad = np.flatnonzero((row != idx // wk) | (col != idx % wk))
    if bad.size:
        b = int(bad[0])
        return (
            f"G[{k}][{i}]: value {b} at period {int(vals.period[sl][b])} is at row "
            f"{int(row[b])} col {int(col[b])}, expected row {b // wk} col {b % wk}"
        )
    layers = [("G", i, vals.gauss[sl], octave.gauss[i])]
    if i:
        layers.append(("D", i - 1, vals.dog[sl], octave.dog[i - 1]))
    for name, li, got, want in layers:
        exp = want.ravel()[: seg.n].astype(np.int64)
        bad = np.flatnonzero(got != exp)
        if bad.size:
            b = int(bad[0])
            return (
                f"{name}[{k}][{li}] row {b // wk} col {b % wk}: RTL {int(got[b])}, model "
                f"{int(exp[b])} ({bad.size} of {seg.n} values differ)"
            )
    return None


def init_prefix(n: int, W: int) -> int:
    """G[0][0] values a frame cut after ``n`` pixels still delivers: those already computed.

    Output row y is computed with input row y + R_INIT, column x with the
    vertical sum of column x + R_INIT; rows before the cut come whole (their
    right border follows the row's last sum), the cut row up to the last sum.
    """
    row, col = divmod(n - 1, W)
    if row < R_INIT:
        return 0
    return (row - R_INIT) * W + max(0, col - R_INIT + 1)


def no_overlap(res: Checked) -> None:
    """REQ-SYS-2: in every stream, each frame's first value comes after the previous one's last."""
    for s, by_frame in res.segs.items():
        segs = [by_frame[f] for f in sorted(by_frame)]
        for a, b in itertools.pairwise(segs):
            assert b.first > a.last, f"G{list(s)}: a frame from period {b.first}, before {a.last}"


def latencies(sch: Schedule, res: Checked, frames: list[int]) -> dict[tuple[int, int], int]:
    """REQ-SYS-2: each stream's period offsets from the frame's first pixel, equal frame to frame.

    For the gapless complete ``frames``: every value of a stream is out at
    the same offset from its frame's first input pixel in every frame (a
    fixed latency), and the stream's frame n+1 starts after its frame n ends.
    Returns each stream's latency to its first value.
    """
    out = {}
    for s in STREAMS:
        vals, segs = res.streams[s], res.segs[s]
        ref = None
        for a, b in itertools.pairwise(frames):
            assert segs[b].first > segs[a].last, f"G{list(s)}: frame {b} starts before {a} ends"
        for f in frames:
            sent, seg = sch.sent[f], segs[f]
            assert sent.kind == COMPLETE and sent.gapless, f"frame {f} is not gapless"
            off = vals.period[seg.start : seg.start + seg.n] - sent.first
            if ref is None:
                ref = off
                out[s] = int(off[0])
            bad = np.flatnonzero(off != ref)
            assert not bad.size, (
                f"G{list(s)} frame {f}: value {int(bad[0])} at offset {int(off[bad[0]])} "
                f"from the first pixel, {int(ref[bad[0]])} in frame {frames[0]}"
            )
    return out
