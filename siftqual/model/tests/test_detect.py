"""REQ-KP-1..6: extremum detection, edge test, refinement and order.

Two kinds of evidence: hand-built DoG stacks fed straight to ``detect`` (one
clause at a time, boundaries exactly), and an exhaustive comparison of the
model with a brute-force 26-neighbour search written from the SPEC
(conftest ``spec.keypoints``) on real photographs and on random DoG layers.
"""

from __future__ import annotations

import numpy as np
import pytest

from siftqual.model.config import PipelineConfig
from siftqual.model.constants import EDGE_R, EMIT_LAG, MARGIN, SIGMA0
from siftqual.model.keypoints import detect, div_round
from siftqual.model.pyramid import Octave, build_pyramid

T_DEFAULT = PipelineConfig().contrast_threshold


def _blank(w: int = 256, h: int = 256) -> list[Octave]:
    """Four octaves of all-zero G and D layers (detect reads only D)."""
    octs = []
    for k in range(4):
        z = np.zeros((h >> k, w >> k), np.int16)
        octs.append(Octave(k, [z.copy() for _ in range(6)], [z.copy() for _ in range(5)]))
    return octs


def _peak(octs, k, i, r, c, v, ring=0, up=None, diag=None):
    """Centre v at D[k][i][r, c]; its 8 in-layer neighbours ``ring`` unless overridden."""
    d = octs[k].dog[i]
    d[r - 1 : r + 2, c - 1 : c + 2] = ring
    if up is not None:
        d[r - 1, c] = d[r + 1, c] = up
    if diag is not None:
        d[r - 1, c - 1], d[r - 1, c + 1], d[r + 1, c - 1], d[r + 1, c + 1] = diag
    d[r, c] = v


def _tuples(det) -> list[tuple]:
    """Model detections as the oracle's (E, k, c, i, r, X, Y, v, polarity, t) tuples, in order."""
    e = ((det.r + EMIT_LAG) << det.octave).tolist()
    return list(
        zip(
            e,
            det.octave.tolist(),
            det.c.tolist(),
            det.layer.tolist(),
            det.r.tolist(),
            det.x.tolist(),
            det.y.tolist(),
            det.value.tolist(),
            det.polarity.tolist(),
            det.step.tolist(),
            strict=True,
        )
    )


def _run(octs, t=T_DEFAULT, w=256, h=256):
    return _tuples(detect(octs, t, w, h))


# ---------------------------------------------------------------------------
# Blob: position, octave, layer and polarity from first principles
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("k,i", [(0, 1), (0, 2), (1, 1), (1, 2), (1, 3), (2, 1), (2, 3)])
@pytest.mark.parametrize("bright", [True, False])
def test_gaussian_blob_found_at_centre(k, i, bright):
    """REQ-KP-3, REQ-KP-5: a Gaussian blob gives one keypoint at its centre, octave k, layer i.

    A blob of scale s blurred to scale t has centre value ~ s^2 / (s^2 + t^2);
    D[i] = G[i+1] - G[i] is most negative (bright blob) when t_i = s / 2^(1/6),
    so s = sigma_0 * 2^(i/3) * 2^(1/6) * 2^k lands in layer i of octave k.  A bright
    blob on dark makes D negative at its centre: a minimum, polarity 1.
    """
    w = h = 192
    cy, cx = 96, 100  # on the grid of every octave up to 2
    s = SIGMA0 * 2 ** (i / 3) * 2 ** (1 / 6) * 2**k
    yy, xx = np.mgrid[0:h, 0:w]
    g = np.exp(-((yy - cy) ** 2 + (xx - cx) ** 2) / (2 * s * s))
    img = np.round(20 + 200 * g if bright else 220 - 200 * g).astype(np.uint8)
    det = detect(build_pyramid(img), T_DEFAULT, w, h)
    near = np.nonzero((np.abs(det.x - cx) <= 1 << k) & (np.abs(det.y - cy) <= 1 << k))[0]
    assert len(near) == 1, _tuples(det)
    n = near[0]
    assert (int(det.octave[n]), int(det.layer[n])) == (k, i)
    assert int(det.polarity[n]) == (1 if bright else 0)
    assert (int(det.r[n]) << k, int(det.c[n]) << k) == (cy, cx)
    # a symmetric blob needs no refinement
    assert (int(det.x[n]), int(det.y[n])) == (cx, cy)
    assert (int(det.value[n]) < 0) == bright


