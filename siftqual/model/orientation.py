"""Orientations from a 32-bin gradient histogram (REQ-ORI-3..5)."""

from __future__ import annotations

import numpy as np

from .constants import ORI_BINS, SECOND_PEAK_Q3
from .keypoints import div_round


def orientation_histogram(mag: np.ndarray, theta: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """(N, 32) int64 histograms; ``weight`` per offset is 0 outside the disc."""
    n = mag.shape[0]
    contrib = mag * weight[None, :]
    idx = np.arange(n)[:, None] * ORI_BINS + (theta >> 3)
    h = np.bincount(idx.ravel(), weights=contrib.ravel().astype(np.float64), minlength=n * ORI_BINS)
    return np.rint(h).astype(np.int64).reshape(n, ORI_BINS)


def smoothed(hist: np.ndarray) -> np.ndarray:
    """``Hs``: the histogram through the circular 1 4 6 4 1 filter (REQ-ORI-4)."""
    h = hist.astype(np.int64)
    return (
        np.roll(h, 2, axis=1)
        + 4 * np.roll(h, 1, axis=1)
        + 6 * h
        + 4 * np.roll(h, -1, axis=1)
        + np.roll(h, -2, axis=1)
    )


def _peak_angle(hs: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(8 b + off) & 255`` with the parabola offset of REQ-ORI-4 at bin ``b`` of each row."""
    rows = np.arange(hs.shape[0])
    lo = hs[rows, (b - 1) % ORI_BINS]
    mid = hs[rows, b]
    up = hs[rows, (b + 1) % ORI_BINS]
    den = lo - 2 * mid + up
    off = np.where(den == 0, 0, div_round(4 * (lo - up), np.where(den == 0, 1, den)))
    return (8 * b + off) & 255


def dominant_orientation(hist: np.ndarray) -> np.ndarray:
    """theta_k (0..255) of each histogram row (REQ-ORI-4)."""
    hs = smoothed(hist)
    return _peak_angle(hs, np.argmax(hs, axis=1))  # first maximum: the lowest index


def second_orientation(hist: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(has, theta_2) of each histogram row (REQ-ORI-5); theta_2 is 0 where not has."""
    hs = smoothed(hist)
    rows = np.arange(hs.shape[0])
    b = np.argmax(hs, axis=1)
    peak = (hs > np.roll(hs, 1, axis=1)) & (hs >= np.roll(hs, -1, axis=1))
    for d in (-1, 0, 1):
        peak[rows, (b + d) % ORI_BINS] = False
    cand = np.where(peak, hs, -1)
    b2 = np.argmax(cand, axis=1)  # the highest peak, the lowest index among equals
    has = peak[rows, b2] & (8 * cand[rows, b2] >= SECOND_PEAK_Q3 * hs[rows, b])
    return has, np.where(has, _peak_angle(hs, b2), 0)
