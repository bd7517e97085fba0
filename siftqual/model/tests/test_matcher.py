"""REQ-MATCH-1..8: suppression, feature limit, two-bank nearest-neighbour search.

``RefMatcher`` below is a brute-force restatement of section 10 in plain
Python; every scenario compares the model's ``Matcher`` with it field by field,
and most also check the expected outcome worked out by hand.
"""

from __future__ import annotations

import numpy as np
import pytest

from siftqual.model.config import FEATURE_LIMIT_MAX, PipelineConfig
from siftqual.model.constants import SUPP_DEPTH
from siftqual.model.matcher import OVER_LIMIT, STORED, SUPPRESSED, Matcher

CFG = PipelineConfig(width=256, height=192)


class RefMatcher:
    """Section 10 of the SPEC, one keypoint at a time."""

    def __init__(self, cfg: PipelineConfig) -> None:
        self.cfg = cfg
        self.banks: list[list[tuple[int, int, list[int]]]] = [[], []]
        self.n = 0
        self.prev_valid = False

    def frame(self, kps, rows: int = 0):
        """One frame of ``(X, Y, desc[, score])`` keypoints (score 0 when left out)."""
        cfg = self.cfg
        r2 = cfg.suppress_radius**2
        guarantee = (cfg.feature_limit + 15) >> 4
        held: list[tuple[int, int, int]] = []  # (keypoint index, band, score) per slot
        history: list[tuple[int, int]] = []
        fate = [OVER_LIMIT] * len(kps)
        for i, kp in enumerate(kps):
            X, Y = kp[0], kp[1]
            score = kp[3] if len(kp) > 3 else 0
            if cfg.suppress_radius > 0 and any(
                (X - a) ** 2 + (Y - b) ** 2 <= r2 for a, b in history[-SUPP_DEPTH:]
            ):
                fate[i] = SUPPRESSED
                continue
            history.append((X, Y))
            band = sum((k * rows) >> 3 <= Y for k in range(1, 8))
            if len(held) < cfg.feature_limit:
                held.append((i, band, score))
                continue
            n = [sum(1 for h in held if h[1] == b) for b in range(8)]
            pool = [
                s
                for s, h in enumerate(held)
                if n[h[1]] > guarantee or (h[1] == band and n[band] >= guarantee)
            ]
            low = min(held[s][2] for s in pool)
            victim = max(s for s in pool if held[s][2] == low)
            if n[band] < guarantee or score > low:
                held[victim] = (i, band, score)
        slot = [-1] * len(kps)
        for s, (i, _, _) in enumerate(held):
            fate[i] = STORED
            slot[i] = s
        stored = [(kps[i][0], kps[i][1], list(kps[i][2])) for i, _, _ in held]
        matches, d1s, j1s, d2s = [], [], [], []
        prev = self.banks[(self.n - 1) % 2] if self.prev_valid else None
        for s, (X, Y, d) in enumerate(stored):
            if not prev:
                d1s.append(-1)
                j1s.append(-1)
                d2s.append(-1)
                continue
            dist = [sum(abs(a - b) for a, b in zip(d, p[2], strict=True)) for p in prev]
            d1 = min(dist)
            j1 = dist.index(d1)
            d2 = min(dist[:j1] + dist[j1 + 1 :]) if len(dist) > 1 else None
            d1s.append(d1)
            j1s.append(j1)
            d2s.append(-1 if d2 is None else d2)
            ok = d1 <= cfg.match_threshold
            if cfg.ratio_enable and d2 is not None:
                ok = ok and d1 * 256 < d2 * cfg.ratio_q8
            if ok:
                matches.append((s, j1, X, Y, prev[j1][0], prev[j1][1], d1))
        self.banks[self.n % 2] = stored
        self.n += 1
        self.prev_valid = True
        return {
            "fate": fate,
            "slot": slot,
            "matches": matches,
            "d1": d1s,
            "j1": j1s,
            "d2": d2s,
            "prev_stored": len(prev) if prev is not None else 0,
        }


def _arrays(kps, rows: int = 0):
    """Matcher.frame's arguments for ``(X, Y, desc[, score])`` keypoints."""
    x = np.array([k[0] for k in kps], np.int64)
    y = np.array([k[1] for k in kps], np.int64)
    score = np.array([k[3] if len(k) > 3 else 0 for k in kps], np.int64)
    d = np.array([k[2] for k in kps], np.uint16).reshape(len(kps), 136)
    return x, y, score, rows, d