# ---------------------------------------------------------------------------
# Contrast (REQ-KP-2) and extremum (REQ-KP-3) on hand-built DoG stacks
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("i", [1, 2, 3])
def test_contrast_threshold_boundary(i):
    """REQ-KP-2: |v| = T is accepted, |v| = T - 1 rejected, for maxima and minima."""
    t = T_DEFAULT
    for v, pol in ((t, 0), (-t, 1)):
        octs = _blank()
        _peak(octs, 0, i, 100, 120, v)
        got = _run(octs, t)
        assert [(g[1], g[3], g[4], g[2], g[8]) for g in got] == [(0, i, 100, 120, pol)]
        octs = _blank()
        _peak(octs, 0, i, 100, 120, v - (1 if v > 0 else -1))
        assert _run(octs, t) == []


def test_contrast_threshold_is_a_parameter():
    """REQ-KP-2: the threshold register moves the boundary (T = 1, 500, 4095)."""
    for t in (1, 500, 4095):
        octs = _blank()
        _peak(octs, 1, 2, 60, 50, t)
        _peak(octs, 1, 2, 60, 80, -t)
        assert len(_run(octs, t)) == 2
        assert len(_run(octs, t + 1)) == 0


def test_contrast_sign_of_maxima_and_minima():
    """REQ-KP-2, REQ-KP-3: a maximum needs v >= T, a minimum v <= -T.

    A strict maximum of negative value (all 26 neighbours more negative, |v| >= T)
    and a strict minimum of positive value are saddles, not keypoints; the same
    neighbourhoods around v = +T (maximum) and v = -T (minimum) are.
    """
    t = T_DEFAULT

    def stack(centre_neg_max, centre_pos_min):
        octs = _blank()
        for layer in (1, 2, 3):
            octs[0].dog[layer][99:102, 99:102] = centre_neg_max - 50
            octs[0].dog[layer][99:102, 149:152] = centre_pos_min + 50
        octs[0].dog[2][100, 100] = centre_neg_max
        octs[0].dog[2][100, 150] = centre_pos_min
        return [(g[1], g[3], g[4], g[2], g[7], g[8]) for g in _run(octs, t)]

    assert stack(-t, t) == []  # negative maximum, positive minimum: nothing
    assert stack(-2 * t, 2 * t) == []
    assert stack(-1, 1) == []


def test_contrast_sign_positive_cases():
    """REQ-KP-2, REQ-KP-3: maximum at +T over lower neighbours, minimum at -T over higher ones."""
    t = T_DEFAULT
    octs = _blank()
    for layer in (1, 2, 3):
        octs[0].dog[layer][99:102, 99:102] = t - 50
        octs[0].dog[layer][99:102, 149:152] = -t + 50
    octs[0].dog[2][100, 100] = t
    octs[0].dog[2][100, 150] = -t
    got = [(g[1], g[3], g[4], g[2], g[7], g[8]) for g in _run(octs, t)]
    assert got == [(0, 2, 100, 100, t, 0), (0, 2, 100, 150, -t, 1)]


def test_strictness_plateaus_give_nothing():
    """REQ-KP-3: an equal neighbour in the same or an adjacent layer kills the extremum."""
    v = T_DEFAULT + 100
    # two equal pixels side by side in one layer
    octs = _blank()
    octs[0].dog[2][100, 100] = octs[0].dog[2][100, 101] = v
    assert _run(octs) == []
    # one larger by 1: exactly that one
    octs[0].dog[2][100, 101] = v + 1
    assert [(g[4], g[2]) for g in _run(octs)] == [(100, 101)]
    # equal values at the same pixel of layers 2 and 3
    octs = _blank()
    octs[0].dog[2][100, 100] = octs[0].dog[3][100, 100] = -v
    assert _run(octs) == []
    # equal to a diagonal neighbour in the layer below
    octs = _blank()
    octs[0].dog[2][100, 100] = octs[0].dog[1][101, 99] = v
    assert _run(octs) == []
    # a flat layer at the threshold: no extremum anywhere
    octs = _blank()
    for layer in range(5):
        octs[0].dog[layer][:] = v
    assert _run(octs) == []


def test_all_26_neighbours_are_compared():
    """REQ-KP-3: raising any single one of the 26 neighbours to v removes the keypoint."""
    v = T_DEFAULT + 10
    count = 0
    for layer in (1, 2, 3):
        for du in (-1, 0, 1):
            for dv in (-1, 0, 1):
                if layer == 2 and du == dv == 0:
                    continue
                octs = _blank()
                _peak(octs, 0, 2, 100, 100, v)
                assert len(_run(octs)) == 1
                octs[0].dog[layer][100 + du, 100 + dv] = v
                assert _run(octs) == [], (layer, du, dv)
                count += 1
    assert count == 26


