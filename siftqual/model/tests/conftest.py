"""Independent oracles for the reference-model tests, written from dut/SPEC.md.

Nothing here imports the model: every function restates a SPEC clause in the
plainest form (Python integers, scipy, explicit loops) so that a test compares
two implementations that share only the SPEC text.  The Gaussian kernels are
parsed from the SPEC's table, not taken from ``constants.py``.

Tests reach these helpers through the ``spec`` fixture (``--import-mode=
importlib`` does not put this folder on ``sys.path``).
"""

from __future__ import annotations

import math
import re
from functools import cache, lru_cache
from pathlib import Path
from types import SimpleNamespace

import cv2
import numpy as np
import pytest
from scipy import ndimage

SPEC_PATH = Path(__file__).resolve().parents[3] / "dut" / "SPEC.md"


@lru_cache(maxsize=1)
def spec_text() -> str:
    return SPEC_PATH.read_text(encoding="utf-8")


@lru_cache(maxsize=1)
def spec_kernels() -> dict[str, tuple[int, ...]]:
    """The REQ-DOG-3 table: ``{'K_init': taps, 'K_1': taps, ...}``."""
    rows = re.findall(
        r"^\|\s*`(K_\w+)`\s*\|\s*([\d.]+)\s*\|\s*(\d+)\s*\|\s*([\d ]+?)\s*\|\s*$",
        spec_text(),
        flags=re.MULTILINE,
    )
    return {name: tuple(int(t) for t in taps.split()) for name, _s, _r, taps in rows}


# ---------------------------------------------------------------------------
# Conventions
# ---------------------------------------------------------------------------


def sign(v: int) -> int:
    return (v > 0) - (v < 0)