def _run(cfg, frames, rows: int = 0):
    """Feed frames to model and reference; assert equality; return the model's results."""
    model, ref = Matcher(cfg), RefMatcher(cfg)
    out = []
    for n, kps in enumerate(frames):
        fm = model.frame(*_arrays(kps, rows))
        want = ref.frame(kps, rows)
        assert fm.fate.tolist() == want["fate"], n
        assert fm.slot.tolist() == want["slot"], n
        by_slot = sorted((s, i) for i, s in enumerate(want["slot"]) if s >= 0)
        assert fm.stored_idx.tolist() == [i for _, i in by_slot], n
        assert [tuple(m) for m in fm.matches.tolist()] == want["matches"], n
        assert fm.d1.tolist() == want["d1"], n
        assert fm.j1.tolist() == want["j1"], n
        assert fm.d2.tolist() == want["d2"], n
        assert fm.prev_stored == want["prev_stored"], n
        assert fm.matches.shape[1] == 7
        out.append(fm)
    return out


def _desc(seed: int) -> list[int]:
    """A random normalised-looking descriptor (sum about 65536)."""
    rng = np.random.default_rng(seed)
    h = rng.integers(0, 1000, 136)
    return np.minimum((h << 16) // h.sum(), 8191).tolist()


def _spread(total: int) -> list[int]:
    """A descriptor whose L1 distance to the zero descriptor is exactly ``total``."""
    d = [0] * 136
    j = 0
    while total > 0:
        d[j] = min(8191, total)
        total -= d[j]
        j += 1
    return d


ZERO = [0] * 136


def _grid(n, step=20, w=256):
    """n far-apart positions (no suppression at any legal radius)."""
    per = w // step
    return [((i % per) * step, (i // per) * step) for i in range(n)]


# ---------------------------------------------------------------------------
# Frames, banks (REQ-MATCH-1)
# ---------------------------------------------------------------------------


def test_first_frame_has_no_matches():
    """REQ-MATCH-1: prev_valid = 0 at reset: identical descriptors still give no match."""
    kps = [(x, y, _desc(1)) for x, y in _grid(5)]
    (fm,) = _run(CFG, [kps])
    assert fm.matches.shape == (0, 7)
    assert fm.prev_stored == 0
    assert fm.d1.tolist() == [-1] * 5 and fm.j1.tolist() == [-1] * 5


def test_empty_frames():
    """REQ-MATCH-1, REQ-MATCH-3, REQ-MATCH-5: empty frames store nothing and match nothing.

    An empty first frame still sets prev_valid; the next frame is matched
    against an empty bank (no matches); an empty frame after a full one has
    prev_stored = the full one's count.
    """
    kps = [(x, y, _desc(s)) for s, (x, y) in enumerate(_grid(4))]
    res = _run(CFG, [[], kps, kps, [], kps])
    assert [len(r.stored_idx) for r in res] == [0, 4, 4, 0, 4]
    assert [r.prev_stored for r in res] == [0, 0, 4, 4, 0]
    assert [r.matches.shape[0] for r in res] == [0, 0, 4, 0, 0]


@pytest.mark.parametrize("nframes", [21, 24])
def test_bank_swap_matches_previous_frame_only(nframes):
    """REQ-MATCH-1: frame n is stored in bank n mod 2 and matched against frame n-1, never n-2.

    Frame n holds sig(n), sig(n-1) and sig(n-2) (distinct random descriptors,
    pairwise L1 far above the threshold) plus n mod 4 fillers.  Against bank
    n-1 = [sig(n-1), sig(n-2), sig(n-3), ...] the copies of sig(n-1) and sig(n-2)
    match slots 0 and 1 at distance 0; matching bank n-2 would give slot 0
    for sig(n-2) instead.
    """
    cfg = CFG.replace(suppress_radius=0, match_threshold=1000)

    def sig(n):
        return _desc(10_000 + n)

    frames = []
    for n in range(nframes):
        kps = [(n, 0, sig(n)), (n, 1, sig(n - 1)), (n, 2, sig(n - 2))]
        kps += [(n, 3 + f, _desc(50_000 + 10 * n + f)) for f in range(n % 4)]
        frames.append(kps)
    res = _run(cfg, frames)
    for n in range(1, nframes):
        m = {row[0]: row for row in res[n].matches.tolist()}
        assert res[n].prev_stored == 3 + (n - 1) % 4
        assert m[1][1] == 0 and m[1][6] == 0, n  # sig(n-1) -> slot 0 of frame n-1
        assert m[1][4:6] == [n - 1, 0]  # ... at frame n-1's coordinates
        if n >= 2:
            assert m[2][1] == 1 and m[2][6] == 0, n  # sig(n-2) -> slot 1 of frame n-1
        assert 0 not in m  # sig(n) is nowhere in frame n-1


# ---------------------------------------------------------------------------
# Limit (REQ-MATCH-3)
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("limit", [1, 7, CFG.feature_limit])
def test_exactly_limit_and_limit_plus_one(limit):
    """REQ-MATCH-3: N = limit stores all; N = limit + 1 drops the last (counted over limit)."""
    cfg = CFG.replace(feature_limit=limit, suppress_radius=0)
    for n, dropped in ((limit, 0), (limit + 1, 1), (limit + 5, 5)):
        kps = [(i % 256, i // 256, _desc(i)) for i in range(n)]
        (fm,) = _run(cfg, [kps])
        assert (fm.fate == STORED).sum() == min(n, limit)
        assert (fm.fate == OVER_LIMIT).sum() == dropped
        assert fm.fate[:limit].tolist() == [STORED] * limit
        assert fm.slot[:limit].tolist() == list(range(limit))


def test_suppression_is_tested_before_the_limit():
    """REQ-MATCH-3: once full, a keypoint near a stored one counts as suppressed, not dropped."""
    cfg = CFG.replace(feature_limit=3, suppress_radius=3)
    pts = [(10, 10), (50, 10), (90, 10), (130, 10), (51, 11), (200, 100), (90, 12)]
    kps = [(x, y, _desc(i)) for i, (x, y) in enumerate(pts)]
    (fm,) = _run(cfg, [kps])
    assert fm.fate.tolist() == [
        STORED,
        STORED,
        STORED,
        OVER_LIMIT,
        SUPPRESSED,
        OVER_LIMIT,
        SUPPRESSED,
    ]


def test_feature_limit_max_4096():
    """REQ-MATCH-1, REQ-MATCH-3, REQ-MATCH-5: banks hold 4096; slot 4095 is searched."""
    assert FEATURE_LIMIT_MAX == 4096
    cfg = PipelineConfig(feature_limit=FEATURE_LIMIT_MAX, suppress_radius=3)
    assert cfg.clamped()[0].feature_limit == 4096
    assert PipelineConfig(feature_limit=5000).clamped()[0].feature_limit == 4096
    assert PipelineConfig(feature_limit=0).clamped()[0].feature_limit == 1
    rng = np.random.default_rng(0)
    n = 4100
    x = (np.arange(n) % 400) * 5
    y = (np.arange(n) // 400) * 5
    d0 = rng.integers(0, 8192, (n, 136)).astype(np.uint16)
    m = Matcher(cfg)
    f0 = m.frame(x, y, np.zeros(n, np.int64), 0, d0)
    assert (f0.fate == STORED).sum() == 4096 and (f0.fate == OVER_LIMIT).sum() == 4
    assert f0.slot[4095] == 4095
    probe = np.array([0, 4095, 17, 4096])  # 4096 was dropped: no exact partner
    f1 = m.frame(
        np.array([1, 11, 21, 31]), np.array([1, 1, 1, 1]), np.zeros(4, np.int64), 0, d0[probe]
    )
    assert f1.prev_stored == 4096
    assert f1.j1[:3].tolist() == [0, 4095, 17] and f1.d1[:3].tolist() == [0, 0, 0]
    # brute force for the dropped probe
    dist = np.abs(d0[:4096].astype(np.int64) - d0[4096].astype(np.int64)).sum(axis=1)
    assert f1.d1[3] == dist.min() and f1.j1[3] == int(np.argmin(dist))
    assert f1.d2[3] == np.sort(dist)[1]


# ---------------------------------------------------------------------------
# Suppression (REQ-MATCH-2)
# ---------------------------------------------------------------------------


def test_everything_at_one_spot_is_suppressed():
    """REQ-MATCH-2: N keypoints at one position: the first is stored, N - 1 suppressed."""
    kps = [(100, 50, _desc(i)) for i in range(30)]
    (fm,) = _run(CFG, [kps])
    assert fm.fate.tolist() == [STORED] + [SUPPRESSED] * 29


def test_suppression_radius_boundary():
    """REQ-MATCH-2: suppressed when dX^2 + dY^2 <= r^2 (equality included), any octave."""
    r = CFG.suppress_radius
    assert r > 0
    cases = [((r, 0), SUPPRESSED), ((0, -r), SUPPRESSED), ((r, 1), STORED), ((r + 1, 0), STORED)]
    for (dx, dy), fate in cases:
        kps = [(100, 100, ZERO), (100 + dx, 100 + dy, ZERO)]
        (fm,) = _run(CFG, [kps])
        assert fm.fate.tolist() == [STORED, fate], (dx, dy)


def test_suppression_radius_zero_disables():
    """REQ-MATCH-2: suppress_radius = 0: identical positions are all stored."""
    cfg = CFG.replace(suppress_radius=0)
    kps = [(100, 50, _desc(i)) for i in range(10)]
    (fm,) = _run(cfg, [kps])
    assert fm.fate.tolist() == [STORED] * 10


@pytest.mark.parametrize("radius", [1, 3, 15])
def test_suppression_history_is_the_last_16_candidates(radius):
    """REQ-MATCH-2: only the last SUPP_DEPTH = 16 *stored* keypoints are compared.

    p0..p16 are stored far apart; q near p0 (the 17th-last stored) is not
    suppressed; q' near p1 (the 17th-last once q is stored) neither; a
    keypoint near p16 is.  A suppressed keypoint never enters the
    history: t is near the suppressed s but not near any stored one.
    """
    assert SUPP_DEPTH == 16
    cfg = CFG.replace(suppress_radius=radius, feature_limit=100)
    step = 2 * radius + 2
    p = [(10 + step * i, 40) for i in range(17)]
    kps = [(x, y, ZERO) for x, y in p]
    kps.append((p[0][0], p[0][1] + radius, ZERO))  # q: near p0 only -> stored
    kps.append((p[1][0], p[1][1] + radius, ZERO))  # near p1, now 17th-last -> stored
    kps.append((p[16][0], p[16][1] - radius, ZERO))  # near p16 -> suppressed
    # s suppressed by p15 (at distance radius), t at distance radius from s but 2*radius+1
    # ... from every stored keypoint -> stored
    s = (p[15][0], p[15][1] + radius)
    t = (p[15][0], p[15][1] + 2 * radius)
    kps += [(*s, ZERO), (*t, ZERO)]
    (fm,) = _run(cfg, [kps])
    assert fm.fate.tolist() == [STORED] * 19 + [SUPPRESSED, SUPPRESSED, STORED]


def test_suppression_near_16th_last_is_suppressed():
    """REQ-MATCH-2: the 16th-last stored keypoint is still in the history."""
    p = [(10 + 10 * i, 40) for i in range(16)]
    kps = [(x, y, ZERO) for x, y in p] + [(10, 41, ZERO)]
    (fm,) = _run(CFG.replace(suppress_radius=3), [kps])
    assert fm.fate.tolist() == [STORED] * 16 + [SUPPRESSED]


# ---------------------------------------------------------------------------
# Distance, search, threshold, ratio (REQ-MATCH-4..8)
# ---------------------------------------------------------------------------


def test_distance_is_l1_over_13_bit_values():
    """REQ-MATCH-4: d = sum |a_j - b_j|; the largest possible is 136 * 8191."""
    cfg = CFG.replace(suppress_radius=0, match_threshold=(1 << 18) - 1)
    full = [8191] * 136
    res = _run(cfg, [[(0, 0, ZERO)], [(0, 0, full), (5, 0, _spread(12345))]])
    assert res[1].d1.tolist() == [136 * 8191, 12345]


def test_threshold_boundary():
    """REQ-MATCH-6: a match exists when d1 <= match_threshold (t - 1, t accepted; t + 1 not)."""
    t = CFG.match_threshold
    cfg = CFG.replace(suppress_radius=0)
    cur = [(0, 0, _spread(t - 1)), (10, 0, _spread(t)), (20, 0, _spread(t + 1))]
    res = _run(cfg, [[(7, 7, ZERO)], cur])
    assert res[1].d1.tolist() == [t - 1, t, t + 1]
    assert res[1].matches.tolist() == [[0, 0, 0, 0, 7, 7, t - 1], [1, 0, 10, 0, 7, 7, t]]


def test_ties_go_to_the_lowest_slot():
    """REQ-MATCH-5: equal distances: j1 is the lower slot and d2 = d1."""
    cfg = CFG.replace(suppress_radius=0)
    a, b = _desc(1), _desc(2)
    prev = [(0, 0, b), (10, 0, a), (20, 0, b), (30, 0, a), (40, 0, a)]
    cur = [(0, 5, a), (10, 5, b), (20, 5, _spread(100))]
    res = _run(cfg, [prev, cur])
    assert res[1].j1.tolist()[:2] == [1, 0]
    assert res[1].d1.tolist()[:2] == [0, 0] and res[1].d2.tolist()[:2] == [0, 0]


def test_ratio_test():
    """REQ-MATCH-7: with ratio_enable, d1 * 256 < d2 * ratio_q8 is also required (strictly).

    d1 = q8 and d2 = 256 make the two sides equal: rejected; d2 = 257 accepted;
    a tie (d2 = d1) rejected.  With ratio_enable = 0 all three are accepted.
    """
    q8 = CFG.ratio_q8
    assert 0 < q8 < 256
    d1 = q8
    cur_d = _spread(d1)
    results = {}
    for en in (False, True):
        cfg = CFG.replace(suppress_radius=0, ratio_enable=en)
        for d2 in (256, 257, d1):
            far = list(cur_d)
            far[135] = d2  # |far - cur| = d2 (bin 135 of cur is 0)
            res = _run(cfg, [[(0, 0, ZERO), (9, 0, far)], [(0, 0, cur_d)]])
            assert res[1].d1.tolist() == [d1] and res[1].j1.tolist() == [0]
            assert res[1].d2.tolist() == [d2]
            results[en, d2] = res[1].matches.shape[0]
    assert d1 * 256 == 256 * q8  # the boundary case is an exact equality
    assert results[False, 256] == results[False, 257] == results[False, d1] == 1
    assert results[True, 256] == 0
    assert results[True, 257] == 1
    assert results[True, d1] == 0


def test_ratio_single_keypoint_bank():
    """REQ-MATCH-5, REQ-MATCH-7: one keypoint in the bank: d2 is none and the ratio test passes."""
    cfg = CFG.replace(suppress_radius=0, ratio_enable=True)
    res = _run(cfg, [[(3, 4, ZERO)], [(0, 0, _spread(500)), (9, 9, ZERO)]])
    assert res[1].d2.tolist() == [-1, -1]
    assert res[1].matches.tolist() == [[0, 0, 0, 0, 3, 4, 500], [1, 0, 9, 9, 3, 4, 0]]


def test_output_order_and_columns():
    """REQ-MATCH-8: matches in slot order, (slot, j1, X, Y, Xprev, Yprev, d1)."""
    cfg = CFG.replace(suppress_radius=3)
    prev = [(100 + 10 * i, 20, _desc(i)) for i in range(6)]
    # current frame: a suppressed keypoint between stored ones shifts the slots
    cur = [
        (5, 5, _desc(4)),
        (6, 5, _desc(0)),  # suppressed
        (50, 5, _desc(2)),
        (60, 5, _desc(999)),  # no partner under the threshold
        (70, 5, _desc(5)),
    ]
    res = _run(cfg, [prev, cur])
    assert res[1].matches.tolist() == [
        [0, 4, 5, 5, 140, 20, 0],
        [1, 2, 50, 5, 120, 20, 0],
        [3, 5, 70, 5, 150, 20, 0],
    ]


@pytest.mark.parametrize("seed", range(6))
def test_random_streams_against_reference(seed):
    """REQ-MATCH-1..8: random configurations and clustered random streams, 12 frames each."""
    rng = np.random.default_rng(seed)
    cfg = CFG.replace(
        feature_limit=int(rng.integers(1, 40)),
        suppress_radius=int(rng.integers(0, 16)),
        match_threshold=int(rng.integers(0, 90_000)),
        ratio_enable=bool(rng.integers(0, 2)),
        ratio_q8=int(rng.integers(0, 256)),
    )
    pool = [_desc(seed * 1000 + i) for i in range(8)]  # repeats -> exact ties
    frames = []
    for _ in range(12):
        n = int(rng.integers(0, 60))
        kps = []
        for _ in range(n):
            d = (
                pool[int(rng.integers(0, 8))]
                if rng.random() < 0.5
                else _desc(int(rng.integers(1e9)))
            )
            kps.append((int(rng.integers(0, 60)), int(rng.integers(0, 40)), d))
        frames.append(kps)
    _run(cfg, frames)