# ---------------------------------------------------------------------------
# Margin (REQ-KP-1)
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("k", [0, 1, 2])
@pytest.mark.parametrize("i", [1, 2, 3])
def test_margin(k, i):
    """REQ-KP-1: M_i <= r < H_k - M_i and M_i <= c < W_k - M_i, M_i = 12, 15, 18."""
    w, h = 256, 192
    hk, wk = h >> k, w >> k
    m = MARGIN[i]
    v = T_DEFAULT + 5
    mid_r, mid_c = hk // 2, wk // 2
    inside = [(m, mid_c), (hk - m - 1, mid_c), (mid_r, m), (mid_r, wk - m - 1)]
    outside = [(m - 1, mid_c), (hk - m, mid_c), (mid_r, m - 1), (mid_r, wk - m)]
    for (r, c), expect in [(p, 1) for p in inside] + [(p, 0) for p in outside]:
        octs = _blank(w, h)
        _peak(octs, k, i, r, c, v)
        got = _run(octs, T_DEFAULT, w, h)
        assert len(got) == expect, (k, i, r, c)
        if expect:
            assert (got[0][3], got[0][4], got[0][2]) == (i, r, c)


def test_octave_smaller_than_margin_has_no_keypoints():
    """REQ-KP-1: 128x64 -> octave 1 is 64x32: more than 2 M_2 = 30 rows, fewer than
    2 M_3 = 36; octaves 2 and 3 (16 and 8 rows) are below 2 M_1 = 24."""
    octs = _blank(128, 64)
    for k in range(1, 4):
        for i in (1, 2, 3):
            d = octs[k].dog[i]
            d[d.shape[0] // 2, d.shape[1] // 2 + 2 * i] = 1000
    octs[0].dog[2][32, 64] = 1000
    got = _run(octs, T_DEFAULT, 128, 64)
    want = [(0, 2, 32, 64), (1, 1, 16, 34), (1, 2, 16, 36)]
    assert [(g[1], g[3], g[4], g[2]) for g in got] == want


def test_margin_is_descriptor_radius_plus_one():
    """REQ-KP-1: M_i = R_{i,+1} + 1, the layer's widest descriptor radius plus the gradient's
    pixel: every window of every step of the layer lies inside it."""
    from siftqual.model.constants import DESC_GEOMETRY

    widest = {i: max(g[0] for (j, _), g in DESC_GEOMETRY.items() if j == i) for i in (1, 2, 3)}
    assert {i: widest[i] + 1 for i in (1, 2, 3)} == MARGIN == {1: 12, 2: 15, 3: 18}
    assert all(DESC_GEOMETRY[(i, 1)][0] == widest[i] for i in (1, 2, 3))


# ---------------------------------------------------------------------------
# Scale step (REQ-KP-5)
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "v,below,above,want",
    [
        # a = below - v, b = above - v; vertex (a - b) / (2 (a + b)) layers toward i + 1
        (100, 50, 50, 0),  # symmetric: the vertex on the layer
        (100, 90, 10, -1),  # below nearly as strong: vertex -0.4 layer, 3 * -0.4 -> -1
        (100, 10, 90, 1),
        (100, 75, 65, 0),  # vertex -1/12: 3 * that = -0.25 -> 0
        (100, 70, 40, -1),  # vertex -1/6: 3 * that = -0.5, a half: away from zero
        (100, 40, 70, 1),
        (-100, -90, -10, -1),  # a minimum, same geometry
        (-100, -10, -90, 1),
        (4080, 4079, -4080, -1),  # extremes of REQ-DOG-2: vertex -0.4999
    ],
)
def test_scale_step_by_hand(v, below, above, want):
    """REQ-KP-5: the step is the parabola vertex across layers, in thirds, rounded."""
    from siftqual.model.keypoints import scale_step

    d = np.zeros((3, 3), np.int16)
    dm, dp = d.copy(), d.copy()
    d[1, 1], dm[1, 1], dp[1, 1] = v, below, above
    assert int(scale_step(dm, d, dp, np.array([1]), np.array([1]))[0]) == want


