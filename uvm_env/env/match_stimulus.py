"""Keypoint streams for the sequences: real images through the model pipeline,
random related frames, the SPEC corner cases and malformed streams.

Each generator returns a list of frames, a frame being the beats driven as one
:class:`~siftqual.uvm_env.agents.items.KpFrameItem` (SOF, KP..., EOF, or any
beats for REQ-KPS-2)."""

from __future__ import annotations

import numpy as np
from skimage import data

from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.model.config import PipelineConfig
from siftqual.model.constants import DESC_BITS, DESC_LEN, SCORE_BITS
from siftqual.model.match_core import Beat, Kind
from siftqual.model.pipeline import FramePipeline
from siftqual.model.record import pack
from siftqual.model.types import RxFrame

Frames = list[list[Beat]]

#: The small sensor the environment's tests use (REQ-SYS-1 allows 128x64 upwards).
SMALL = PipelineConfig(width=160, height=128)

#: Rows of the random frames' SOFs: the keypoints' rows are drawn below it, so the
#: feature budget's eight bands (REQ-MATCH-3) all hold keypoints.
RANDOM_ROWS = 2000


def frame_beats(
    records: np.ndarray,
    fc: int,
    bid: int,
    flags: int = 0,
    scores: np.ndarray | None = None,
    rows: int = 0,
    eof_flags: int = 0,
) -> list[Beat]:
    """SOF (with the frame's ``rows`` and ``flags``), one KP per record with its score
    (0 when ``scores`` is left out), EOF with ``eof_flags`` (REQ-KPS-1, REQ-KPS-4)."""
    sc = np.zeros(len(records), np.int64) if scores is None else scores
    kps = (Beat.kp(r, int(v)) for r, v in zip(records, sc, strict=True))
    return [Beat.sof(fc, bid, flags, rows), *kps, Beat.eof(eof_flags)]


