"""Integer gradient, magnitude and angle (REQ-ORI-1, REQ-ORI-2)."""

from __future__ import annotations

import numpy as np

from .constants import ATAN_T


def isqrt(n: np.ndarray) -> np.ndarray:
    """Floor of the square root of non-negative int64 values, exactly."""
    n = np.asarray(n, dtype=np.int64)
    m = np.floor(np.sqrt(n.astype(np.float64))).astype(np.int64)
    # float64 is already exact for our 27-bit inputs; the two corrections keep
    # it exact up to n < 3037000499**2, where m*m would overflow int64.
    m -= (m * m > n).astype(np.int64)
    m += ((m + 1) * (m + 1) <= n).astype(np.int64)
    return m


def atan2q(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Angle of (x, y) in 1/256 turn, rounded to nearest (REQ-ORI-2)."""
    y = np.asarray(y, dtype=np.int64)
    x = np.asarray(x, dtype=np.int64)
    ax, ay = np.abs(x), np.abs(y)
    mx = np.maximum(ax, ay)
    mn = np.minimum(ax, ay)
    t = (mn << 16) // np.maximum(mx, 1)
    j = np.searchsorted(ATAN_T, t, side="right")  # count of T[n] <= t
    q = np.where(ay > ax, 64 - j, j)
    theta = np.where(x >= 0, np.where(y >= 0, q, 256 - q), np.where(y >= 0, 128 - q, 128 + q))
    theta = theta & 255
    return np.where((x == 0) & (y == 0), 0, theta)


def window_gradients(
    layer: np.ndarray, r: np.ndarray, c: np.ndarray, dy: np.ndarray, dx: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Magnitude and angle at (r + dy, c + dx) for every keypoint x offset.

    Returns two (N, P) int64 arrays for N keypoints and P offsets.
    """
    L = layer.astype(np.int64)
    yy = r[:, None] + dy[None, :]
    xx = c[:, None] + dx[None, :]
    gx = L[yy, xx + 1] - L[yy, xx - 1]
    gy = L[yy + 1, xx] - L[yy - 1, xx]
    return isqrt(gx * gx + gy * gy), atan2q(gy, gx)