def test_scale_step_is_within_one():
    """REQ-KP-5: at every strict extremum (a, b of one sign, non-zero) t is -1, 0 or +1."""
    from siftqual.model.keypoints import scale_step

    rng = np.random.default_rng(23)
    a = -rng.integers(1, 8161, 20000)
    b = -rng.integers(1, 8161, 20000)
    sign = rng.choice([-1, 1], 20000)
    v = np.zeros((1, 20000), np.int64)
    dm, dp = (v + sign * a)[None, 0], (v + sign * b)[None, 0]
    t = scale_step(dm, v, dp, np.zeros(20000, np.int64), np.arange(20000))
    assert set(t.tolist()) == {-1, 0, 1}


# ---------------------------------------------------------------------------
# Edge test (REQ-KP-4)
# ---------------------------------------------------------------------------


def test_edge_test_boundary():
    """REQ-KP-4: with Dxy = 0 the test rejects Dyy/Dxx >= r: equality is rejected."""
    v = 400
    # Dxx = 2*(v - 2) - 2v = -4; Dyy = 2*up - 2v
    for dyy, expect in [(-4 * EDGE_R, 0), (-4 * EDGE_R + 2, 1), (-4 * EDGE_R - 2, 0), (-4, 1)]:
        octs = _blank()
        up = v + dyy // 2
        _peak(octs, 0, 2, 100, 100, v, ring=0, up=up)
        octs[0].dog[2][100, 99] = octs[0].dog[2][100, 101] = v - 2
        # check the construction: exact integer formula, both sides times 16
        dxx = -4
        tr = dxx + dyy
        det16 = 16 * dxx * dyy
        assert (det16 > 0 and 16 * EDGE_R * tr * tr < (EDGE_R + 1) ** 2 * det16) == bool(expect)
        assert len(_run(octs)) == expect, dyy


def test_edge_test_mixed_derivative():
    """REQ-KP-4: Dxy4 = D[r+1,c+1] - D[r+1,c-1] - D[r-1,c+1] + D[r-1,c-1] enters squared."""
    v = 400
    # Dxx = Dyy = -200 (neighbours 300); diagonals d, -d pattern give Dxy4 = 4 d.
    # With r = 10 the boundary is between d = 163 (accepted) and d = 164 (rejected).
    for d, expect in [
        (0, 1),
        (100, 1),
        (-100, 1),
        (163, 1),
        (-163, 1),
        (164, 0),
        (-164, 0),
        (199, 0),
    ]:
        octs = _blank()
        base = 200
        _peak(octs, 0, 2, 100, 100, v, ring=300, diag=(base + d, base - d, base - d, base + d))
        dxx = dyy = -200
        dxy4 = 4 * d
        tr = dxx + dyy
        det16 = 16 * dxx * dyy - dxy4 * dxy4
        want = det16 > 0 and 16 * EDGE_R * tr * tr < (EDGE_R + 1) ** 2 * det16
        assert want == bool(expect), d
        assert len(_run(octs)) == expect, d


# ---------------------------------------------------------------------------
# Refinement (REQ-KP-5)
# ---------------------------------------------------------------------------


def test_refinement_half_rounds_away_from_zero():
    """REQ-KP-5: X = (c << k) + div_round((a - b) << k, 2 (a + b)), halves away from zero.

    In octave 1, a = -300, b = -100 gives (a - b) << 1 / 2(a + b) = +0.5 -> +1;
    the mirror gives -0.5 -> -1 (floor or banker's rounding would give 0).
    """
    v = 400
    for (left, right), dx in [((100, 300), 1), ((300, 100), -1), ((200, 200), 0)]:
        for axis in ("x", "y"):
            octs = _blank()
            _peak(octs, 1, 2, 50, 60, v, ring=0)
            d = octs[1].dog[2]
            d[50, 59], d[50, 61] = (left, right) if axis == "x" else (200, 200)
            d[49, 60], d[51, 60] = (left, right) if axis == "y" else (200, 200)
            got = _run(octs)
            assert len(got) == 1
            X, Y = got[0][5], got[0][6]
            if axis == "x":
                assert (120 + dx, 100) == (X, Y)
            else:
                assert (120, 100 + dx) == (X, Y)