def records(desc: np.ndarray, x: np.ndarray, y: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """(N, 225) records (REQ-REC-1); the fields the matcher ignores are random, so a
    run also shows they are carried through and ignored."""
    n = desc.shape[0]
    return pack(
        desc,
        np.asarray(x),
        np.asarray(y),
        rng.integers(0, 4, n),
        rng.integers(0, 32, n) << 3,
        rng.integers(0, 2, n),
        rng.integers(0, 2, n),
    )


def real_image_frames(
    cfg: PipelineConfig, names: tuple[str, ...] = ("astronaut", "chelsea"), shifts: int = 3
) -> Frames:
    """Every detection of the model pipeline (REQ-KP-6 stream order) on RGGB mosaics of
    scikit-image photographs, each shifted over ``shifts`` frames so matches exist."""
    pipe = FramePipeline(cfg)
    out: Frames = []
    k = 0
    for name in names:
        img = getattr(data, name)()
        big = fit_image(img, cfg.width + 32, cfg.height + 32)
        for s in range(shifts):
            dx, dy = 16 + 3 * s, 16 - 2 * s
            f = np.ascontiguousarray(big[dy : dy + cfg.height, dx : dx + cfg.width])
            res = pipe.process(RxFrame(k, k + 1, k % 3, mosaic_rggb(f)))
            out.append(res.beats())
            k += 1
    return out


def _rand_desc(rng: np.random.Generator, n: int) -> np.ndarray:
    d = rng.integers(0, 1024, (n, DESC_LEN))
    return np.where(rng.random((n, DESC_LEN)) < 0.5, 0, d)


def random_records(
    rng: np.random.Generator, counts: list[int], relate: float = 0.7, spread: int = 30
) -> list[np.ndarray]:
    """Frames of random descriptors, most of each frame noisy copies of the previous."""
    frames: list[np.ndarray] = []
    prev: np.ndarray | None = None
    for n in counts:
        d = _rand_desc(rng, n)
        if prev is not None and len(prev) and n:
            take = rng.random(n) < relate
            src = prev[rng.integers(0, len(prev), n)]
            near = np.clip(
                src + rng.integers(-spread, spread + 1, src.shape), 0, (1 << DESC_BITS) - 1
            )
            d = np.where(take[:, None], near, d)
        frames.append(records(d, rng.integers(0, 2000, n), rng.integers(0, RANDOM_ROWS, n), rng))
        prev = d
    return frames


def random_frames(rng: np.random.Generator, counts: list[int], fc0: int = 0) -> Frames:
    """Random related frames with the given keypoint counts, each keypoint with a random
    12-bit score (every score bit, and the budget's ranking, at work)."""
    recs = random_records(rng, counts)
    scores = [rng.integers(0, 1 << SCORE_BITS, len(r)) for r in recs]
    return [
        frame_beats(r, (fc0 + k) & 0xFFFF, (fc0 + k + 1) & 0xFFFF, k & 0x1F, scores[k], RANDOM_ROWS)
        for k, r in enumerate(recs)
    ]


#: REQ-RX-14 flag sets the front end gives at a frame's end, 0 (clean) included, and
#: the reserved bit 15: each sets bit 1798 of the records sent (REQ-KPS-4).
LATE_FLAGS = (0x0001, 0, 0x0005, 0x0004, 0x001F, 0, 0x0002, 0x8000, 0x0008, 0x0010)


def eof_flag_frames(rng: np.random.Generator, fc0: int = 0) -> Frames:
    """REQ-KPS-4 as the whole pipeline's detector sends it: SOF flags 0, records with
    bit 1798 = 0, the frame's flags on EOF only (``LATE_FLAGS`` in turn), random
    related frames of random sizes with scores."""
    counts = [int(c) for c in rng.integers(0, 12, len(LATE_FLAGS))]
    recs = random_records(rng, counts)
    out: Frames = []
    for k, (r, fl) in enumerate(zip(recs, LATE_FLAGS, strict=True)):
        r = r.copy()
        r[:, 0] &= 0xBF  # bit 1798: the detector does not know the flags yet
        sc = rng.integers(0, 1 << SCORE_BITS, len(r))
        out.append(frame_beats(r, fc0 + k, fc0 + k + 1, 0, sc, RANDOM_ROWS, eof_flags=fl))
    return out


def sof_eof_flag_frames(rng: np.random.Generator, fc0: int = 0) -> Frames:
    """REQ-KPS-4, REQ-KPS-2: flags on SOF and EOF (equal, disjoint, overlapping, one of
    them 0), records with bit 1798 random; a frame closed by the next SOF takes its
    own SOF's flags only, and an EOF outside a frame (dropped) its flags with it."""
    pairs = [(0x0001, 0x0001), (0x0004, 0x0010), (0x0003, 0x0006), (0x0008, 0), (0, 0)]
    pairs += [(0x8000, 0x7FFF), (0, 0x0002)]
    recs = random_records(rng, [int(c) for c in rng.integers(1, 10, len(pairs) + 2)])
    out: Frames = [
        frame_beats(r, fc0 + k, fc0 + k + 1, s, None, RANDOM_ROWS, eof_flags=e)
        for k, (r, (s, e)) in enumerate(zip(recs, pairs, strict=False))
    ]
    n = len(pairs)
    # A frame with SOF flags 0x0002 that the next SOF (flags 0x0010) closes, then that
    # frame's EOF with 0x0001, then a stray EOF with flags.
    a, b = recs[n], recs[n + 1]
    out.append([Beat.sof(fc0 + n, fc0 + n + 1, 0x0002, RANDOM_ROWS), *(Beat.kp(x) for x in a)])
    out.append(frame_beats(b, fc0 + n + 1, fc0 + n + 2, 0x0010, None, RANDOM_ROWS, eof_flags=1))
    out.append([Beat.eof(0x0004)])
    return out


#: Stream errors of :func:`sof_eof_flag_frames`: the closing SOF and the stray EOF.
SOF_EOF_FLAG_ERRORS = 2


def unit(v: int) -> np.ndarray:
    """A descriptor at L1 distance ``v`` from the zero descriptor."""
    d = np.zeros(DESC_LEN, np.int64)
    for i in range(DESC_LEN):
        d[i] = min((1 << DESC_BITS) - 1, v)
        v -= int(d[i])
    return d


def _recs(descs: list[np.ndarray], rng: np.random.Generator) -> np.ndarray:
    n = len(descs)
    return records(np.stack(descs), np.arange(n) * 37 % 2048, np.arange(n) * 11, rng)


def corner_frames(rng: np.random.Generator, limit: int, threshold: int) -> Frames:
    """The SPEC corners in one stream: an empty first frame, one keypoint (a
    one-slot bank: d2 none, REQ-MATCH-7), exactly ``limit`` and ``limit + 3``
    keypoints (REQ-MATCH-3), ``limit - 1``, everything after the first suppressed
    (REQ-MATCH-2), exactly one suppressed (two keypoints at one position, the
    others far apart), tied bank slots (REQ-MATCH-5) and queries at threshold-1,
    threshold, threshold+1 (REQ-MATCH-6), then empty frames again."""
    zero = unit(0)
    far = [unit(threshold * 3 + 3000 * k) for k in range(4)]
    bank = [zero, unit(threshold * 5), zero, unit(threshold * 5), *far]
    queries = [unit(threshold - 1), unit(threshold), unit(threshold + 1), zero]
    lim_frames = random_records(rng, [limit, limit + 3, limit - 1])
    pile = random_records(rng, [12])[0].copy()
    pile[:, 0:4] = pile[0, 0:4]  # bytes 0..3 hold X, Y and flags: one position for all
    pair = _recs([unit(1000 * k) for k in range(5)], rng)  # 37 columns apart
    pair[1, 0:4] = pair[0, 0:4]  # the second on the first: suppressed at any radius > 0
    seq = [
        np.zeros((0, 225), np.uint8),
        _recs([zero], rng),
        _recs([unit(threshold)], rng),
        *lim_frames,
        pile,
        pair,
        _recs(bank, rng),
        _recs(queries, rng),
        np.zeros((0, 225), np.uint8),
        _recs([zero], rng),
    ]
    return [frame_beats(r, k, k + 1) for k, r in enumerate(seq)]


def malformed_frames(rng: np.random.Generator) -> Frames:
    """REQ-KPS-2: KP and EOF outside a frame, reserved beats in and out of a frame,
    SOF without EOF, KP after EOF, SOF closing an empty frame: 8 stream errors."""
    a, b, c = random_records(rng, [6, 5, 7])
    rsv = Beat(Kind.RESERVED, record=bytes(225))
    kp = Beat.kp
    return [
        [kp(a[0]), Beat.eof(), rsv],
        [Beat.sof(0, 1), *(kp(r) for r in a[:3]), rsv, *(kp(r) for r in a[3:])],
        [Beat.sof(1, 2), *(kp(r) for r in b), Beat.eof()],
        [kp(b[0]), Beat.eof()],
        [Beat.sof(2, 3, 4)],
        [Beat.sof(3, 4), *(kp(r) for r in c), Beat.eof()],
    ]


MALFORMED_ERRORS = 8
