"""REQ-ORI-1, REQ-ORI-2: integer gradient, isqrt and the table-driven atan2q."""

from __future__ import annotations

import math

import numpy as np
import pytest

from siftqual.model.gradient import atan2q, isqrt, window_gradients

#: Largest |gx|, |gy| of a U8.4 layer (REQ-DOG-2, REQ-ORI-1).
GMAX = 4080


def _thresholds() -> np.ndarray:
    """T[1..32] straight from the REQ-ORI-2 formula (not from constants.py)."""
    return np.array(
        [round(65536 * math.tan((n - 0.5) * math.pi / 128)) for n in range(1, 33)], np.int64
    )


def _spec_atan2q_vec(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """REQ-ORI-2 vectorised, counting comparisons explicitly (no searchsorted)."""
    y = np.asarray(y, np.int64)
    x = np.asarray(x, np.int64)
    ax, ay = np.abs(x), np.abs(y)
    mx, mn = np.maximum(ax, ay), np.minimum(ax, ay)
    swap = ay > ax
    t = (mn << 16) // np.where(mx == 0, 1, mx)
    T = _thresholds()
    j = np.zeros(t.shape, np.int64)
    for n in range(32):
        j += t >= T[n]
    q = np.where(swap, 64 - j, j)
    theta = np.select(
        [(x >= 0) & (y >= 0), (x < 0) & (y >= 0), (x < 0) & (y < 0)],
        [q, 128 - q, 128 + q],
        256 - q,
    )
    theta = theta % 256
    return np.where((x == 0) & (y == 0), 0, theta)


def _true_units(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The exact angle in 1/256 turn, 0 <= a < 256."""
    return np.mod(np.arctan2(y.astype(float), x.astype(float)) * 128 / np.pi, 256)


def _circ(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = np.mod(a - b, 256.0)
    return np.minimum(d, 256.0 - d)


# ---------------------------------------------------------------------------
# isqrt (REQ-ORI-1)
# ---------------------------------------------------------------------------


def test_isqrt_exhaustive_over_gradient_range():
    """REQ-ORI-1: m = floor(sqrt(gx^2 + gy^2)) for every n in 0 .. 2 * 4080^2."""
    top = 2 * GMAX * GMAX
    step = 1 << 22
    for lo in range(0, top + 1, step):
        n = np.arange(lo, min(lo + step, top + 1), dtype=np.int64)
        m = isqrt(n)
        assert m.dtype == np.int64
        assert np.all(m * m <= n) and np.all((m + 1) * (m + 1) > n), lo


def test_isqrt_boundaries_and_random_vs_math_isqrt():
    """REQ-ORI-1: m*m - 1, m*m, m*m + 1 boundaries and random values equal math.isqrt."""
    rng = np.random.default_rng(4)
    ms = np.concatenate(
        [np.arange(0, 5000), rng.integers(0, 1 << 31, 20000), [2**31 - 1, 2**30, 94906265]]
    )
    vals = []
    for m in ms.tolist():
        vals += [m * m - 1, m * m, m * m + 1, (m + 1) * (m + 1) - 1]
    vals += rng.integers(0, 1 << 62, 20000).tolist()
    vals = [v for v in vals if 0 <= v < 1 << 62]
    got = isqrt(np.array(vals, np.int64)).tolist()
    want = [math.isqrt(v) for v in vals]
    assert got == want


# ---------------------------------------------------------------------------
# atan2q (REQ-ORI-2)
# ---------------------------------------------------------------------------


def test_atan2q_scalar_oracle_small_grid(spec):
    """REQ-ORI-2: line-by-line Python oracle over every (x, y) in [-40, 40]^2."""
    r = np.arange(-40, 41)
    yy, xx = np.meshgrid(r, r, indexing="ij")
    got = atan2q(yy.ravel(), xx.ravel()).tolist()
    want = [
        spec.atan2q(y, x) for y, x in zip(yy.ravel().tolist(), xx.ravel().tolist(), strict=True)
    ]
    assert got == want


def test_atan2q_large_grid_equals_spec_definition():
    """REQ-ORI-2: model equals the SPEC's integer definition on [-600,600]^2 and random pairs."""
    r = np.arange(-600, 601)
    yy, xx = np.meshgrid(r, r, indexing="ij")
    assert np.array_equal(atan2q(yy, xx), _spec_atan2q_vec(yy, xx))
    rng = np.random.default_rng(8)
    y = rng.integers(-GMAX, GMAX + 1, 2_000_000)
    x = rng.integers(-GMAX, GMAX + 1, 2_000_000)
    assert np.array_equal(atan2q(y, x), _spec_atan2q_vec(y, x))


def test_atan2q_is_nearest_unit():
    """REQ-ORI-2: the result is within 0.5 unit (+ table/floor slack) of the exact angle.

    The slack: t is floored and T[n] rounded, so a decision boundary moves by at
    most 1.5/65536 in tangent, i.e. < 1e-3 unit.  Away from the boundaries the
    result is exactly round(atan2(y, x) * 128 / pi) mod 256.
    """
    fine = np.arange(-300, 301)
    coarse = np.arange(-GMAX, GMAX + 1, 7)
    pairs = []
    for r in (fine, coarse):
        yy, xx = np.meshgrid(r, r, indexing="ij")
        pairs.append((yy.ravel(), xx.ravel()))
    yy = np.concatenate([p[0] for p in pairs])
    xx = np.concatenate([p[1] for p in pairs])
    nz = (xx != 0) | (yy != 0)
    yy, xx = yy[nz], xx[nz]
    got = atan2q(yy, xx)
    exact = _true_units(yy, xx)
    err = _circ(got.astype(float), exact)
    assert err.max() <= 0.5 + 1e-3, err.max()
    rounded = np.mod(np.floor(exact + 0.5), 256).astype(np.int64)
    differ = got != rounded
    # every disagreement with float rounding is a near-tie of the exact angle
    dist_to_half = np.abs(np.mod(exact, 1.0) - 0.5)
    assert np.all(dist_to_half[differ] < 1e-3), dist_to_half[differ].max()
    print(
        f"atan2q: {differ.sum()} of {yy.size} pairs differ from float rounding, all near-ties; "
        f"max error {err.max():.6f} unit"
    )


def test_atan2q_axes_origin_diagonals():
    """REQ-ORI-2: (0,0) -> 0; the axes -> 0, 64, 128, 192; 45-degree diagonals -> 32 + 64 n."""
    assert int(atan2q(np.int64(0), np.int64(0))) == 0
    for v in (1, 2, 7, 100, GMAX):
        assert atan2q(np.array([0, v, 0, -v]), np.array([v, 0, -v, 0])).tolist() == [
            0,
            64,
            128,
            192,
        ]
        assert atan2q(np.array([v, v, -v, -v]), np.array([v, -v, -v, v])).tolist() == [
            32,
            96,
            160,
            224,
        ]


def test_atan2q_range_and_symmetries():
    """REQ-ORI-2: values 0..255; mirror, 90-degree rotation and negation are exact."""
    rng = np.random.default_rng(12)
    y = rng.integers(-GMAX, GMAX + 1, 200_000)
    x = rng.integers(-GMAX, GMAX + 1, 200_000)
    a = atan2q(y, x)
    assert a.min() >= 0 and a.max() <= 255
    nz = (x != 0) | (y != 0)
    # rotating the vector by +90 degrees (x, y) -> (-y, x) adds 64
    assert np.array_equal(atan2q(x, -y)[nz], (a[nz] + 64) % 256)
    # negation adds 128
    assert np.array_equal(atan2q(-y, -x)[nz], (a[nz] + 128) % 256)
    # mirror in the x axis negates
    assert np.array_equal(atan2q(-y, x)[nz], (-a[nz]) % 256)


def test_atan2q_threshold_steps():
    """REQ-ORI-2: at x = 65536, y = T[n] - 1 gives n - 1 and y = T[n] gives n."""
    T = _thresholds()
    x = np.full(32, 65536, np.int64)
    assert atan2q(T - 1, x).tolist() == list(range(32))
    assert atan2q(T, x).tolist() == list(range(1, 33))
    # and in the swapped octant
    assert atan2q(x, T).tolist() == [64 - n for n in range(1, 33)]


# ---------------------------------------------------------------------------
# window gradients (REQ-ORI-1)
# ---------------------------------------------------------------------------


def test_window_gradients_match_scalar_definition(spec):
    """REQ-ORI-1: gx, gy central differences of L; m = isqrt, theta = atan2q(gy, gx)."""
    L = spec.oracle_pyramid(spec.real_grey("camera", 128, 64))[0]["gauss"][2]
    rng = np.random.default_rng(1)
    r = rng.integers(20, 44, 6)
    c = rng.integers(20, 108, 6)
    d = np.arange(-3, 4)
    dy, dx = (a.ravel() for a in np.meshgrid(d, d, indexing="ij"))
    mag, theta = window_gradients(L.astype(np.int16), r, c, dy, dx)
    assert mag.shape == theta.shape == (6, dy.size)
    for n in range(6):
        for p in range(dy.size):
            m, th = spec.gradient(L, int(r[n] + dy[p]), int(c[n] + dx[p]))
            assert (int(mag[n, p]), int(theta[n, p])) == (m, th)


@pytest.mark.parametrize("gx,gy,m,theta", [(3, 4, 5, 38), (-5, 0, 5, 128), (0, -7, 7, 192)])
def test_window_gradient_by_hand(gx, gy, m, theta):
    """REQ-ORI-1: a hand-built layer with a known gradient at its centre."""
    L = np.zeros((3, 3), np.int16)
    L[1, 2], L[1, 0] = max(gx, 0), max(-gx, 0)
    L[2, 1], L[0, 1] = max(gy, 0), max(-gy, 0)
    mag, th = window_gradients(L, np.array([1]), np.array([1]), np.array([0]), np.array([0]))
    assert (int(mag[0, 0]), int(th[0, 0])) == (m, theta)
    # 3-4-5: atan2(4, 3) = 53.13 degrees = 37.79 units -> 38
    assert round(math.atan2(gy, gx) * 128 / math.pi) % 256 == theta