def test_refinement_independent_formula_random():
    """REQ-KP-5: random neighbour values at every octave against Python-int div_round."""
    rng = np.random.default_rng(21)
    from fractions import Fraction

    def rnd(q: Fraction) -> int:  # nearest, halves away from zero
        n = abs(q)
        f = int(n + Fraction(1, 2))
        return f if q >= 0 else -f

    checked = 0
    for _ in range(60):
        k = int(rng.integers(0, 3))
        v = int(rng.integers(200, 1000))
        a = -int(rng.integers(1, v // 2))
        b = -int(rng.integers(1, v // 2))
        ay = -int(rng.integers(1, v // 2))
        by = -int(rng.integers(1, v // 2))
        octs = _blank()
        r, c = 60 >> k << 1, 70 >> k << 1
        d = octs[k].dog[1]
        d[r, c] = v
        d[r, c - 1], d[r, c + 1], d[r - 1, c], d[r + 1, c] = v + a, v + b, v + ay, v + by
        got = _run(octs, 1)
        # the edge test may reject strongly anisotropic draws; refine only what passed
        if not got:
            continue
        X, Y = got[0][5], got[0][6]
        assert (c << k) + rnd(Fraction((a - b) * 2**k, 2 * (a + b))) == X
        assert (r << k) + rnd(Fraction((ay - by) * 2**k, 2 * (ay + by))) == Y
        # "at most half an octave pixel" (one pixel in octave 0, where 1/2 rounds away)
        assert abs(X - (c << k)) <= max((1 << k) // 2, 1)
        assert abs(Y - (r << k)) <= max((1 << k) // 2, 1)
        checked += 1
    assert checked >= 20


def test_div_round_convention():
    """REQ-KP-5 (SPEC conventions): div_round rounds to nearest, halves away from zero."""
    rng = np.random.default_rng(0)
    a = rng.integers(-10_000, 10_000, 5000)
    b = rng.integers(-300, 300, 5000)
    b[b == 0] = 7
    want = [
        (1 if (x > 0) == (y > 0) or x == 0 else -1) * ((2 * abs(x) + abs(y)) // (2 * abs(y)))
        for x, y in zip(a.tolist(), b.tolist(), strict=True)
    ]
    want = [0 if x == 0 else w for x, w in zip(a.tolist(), want, strict=True)]
    assert div_round(a, b).tolist() == want
    assert div_round(np.array([1, -1, 3, -3, 5]), np.array([2, 2, -2, -2, 2])).tolist() == [
        1,
        -1,
        -2,
        2,
        3,
    ]


# ---------------------------------------------------------------------------
# Order (REQ-KP-6)
# ---------------------------------------------------------------------------


def test_order_emission_line_then_octave_column_layer():
    """REQ-KP-6: sorted by (E, k, c, i), E = (r + 80) << k; E ties go to the lower octave."""
    v = T_DEFAULT + 30
    octs = _blank()
    # E(k=0, r=120) = 200 = E(k=1, r=20): the tie goes to octave 0
    _peak(octs, 1, 2, 20, 40, v)  # E 200, k 1
    _peak(octs, 0, 1, 120, 200, v)  # E 200, k 0, c 200, i 1
    _peak(octs, 0, 3, 120, 30, v)  # E 200, k 0, c 30, i 3
    _peak(octs, 0, 1, 121, 20, -v)  # E 201
    _peak(octs, 0, 2, 119, 220, v)  # E 199
    # same pixel in layers 1 and 3 (layer 2 between them is 0 there)
    _peak(octs, 0, 3, 120, 100, v)
    _peak(octs, 0, 1, 120, 100, v + 1)
    _peak(octs, 2, 1, 20, 20, v)  # E 400
    got = _run(octs)
    keys = [(g[0], g[1], g[2], g[3]) for g in got]
    assert keys == [
        (199, 0, 220, 2),
        (200, 0, 30, 3),
        (200, 0, 100, 1),
        (200, 0, 100, 3),
        (200, 0, 200, 1),
        (200, 1, 40, 2),
        (201, 0, 20, 1),
        (400, 2, 20, 1),
    ]
    assert EMIT_LAG == 80


# ---------------------------------------------------------------------------
# Exhaustive brute force
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "name,w,h", [("camera", 256, 192), ("astronaut", 256, 192), ("brick", 192, 192)]
)
@pytest.mark.parametrize("t", [T_DEFAULT, 8, 0])
def test_real_image_exhaustive(spec, name, w, h, t):
    """REQ-KP-1, REQ-KP-2, REQ-KP-3, REQ-KP-4, REQ-KP-5, REQ-KP-6: model = brute force, in order.

    Every pixel of every detection layer is tested against every SPEC condition;
    the model must return exactly those keypoints, with the same refined
    position, value and polarity, in the same order.
    """
    octs = build_pyramid(spec.real_grey(name, w, h))
    got = _tuples(detect(octs, t, w, h))
    want = spec.keypoints([o.dog for o in octs], t, w, h, MARGIN, EDGE_R, EMIT_LAG)
    assert got == want
    assert len(want) > 0


def test_real_image_keypoints_loop_check(spec):
    """REQ-KP-1..4: each returned keypoint re-checked by plain loops over its 26 neighbours."""
    w, h = 256, 192
    octs = build_pyramid(spec.real_grey("astronaut", w, h))
    det = detect(octs, T_DEFAULT, w, h)
    assert len(det) > 20
    for n in range(len(det)):
        k, i, r, c = (int(a[n]) for a in (det.octave, det.layer, det.r, det.c))
        D = [o.astype(int) for o in octs[k].dog]
        hk, wk = D[i].shape
        m = MARGIN[i]
        assert m <= r < hk - m and m <= c < wk - m
        v = int(D[i][r, c])
        assert abs(v) >= T_DEFAULT
        nbrs = [
            int(D[layer][r + du, c + dv])
            for layer in (i - 1, i, i + 1)
            for du in (-1, 0, 1)
            for dv in (-1, 0, 1)
            if not (layer == i and du == dv == 0)
        ]
        assert len(nbrs) == 26
        pol = int(det.polarity[n])
        assert all(v > x for x in nbrs) if pol == 0 else all(v < x for x in nbrs)
        L = D[i]
        dxx = L[r, c + 1] + L[r, c - 1] - 2 * v
        dyy = L[r + 1, c] + L[r - 1, c] - 2 * v
        dxy4 = L[r + 1, c + 1] - L[r + 1, c - 1] - L[r - 1, c + 1] + L[r - 1, c - 1]
        det16 = 16 * dxx * dyy - dxy4 * dxy4
        assert (det16 > 0 and 160 * (dxx + dyy) ** 2 < 121 * det16) or EDGE_R != 10
        assert abs(int(det.x[n]) - (c << k)) <= max((1 << k) // 2, 1)
        assert abs(int(det.y[n]) - (r << k)) <= max((1 << k) // 2, 1)


#: (seed, lo, hi): symmetric values, then all-negative (every maximum is negative, so
#: only minima may be keypoints) and all-positive (only maxima) stacks: REQ-KP-2's sign rule.
RANDOM_DOGS = [(1, -90, 90), (2, -90, 90), (3, -300, -30), (4, 30, 300)]


def _random_dogs(seed: int, lo: int, hi: int, w: int = 96, h: int = 80) -> list[list[np.ndarray]]:
    """Random DoG stacks with values in lo..hi: many strict extrema."""
    rng = np.random.default_rng(seed)
    return [
        [rng.integers(lo, hi + 1, (h >> k, w >> k)).astype(np.int16) for _ in range(5)]
        for k in range(4)
    ]


def _octaves(dogs) -> list[Octave]:
    return [Octave(k, [np.zeros_like(d[0])] * 6, d) for k, d in enumerate(dogs)]


@pytest.mark.parametrize("seed,lo,hi", RANDOM_DOGS)
def test_random_dog_model_keypoints_are_spec_keypoints(spec, seed, lo, hi):
    """REQ-KP-1..6 (soundness): every keypoint the model returns satisfies the SPEC, in order."""
    dogs = _random_dogs(seed, lo, hi)
    t = 20
    got = _tuples(detect(_octaves(dogs), t, 96, 80))
    want = spec.keypoints(dogs, t, 96, 80, MARGIN, EDGE_R, EMIT_LAG)
    assert len(want) > 10
    assert set(got) <= set(want)
    assert got == [x for x in want if x in set(got)]


@pytest.mark.parametrize("seed,lo,hi", RANDOM_DOGS)
def test_random_dog_exhaustive(spec, seed, lo, hi):
    """REQ-KP-2, REQ-KP-3 (completeness): every pixel meeting the SPEC conditions is returned."""
    dogs = _random_dogs(seed, lo, hi)
    t = 20
    got = _tuples(detect(_octaves(dogs), t, 96, 80))
    want = spec.keypoints(dogs, t, 96, 80, MARGIN, EDGE_R, EMIT_LAG)
    missing = [x for x in want if x not in set(got)]
    assert not missing, (
        f"{len(missing)} of {len(want)} SPEC keypoints missing, e.g. "
        f"(E, k, c, i, r, X, Y, v, polarity) = {missing[:3]}"
    )