def div_round(a: int, b: int) -> int:
    """SPEC conventions: quotient rounded to nearest, halves away from zero."""
    a, b = int(a), int(b)
    assert b != 0
    return sign(a) * sign(b) * ((2 * abs(a) + abs(b)) // (2 * abs(b)))


# ---------------------------------------------------------------------------
# REQ-BAYER-1 mosaic, images
# ---------------------------------------------------------------------------


def mosaic_rggb(rgb: np.ndarray) -> np.ndarray:
    """Sample an (H, W, 3) RGB image on the RGGB pattern (REQ-BAYER-1, REQ-CAM-2)."""
    h, w, _ = rgb.shape
    m = np.empty((h, w), np.uint8)
    m[0::2, 0::2] = rgb[0::2, 0::2, 0]
    m[0::2, 1::2] = rgb[0::2, 1::2, 1]
    m[1::2, 0::2] = rgb[1::2, 0::2, 1]
    m[1::2, 1::2] = rgb[1::2, 1::2, 2]
    return m


@cache
def real_grey(name: str, w: int, h: int) -> np.ndarray:
    """A bundled scikit-image photograph, area-resized to w x h grey uint8."""
    from skimage import data

    img = getattr(data, name)()
    if img.ndim == 3:
        img = cv2.cvtColor(img, cv2.COLOR_RGB2GRAY)
    out = cv2.resize(img, (w, h), interpolation=cv2.INTER_AREA)
    out.setflags(write=False)
    return out


# ---------------------------------------------------------------------------
# REQ-DOG-3..5 pyramid oracle (scipy, int64)
# ---------------------------------------------------------------------------


def blur_sum(x: np.ndarray, taps: tuple[int, ...]) -> np.ndarray:
    """``S`` of REQ-DOG-4: vertical then horizontal correlation, replicated border."""
    k = np.asarray(taps, dtype=np.int64)
    x = np.asarray(x, dtype=np.int64)
    v = ndimage.correlate1d(x, k, axis=0, mode="nearest", output=np.int64)
    return ndimage.correlate1d(v, k, axis=1, mode="nearest", output=np.int64)


def blur_sum_loops(x: np.ndarray, taps: tuple[int, ...]) -> np.ndarray:
    """The same sum written as the SPEC's double sum over clamped indices (tiny images)."""
    x = np.asarray(x, dtype=np.int64)
    h, w = x.shape
    r = len(taps) // 2
    ks = [int(t) for t in taps]
    out = np.zeros((h, w), np.int64)
    for yy in range(h):
        for xx in range(w):
            s = 0
            for u in range(-r, r + 1):
                row = min(max(yy + u, 0), h - 1)
                for v in range(-r, r + 1):
                    col = min(max(xx + v, 0), w - 1)
                    s += ks[u + r] * ks[v + r] * int(x[row, col])
            out[yy, xx] = s
    return out


def oracle_pyramid(grey: np.ndarray) -> list[dict[str, list[np.ndarray]]]:
    """G[k][0..5] and D[k][0..4] as int64, from the SPEC's kernel table."""
    kern = spec_kernels()
    octaves = []
    base = (blur_sum(grey, kern["K_init"]) + (1 << 15)) >> 16
    for _k in range(4):
        g = [base]
        for i in range(1, 6):
            g.append((blur_sum(g[-1], kern[f"K_{i}"]) + (1 << 19)) >> 20)
        d = [g[i + 1] - g[i] for i in range(5)]
        octaves.append({"gauss": g, "dog": d})
        base = g[3][0::2, 0::2]
    return octaves


# ---------------------------------------------------------------------------
# REQ-KP brute force
# ---------------------------------------------------------------------------


def spec_keypoints(
    dogs: list[list[np.ndarray]],
    threshold: int,
    width: int,
    height: int,
    margins: dict[int, int] | None = None,
    edge_r: int = 10,
    emit_lag: int = 80,
) -> list[tuple]:
    """Every (E, k, c, i, r, X, Y, v, polarity, t) satisfying REQ-KP-1..5, sorted per REQ-KP-6.

    Vectorised over pixels with 26 explicit shifted comparisons (no morphology).
    ``margins`` is M_i per layer, by default R_{i,+1} + 1 of the SPEC's window table.
    """
    if margins is None:
        margins = {i: window_geometry(i, 1)[0] + 1 for i in (1, 2, 3)}
    out = []
    for k, dog in enumerate(dogs):
        for i in (1, 2, 3):
            margin = margins[i]
            D = np.asarray(dog[i], dtype=np.int64)
            hk, wk = D.shape
            if hk - 2 * margin <= 0 or wk - 2 * margin <= 0:
                continue
            rows = slice(margin, hk - margin)
            cols = slice(margin, wk - margin)
            v = D[rows, cols]
            # REQ-KP-2: a maximum needs v >= T, a minimum v <= -T
            gt = v >= threshold
            lt = v <= -threshold
            for layer in (i - 1, i, i + 1):
                L = np.asarray(dog[layer], dtype=np.int64)
                for du in (-1, 0, 1):
                    for dv in (-1, 0, 1):
                        if layer == i and du == 0 and dv == 0:
                            continue
                        nb = L[margin + du : hk - margin + du, margin + dv : wk - margin + dv]
                        gt &= v > nb
                        lt &= v < nb
            rr, cc = np.nonzero(gt | lt)
            for r0, c0 in zip(rr.tolist(), cc.tolist(), strict=True):
                r, c = r0 + margin, c0 + margin
                val = int(D[r, c])
                pol = 0 if gt[r0, c0] else 1
                dxx = int(D[r, c + 1] + D[r, c - 1]) - 2 * val
                dyy = int(D[r + 1, c] + D[r - 1, c]) - 2 * val
                dxy4 = int(D[r + 1, c + 1] - D[r + 1, c - 1] - D[r - 1, c + 1] + D[r - 1, c - 1])
                tr = dxx + dyy
                det16 = 16 * dxx * dyy - dxy4 * dxy4
                if det16 <= 0 or 16 * edge_r * tr * tr >= (edge_r + 1) ** 2 * det16:
                    continue
                a, b = int(D[r, c - 1]) - val, int(D[r, c + 1]) - val
                X = min(max((c << k) + div_round((a - b) * (1 << k), 2 * (a + b)), 0), width - 1)
                a, b = int(D[r - 1, c]) - val, int(D[r + 1, c]) - val
                Y = min(max((r << k) + div_round((a - b) * (1 << k), 2 * (a + b)), 0), height - 1)
                a = int(dog[i - 1][r, c]) - val
                b = int(dog[i + 1][r, c]) - val
                t = div_round(3 * (a - b), 2 * (a + b))  # REQ-KP-5 scale step
                E = (r + emit_lag) << k
                out.append((E, k, c, i, r, X, Y, val, pol, t))
    out.sort(key=lambda t: t[:4])
    return out


# ---------------------------------------------------------------------------
# REQ-ORI-1..2 integer gradient
# ---------------------------------------------------------------------------


@lru_cache(maxsize=1)
def atan_thresholds() -> tuple[int, ...]:
    """T[1..32] of REQ-ORI-2 (index 0 unused)."""
    return (0, *(round(65536 * math.tan((n - 0.5) * math.pi / 128)) for n in range(1, 33)))


def atan2q(y: int, x: int) -> int:
    """REQ-ORI-2 line by line, Python integers."""
    y, x = int(y), int(x)
    if x == 0 and y == 0:
        return 0
    mx, mn = max(abs(x), abs(y)), min(abs(x), abs(y))
    swap = abs(y) > abs(x)
    t = (mn << 16) // mx
    T = atan_thresholds()
    j = sum(1 for n in range(1, 33) if t >= T[n])
    q = 64 - j if swap else j
    if x >= 0 and y >= 0:
        theta = q
    elif x < 0 and y >= 0:
        theta = 128 - q
    elif x < 0 and y < 0:
        theta = 128 + q
    else:
        theta = 256 - q
    return theta % 256


def gradient(L: np.ndarray, y: int, x: int) -> tuple[int, int]:
    """(m, theta) of REQ-ORI-1 at one pixel."""
    gx = int(L[y, x + 1]) - int(L[y, x - 1])
    gy = int(L[y + 1, x]) - int(L[y - 1, x])
    return math.isqrt(gx * gx + gy * gy), atan2q(gy, gx)


# ---------------------------------------------------------------------------
# REQ-ORI-3..4 and REQ-DESC-1..4, plain loops over one keypoint
# ---------------------------------------------------------------------------


def weight_table(radius: int, sigma_w: float) -> list[int]:
    return [round(255 * math.exp(-rho2 / (2 * sigma_w * sigma_w))) for rho2 in range(radius**2 + 1)]


def window_scale(i: int, t: int = 0) -> float:
    """s_{i,t} of REQ-DESC-1."""
    return 1.6 * 2 ** ((3 * i + t) / 9)


def window_geometry(i: int, t: int) -> tuple[int, int, int, int]:
    """(R, r0, r1, Ro) of layer ``i``, step ``t``: round(n * 2^((3i + t - 3)/9)), REQ-DESC-1."""
    f = 2 ** ((3 * i + t - 3) / 9)
    return tuple(round(n * f) for n in (10, 4, 7, 9))  # type: ignore[return-value]


def orientation(
    L: np.ndarray, r: int, c: int, layer: int, ro: int, t: int = 0
) -> tuple[list[int], int]:
    """(H, theta_k) of REQ-ORI-3/4 for one keypoint of detection layer ``layer``, step ``t``."""
    wo = weight_table(ro, 1.5 * window_scale(layer, t))
    H = [0] * 32
    for dy in range(-ro, ro + 1):
        for dx in range(-ro, ro + 1):
            rho2 = dx * dx + dy * dy
            if rho2 > ro * ro:
                continue
            m, th = gradient(L, r + dy, c + dx)
            H[th >> 3] += wo[rho2] * m
    return H, ori_peak(H)


def _smooth(H: list[int]) -> list[int]:
    return [
        H[(b - 2) % 32] + 4 * H[(b - 1) % 32] + 6 * H[b] + 4 * H[(b + 1) % 32] + H[(b + 2) % 32]
        for b in range(32)
    ]


def _vertex(Hs: list[int], b: int) -> int:
    lo, hi, up = Hs[(b - 1) % 32], Hs[b], Hs[(b + 1) % 32]
    den = lo - 2 * hi + up
    off = 0 if den == 0 else div_round(4 * (lo - up), den)
    return (8 * b + off) & 255


def ori_peak(H: list[int]) -> int:
    """theta_k of REQ-ORI-4 from a 32-bin histogram."""
    Hs = _smooth(H)
    return _vertex(Hs, Hs.index(max(Hs)))


def ori_second(H: list[int]) -> int | None:
    """theta_2 of REQ-ORI-5 from a 32-bin histogram, None without a second orientation."""
    Hs = _smooth(H)
    bstar = Hs.index(max(Hs))
    best: int | None = None
    for b in range(32):
        if (b - bstar) % 32 in (31, 0, 1):
            continue
        is_peak = Hs[b] > Hs[(b - 1) % 32] and Hs[b] >= Hs[(b + 1) % 32]
        if is_peak and (best is None or Hs[b] > Hs[best]):
            best = b
    if best is None or 8 * Hs[best] < 5 * Hs[bstar]:
        return None
    return _vertex(Hs, best)


def descriptor_raw(
    L: np.ndarray, r: int, c: int, theta_k: int, R: int, r0: int, r1: int
) -> list[int]:
    """h[0..135] of REQ-DESC-1..3 for one keypoint."""
    wd = weight_table(R, R / 2)
    h = [0] * 136
    for dy in range(-R, R + 1):
        for dx in range(-R, R + 1):
            rho2 = dx * dx + dy * dy
            if rho2 > R * R:
                continue
            m, th = gradient(L, r + dy, c + dx)
            phi = atan2q(dy, dx)
            rs = (phi - theta_k - 16) & 255
            s, g = rs >> 5, rs & 31
            if rho2 <= r0 * r0:
                shares = [(0, 32)]
            elif rho2 <= r1 * r1:
                shares = [(1 + s, 32 - g), (1 + ((s + 1) & 7), g)]
            else:
                shares = [(9 + s, 32 - g), (9 + ((s + 1) & 7), g)]
            rel = (th - theta_k) & 255
            o, f = rel >> 5, rel & 31
            v = wd[rho2] * m
            for sb, ws in shares:
                h[8 * sb + o] += v * ws * (32 - f)
                h[8 * sb + ((o + 1) & 7)] += v * ws * f
    return h


def normalise(h: list[int], clip_shift: int) -> list[int]:
    """REQ-DESC-4 for one histogram: clip at S >> clip_shift, then quantise to 13 bits."""
    S = sum(h)
    hc = [min(v, S >> clip_shift) for v in h]
    S2 = sum(hc)
    if S2 == 0:
        return [0] * len(h)
    return [min(8191, (v << 16) // S2) for v in hc]


_HELPERS = SimpleNamespace(
    text=spec_text,
    kernels=spec_kernels,
    div_round=div_round,
    mosaic_rggb=mosaic_rggb,
    real_grey=real_grey,
    blur_sum=blur_sum,
    blur_sum_loops=blur_sum_loops,
    oracle_pyramid=oracle_pyramid,
    keypoints=spec_keypoints,
    atan_thresholds=atan_thresholds,
    atan2q=atan2q,
    gradient=gradient,
    weight_table=weight_table,
    window_scale=window_scale,
    window_geometry=window_geometry,
    orientation=orientation,
    ori_peak=ori_peak,
    ori_second=ori_second,
    descriptor_raw=descriptor_raw,
    normalise=normalise,
)


@pytest.fixture(scope="session")
def spec() -> SimpleNamespace:
    """The SPEC-derived oracles above."""
    return _HELPERS
