"""REQ-ORI-3, REQ-ORI-4, REQ-DESC-1..4: orientation and GLOH descriptor.

The oracle (conftest ``spec.orientation`` / ``spec.descriptor_raw`` /
``spec.normalise``) is a plain-loop restatement of the SPEC over one keypoint.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from siftqual.model.config import PipelineConfig
from siftqual.model.constants import (
    CLIP_SHIFT,
    DESC_GEOMETRY,
    DESC_LEN,
    DESC_MAX,
    ORI_RADIUS,
    SCALE_STEPS,
    WINDOW_GEOMETRY,
    desc_weights,
    ori_weights,
)
from siftqual.model.descriptor import describe, layer_window, normalise
from siftqual.model.keypoints import detect
from siftqual.model.orientation import dominant_orientation, second_orientation
from siftqual.model.pyramid import build_pyramid

T = PipelineConfig().contrast_threshold


def _detections(spec, name="astronaut", w=256, h=192):
    grey = spec.real_grey(name, w, h)
    octs = build_pyramid(grey)
    return octs, detect(octs, T, w, h)


def _sample(det, per_layer=4):
    """Indices of a few keypoints of every (octave, layer) present."""
    idx = []
    for k in range(4):
        for i in (1, 2, 3):
            sel = np.nonzero((det.octave == k) & (det.layer == i))[0]
            idx += sel[:per_layer].tolist()
    return idx


# ---------------------------------------------------------------------------
# Tables
# ---------------------------------------------------------------------------


WINDOWS = sorted(WINDOW_GEOMETRY)


def test_window_geometry_rule(spec):
    """REQ-DESC-1, REQ-ORI-3: (R, r0, r1, Ro) = round(n 2^((3i + t - 3)/9)), n = 10, 4, 7, 9.

    Nine windows, radii growing with the scale; no radius lies within 1e-3 of
    a half, so no rounding convention can change the table.
    """
    assert [(i, t) for i in (1, 2, 3) for t in SCALE_STEPS] == WINDOWS
    for i, t in WINDOWS:
        assert WINDOW_GEOMETRY[(i, t)] == spec.window_geometry(i, t), (i, t)
        f = 2 ** ((3 * i + t - 3) / 9)
        assert all(abs((n * f) % 1 - 0.5) > 1e-3 for n in (10, 4, 7, 9)), (i, t)
    radii = [WINDOW_GEOMETRY[key] for key in WINDOWS]
    for col in range(4):
        assert all(a[col] <= b[col] for a, b in itertools.pairwise(radii))
    assert all(r0 < r1 < R and ro < R for R, r0, r1, ro in radii)


@pytest.mark.parametrize("layer,t", WINDOWS)
def test_weight_tables(spec, layer, t):
    """REQ-ORI-3, REQ-DESC-3: wo and wd are round(255 exp(-rho2 / 2 s^2)) over rho2 = 0..R^2."""
    ro = ORI_RADIUS[(layer, t)]
    R = DESC_GEOMETRY[(layer, t)][0]
    assert ori_weights(layer, t).tolist() == spec.weight_table(
        ro, 1.5 * spec.window_scale(layer, t)
    )
    assert desc_weights(layer, t).tolist() == spec.weight_table(R, R / 2)
    assert ori_weights(layer, t)[0] == desc_weights(layer, t)[0] == 255
    assert all(0 <= w <= 255 for w in desc_weights(layer, t).tolist())


@pytest.mark.parametrize("layer,t", WINDOWS)
def test_window_tables(spec, layer, t):
    """REQ-DESC-1, REQ-DESC-2, REQ-ORI-3: the disc, its rings and the orientation sub-disc."""
    R, r0, r1 = DESC_GEOMETRY[(layer, t)]
    win = layer_window(layer, t)
    pts = sorted(zip(win.dy.tolist(), win.dx.tolist(), strict=True))
    disc = sorted(
        (dy, dx) for dy in range(-R, R + 1) for dx in range(-R, R + 1) if dy * dy + dx * dx <= R * R
    )
    assert pts == disc
    for dy, dx, rho2, phi, ring, in_ori in zip(
        win.dy.tolist(),
        win.dx.tolist(),
        win.rho2.tolist(),
        win.phi.tolist(),
        win.ring.tolist(),
        win.in_ori.tolist(),
        strict=True,
    ):
        assert rho2 == dy * dy + dx * dx
        assert phi == spec.atan2q(dy, dx)
        assert ring == (0 if rho2 <= r0 * r0 else 1 if rho2 <= r1 * r1 else 2)
        assert in_ori == (rho2 <= ORI_RADIUS[(layer, t)] ** 2)


# ---------------------------------------------------------------------------
# Orientation (REQ-ORI-3..5)
# ---------------------------------------------------------------------------


def test_orientation_and_descriptor_equal_loop_oracle(spec):
    """REQ-ORI-1, REQ-ORI-3..5, REQ-DESC-1, REQ-DESC-2, REQ-DESC-3, REQ-DESC-4.

    A few keypoints of every octave and layer of a real image, recomputed with
    plain loops over the SPEC formulas: H, theta_k, h and q all equal exactly,
    and so do the second orientation and its descriptor where there is one.
    """
    octs, det = _detections(spec)
    idx = _sample(det)
    layers_seen = set()
    steps_seen = set()
    seconds = 0
    for n in idx:
        k, i, r, c, t = (int(a[n]) for a in (det.octave, det.layer, det.r, det.c, det.step))
        L = octs[k].gauss[i]
        got = describe(L, i, np.array([r]), np.array([c]), np.array([t]))
        ro = spec.window_geometry(i, t)[3]
        H, theta_k = spec.orientation(L.astype(np.int64), r, c, i, ro, t)
        assert got.ori_hist[0].tolist() == H, (k, i, r, c)
        assert int(got.theta_k[0]) == theta_k, (k, i, r, c)
        R, r0, r1, _ = spec.window_geometry(i, t)
        h = spec.descriptor_raw(L.astype(np.int64), r, c, theta_k, R, r0, r1)
        assert got.raw[0].tolist() == h, (k, i, r, c)
        assert got.desc[0].tolist() == spec.normalise(h, CLIP_SHIFT), (k, i, r, c)
        theta_2 = spec.ori_second(H)
        assert bool(got.has2[0]) == (theta_2 is not None), (k, i, r, c)
        if theta_2 is not None:
            seconds += 1
            assert int(got.theta2[0]) == theta_2, (k, i, r, c)
            h2 = spec.descriptor_raw(L.astype(np.int64), r, c, theta_2, R, r0, r1)
            assert got.desc2[0].tolist() == spec.normalise(h2, CLIP_SHIFT), (k, i, r, c)
        else:
            assert int(got.theta2[0]) == 0 and not got.desc2[0].any()
        layers_seen.add((k, i))
        steps_seen.add(t)
    assert len(idx) >= 12 and {i for _, i in layers_seen} == {1, 2, 3}
    assert steps_seen == set(SCALE_STEPS)
    assert 0 < seconds < len(idx)


def test_orientation_oracle_on_random_layers(spec):
    """REQ-ORI-3, REQ-ORI-4: random U8.4 layers (every bin, ties and wrap-arounds exercised)."""
    rng = np.random.default_rng(17)
    for trial in range(18):
        L = rng.integers(0, 4081, (40, 40)).astype(np.int16)
        if trial % 3 == 0:  # smooth layers give a single strong peak
            L = (np.cumsum(np.cumsum(rng.integers(-3, 4, (40, 40)), 0), 1) + 2000).clip(0, 4080)
            L = L.astype(np.int16)
        i, t = 1 + trial % 3, SCALE_STEPS[(trial // 3) % 3]
        r = c = 20
        got = describe(L, i, np.array([r]), np.array([c]), np.array([t]))
        R, r0, r1, ro = spec.window_geometry(i, t)
        H, theta_k = spec.orientation(L.astype(np.int64), r, c, i, ro, t)
        assert got.ori_hist[0].tolist() == H
        assert int(got.theta_k[0]) == theta_k
        h = spec.descriptor_raw(L.astype(np.int64), r, c, theta_k, R, r0, r1)
        assert got.raw[0].tolist() == h
        assert got.desc[0].tolist() == spec.normalise(h, CLIP_SHIFT)


def test_dominant_orientation_random_histograms(spec):
    """REQ-ORI-4: smoothing (indices mod 32), lowest maximum, parabola offset, & 255."""
    rng = np.random.default_rng(3)
    hists = [rng.integers(0, 1000, 32) for _ in range(3000)]
    hists += [rng.integers(0, 3, 32) for _ in range(2000)]  # many ties
    hists += [np.eye(32, dtype=np.int64)[b] * 7 for b in range(32)]  # single spikes, wrap
    arr = np.array(hists, np.int64)
    got = dominant_orientation(arr).tolist()
    assert got == [spec.ori_peak(h.tolist()) for h in arr]


def test_dominant_orientation_by_hand():
    """REQ-ORI-4: hand-worked histograms."""

    def h(**bins):
        a = np.zeros(32, np.int64)
        for b, v in bins.items():
            a[int(b[1:])] = v
        return a

    # single spike in bin 5: Hs symmetric about 5, off = 0 -> 40
    assert dominant_orientation(h(b5=10)[None]).tolist() == [40]
    # spike in bin 0 wraps: Hs[31] = Hs[1] -> 0
    assert dominant_orientation(h(b0=10)[None]).tolist() == [0]
    # spike in bin 31 -> 248
    assert dominant_orientation(h(b31=10)[None]).tolist() == [248]
    # two equal bins 3 and 4: Hs[3] = Hs[4] = 10 * (6 + 4) = 100, lowest index 3;
    # l = Hs[2] = 10*(4+1) = 50, u = Hs[4] = 100, den = 50 - 200 + 100 = -50,
    # off = div_round(4 * (50 - 100), -50) = 4 -> 24 + 4 = 28
    assert dominant_orientation(h(b3=10, b4=10)[None]).tolist() == [28]
    # all zero: den = 0 -> 0
    assert dominant_orientation(np.zeros((1, 32), np.int64)).tolist() == [0]
    # negative offset below bin 0 wraps to 255 and below: bins 31, 0 equal -> Hs[0] first max?
    # Hs[31] = Hs[0]; lowest index is 0; l = Hs[31] = 100, u = Hs[1] = 50 -> off = -4 -> 252
    assert dominant_orientation(h(b31=10, b0=10)[None]).tolist() == [252]


def test_second_orientation_random_histograms(spec):
    """REQ-ORI-5: peaks, the three bins around b* left out, the 5/8 bound, ties, wrap."""
    rng = np.random.default_rng(5)
    hists = [rng.integers(0, 1000, 32) for _ in range(3000)]
    hists += [rng.integers(0, 3, 32) for _ in range(2000)]  # plateaus and ties
    two = np.zeros((1000, 32), np.int64)  # two spikes: the bound decides
    rows = np.arange(1000)
    two[rows, rng.integers(0, 32, 1000)] = 80
    two[rows, rng.integers(0, 32, 1000)] += rng.integers(30, 80, 1000)
    arr = np.vstack([np.array(hists, np.int64), two, np.zeros((1, 32), np.int64)])
    has, theta = second_orientation(arr)
    want = [spec.ori_second(h.tolist()) for h in arr]
    assert has.tolist() == [w is not None for w in want]
    assert theta.tolist() == [0 if w is None else w for w in want]
    assert 0.05 < has.mean() < 0.95


def test_second_orientation_by_hand():
    """REQ-ORI-5: hand-worked histograms on both sides of 8 Hs[b2] >= 5 Hs[b*]."""

    def h(**bins):
        a = np.zeros(32, np.int64)
        for b, v in bins.items():
            a[int(b[1:])] = v
        return a

    # spikes 16 in bin 5 and 10 in bin 20: Hs = 6 * spike at the peaks, 8 * 60 >= 5 * 96
    has, theta = second_orientation(h(b5=16, b20=10)[None])
    assert has.tolist() == [True] and theta.tolist() == [160]
    # 9 instead of 10: 8 * 54 = 432 < 480, no second orientation
    has, theta = second_orientation(h(b5=16, b20=9)[None])
    assert has.tolist() == [False] and theta.tolist() == [0]
    # a neighbour of b* is never the second peak, however strong
    has, _ = second_orientation(h(b5=16, b6=15)[None])
    assert has.tolist() == [False]
    # wrap: spikes in bins 0 and 31 are neighbours (Hs 156, 154); bin 16 (Hs 120) is second
    has, theta = second_orientation(h(b0=16, b31=15, b16=20)[None])
    assert has.tolist() == [True] and theta.tolist() == [128]
    # a single spike has no second orientation
    assert second_orientation(h(b9=10)[None])[0].tolist() == [False]


# ---------------------------------------------------------------------------
# Descriptor layout (REQ-DESC-2, REQ-DESC-3)
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("gx,gy", [(40, 0), (0, 40), (30, 17), (-25, 9), (7, -50)])
def test_constant_gradient_layout(spec, gx, gy):
    """REQ-DESC-2, REQ-DESC-3: a ramp has one gradient angle; h lands in bins 8sb+o, 8sb+o+1.

    On L = (gx x + gy y) / 2 every central difference is (gx, gy); the
    orientation histogram is a single spike, so theta_k = 8 (theta >> 3) and
    rel = theta & 7: only orientation bins 0 and 1 of each spatial bin are
    filled, in the ratio (32 - f) : f, weighted by the sum of ws * wd * m per
    bin (ws: the sample's sector share).
    """
    yy, xx = np.mgrid[0:40, 0:40]
    L = ((gx * xx + gy * yy) // 1 + 3000).astype(np.int16)  # differences are 2 gx, 2 gy
    i, r, c = 3, 20, 20
    got = describe(L, i, np.array([r]), np.array([c]), np.array([0]))
    m = math.isqrt(4 * gx * gx + 4 * gy * gy)
    theta = spec.atan2q(2 * gy, 2 * gx)
    assert int(got.theta_k[0]) == 8 * (theta >> 3)
    f = theta & 7
    R, r0, r1 = DESC_GEOMETRY[(i, 0)]
    wd = spec.weight_table(R, R / 2)
    per_sb = [0] * 17
    for dy in range(-R, R + 1):
        for dx in range(-R, R + 1):
            rho2 = dy * dy + dx * dx
            if rho2 > R * R:
                continue
            rs = (spec.atan2q(dy, dx) - 8 * (theta >> 3) - 16) & 255
            s, g = rs >> 5, rs & 31
            if rho2 <= r0 * r0:
                per_sb[0] += 32 * wd[rho2] * m
                continue
            first = 1 if rho2 <= r1 * r1 else 9
            per_sb[first + s] += (32 - g) * wd[rho2] * m
            per_sb[first + ((s + 1) & 7)] += g * wd[rho2] * m
    want = np.zeros(DESC_LEN, np.int64)
    for sb in range(17):
        want[8 * sb] = per_sb[sb] * (32 - f)
        want[8 * sb + 1] += per_sb[sb] * f
    assert got.raw[0].tolist() == want.tolist()


def test_sector_rotates_with_theta_k(spec):
    """REQ-DESC-2: s = ((phi - theta_k) & 255) >> 5; the centre disc ignores theta_k."""
    rng = np.random.default_rng(5)
    L = rng.integers(0, 4081, (40, 40)).astype(np.int16)
    win = layer_window(2, 0)
    from siftqual.model.descriptor import raw_histogram
    from siftqual.model.gradient import window_gradients

    mag, theta = window_gradients(L, np.array([20]), np.array([20]), win.dy, win.dx)
    R, r0, r1 = DESC_GEOMETRY[(2, 0)]
    for tk in (0, 31, 32, 100, 224, 255):
        got = raw_histogram(mag, theta, np.array([tk]), win)[0].tolist()
        want = spec.descriptor_raw(L.astype(np.int64), 20, 20, tk, R, r0, r1)
        assert got == want, tk


# ---------------------------------------------------------------------------
# Normalisation (REQ-DESC-4)
# ---------------------------------------------------------------------------


def test_normalise_random_against_oracle(spec):
    """REQ-DESC-4: clip at S >> CLIP_SHIFT, q = min(8191, (h' << 16) // S')."""
    rng = np.random.default_rng(9)
    rows = [rng.integers(0, 10**6, DESC_LEN) for _ in range(300)]
    rows += [rng.integers(0, 2, DESC_LEN) * rng.integers(0, 10**9, DESC_LEN) for _ in range(300)]
    rows += [
        np.where(np.arange(DESC_LEN) == j, 10**9, rng.integers(0, 5, DESC_LEN))
        for j in range(DESC_LEN)
    ]
    h = np.array(rows, np.int64)
    got = normalise(h)
    assert got.dtype == np.uint16
    assert got.tolist() == [spec.normalise(r.tolist(), CLIP_SHIFT) for r in h]


def test_normalise_properties():
    """REQ-DESC-4: sum q <= 65536, q <= 8191, all zero when S = 0 or S' = 0."""
    rng = np.random.default_rng(10)
    h = rng.integers(0, 10**8, (2000, DESC_LEN)) * (rng.random((2000, DESC_LEN)) < 0.3)
    q = normalise(h).astype(np.int64)
    assert q.max() <= DESC_MAX == 8191
    assert q.sum(axis=1).max() <= 65536
    # hence every REQ-MATCH-4 distance between two descriptors is at most 131072
    assert np.abs(q[:200, None, :] - q[None, :200, :]).sum(axis=2).max() <= 131072
    # S = 0
    assert not normalise(np.zeros((1, DESC_LEN), np.int64)).any()
    # S > 0 but S >> CLIP_SHIFT = 0: every h' is 0, S' = 0
    tiny = np.zeros((1, DESC_LEN), np.int64)
    tiny[0, :3] = [1, 2, (1 << CLIP_SHIFT) - 4]
    assert tiny.sum() >> CLIP_SHIFT == 0
    assert not normalise(tiny).any()
    # a single dominant gradient is clipped to S >> CLIP_SHIFT
    spike = np.ones((1, DESC_LEN), np.int64)
    spike[0, 7] = 10**9
    q = normalise(spike)[0].astype(np.int64)
    s2 = (DESC_LEN - 1) + (spike.sum() >> CLIP_SHIFT)
    assert q[7] == min(8191, ((spike.sum() >> CLIP_SHIFT) << 16) // s2)
    assert q[0] == (1 << 16) // s2


def test_real_descriptors_properties(spec):
    """REQ-DESC-4: every descriptor of a real frame: 13-bit values, sum <= 65536, non-zero."""
    octs, det = _detections(spec, "camera", 256, 192)
    sums = []
    for k in range(4):
        for i in (1, 2, 3):
            sel = np.nonzero((det.octave == k) & (det.layer == i))[0]
            if sel.size:
                d = describe(octs[k].gauss[i], i, det.r[sel], det.c[sel], det.step[sel])
                q = d.desc.astype(np.int64)
                assert q.max() <= 8191 and (q.sum(axis=1) <= 65536).all()
                assert (d.theta_k >= 0).all() and (d.theta_k <= 255).all()
                # where no value hit the 8191 cap, only the floors lose: < 1 per bin
                uncapped = q.max(axis=1) < 8191
                assert (q.sum(axis=1)[uncapped] > 65536 - 136).all()
                sums += q.sum(axis=1).tolist()
    assert len(sums) == len(det) and min(sums) > 0


# ---------------------------------------------------------------------------
# Rotation by 90 degrees
# ---------------------------------------------------------------------------


def _describe_all(octs, det):
    theta = np.zeros(len(det), np.int64)
    desc = np.zeros((len(det), DESC_LEN), np.int64)
    hs_tie = np.zeros(len(det), bool)
    for k in range(4):
        for i in (1, 2, 3):
            sel = np.nonzero((det.octave == k) & (det.layer == i))[0]
            if sel.size:
                d = describe(octs[k].gauss[i], i, det.r[sel], det.c[sel], det.step[sel])
                theta[sel] = d.theta_k
                desc[sel] = d.desc
                h = d.ori_hist
                hs = sum(
                    c * np.roll(h, s, axis=1) for s, c in ((2, 1), (1, 4), (0, 6), (-1, 4), (-2, 1))
                )
                hs_tie[sel] = (hs == hs.max(axis=1, keepdims=True)).sum(axis=1) > 1
    return theta, desc, hs_tie


def test_rotation_by_90_degrees(spec):
    """REQ-ORI-1..4, REQ-DESC-1..4, REQ-KP-3: np.rot90 moves theta_k by -64 (mod 256).

    np.rot90 maps (r, c) to (W-1-c, r) and a gradient (gx, gy) to (gy, -gx):
    the angle decreases by a quarter turn.  In octave 0 the integer pyramid,
    the detector, atan2q (exact under 90-degree rotation), the disc, the rings
    and the sectors are all rotation-equivariant, so the SPEC guarantees the
    same keypoints, theta_k - 64 and identical descriptors (unless the smoothed
    orientation histogram has a tied maximum: "lowest index" breaks it
    differently).  Octaves 1-3 decimate on even rows and columns, which a
    rotation of an even-sized image maps to odd columns: only closeness there.
    """
    w = 192
    grey = spec.real_grey("astronaut", w, w)
    rot = np.ascontiguousarray(np.rot90(grey))
    o1, o2 = build_pyramid(grey), build_pyramid(rot)
    # the octave-0 pyramid is exactly rotated
    for a, b in zip(o1[0].gauss, o2[0].gauss, strict=True):
        assert np.array_equal(np.rot90(a), b)
    d1, d2 = detect(o1, T, w, w), detect(o2, T, w, w)
    t1, q1, tie1 = _describe_all(o1, d1)
    t2, q2, _ = _describe_all(o2, d2)
    key2 = {
        (int(d2.octave[n]), int(d2.layer[n]), int(d2.r[n]), int(d2.c[n])): n for n in range(len(d2))
    }

    # octave 0: exact correspondence
    n0 = 0
    for n in np.nonzero(d1.octave == 0)[0]:
        i, r, c = int(d1.layer[n]), int(d1.r[n]), int(d1.c[n])
        m = key2.pop((0, i, w - 1 - c, r))
        assert int(d2.polarity[m]) == int(d1.polarity[n])
        if not tie1[n]:
            assert int(t2[m]) == (int(t1[n]) - 64) % 256, (i, r, c)
            assert np.array_equal(q1[n], q2[m]), (i, r, c)
        n0 += 1
    assert n0 >= 10
    assert not [kk for kk in key2 if kk[0] == 0]  # nothing extra in the rotated octave 0

    # octaves 1-3: nearest keypoint of the same octave and layer, by refined position
    dtheta, dist, unrelated = [], [], []
    for n in np.nonzero(d1.octave > 0)[0]:
        k, i = int(d1.octave[n]), int(d1.layer[n])
        X, Y = int(d1.x[n]), int(d1.y[n])
        Xr, Yr = Y, w - 1 - X
        cand = np.nonzero((d2.octave == k) & (d2.layer == i))[0]
        if not cand.size:
            continue
        dd = np.hypot(d2.x[cand] - Xr, d2.y[cand] - Yr)
        m = cand[np.argmin(dd)]
        if dd.min() > 1 << k:
            continue
        dtheta.append(((int(t2[m]) - int(t1[n]) + 64 + 128) % 256) - 128)
        dist.append(int(np.abs(q1[n] - q2[m]).sum()))
        other = cand[np.argmax(dd)]
        unrelated.append(int(np.abs(q1[n] - q2[other]).sum()))
    print(
        f"rot90: octave 0 {n0} keypoints exact; octaves 1-3 {len(dist)} pairs, "
        f"|dtheta| median {np.median(np.abs(dtheta)):.1f} units, "
        f"L1 median {np.median(dist):.0f} (unrelated pairs {np.median(unrelated):.0f})"
    )
    assert len(dist) >= 5
    assert np.median(np.abs(dtheta)) <= 8
    assert np.median(dist) < 0.5 * np.median(unrelated)
