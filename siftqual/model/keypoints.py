"""Scale-space extremum detection, edge test, refinement, scale step and order (REQ-KP-1..6)."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from .constants import DETECT_LAYERS, EDGE_R, EMIT_LAG, MARGIN
from .pyramid import Octave

_RING8 = np.ones((3, 3), np.uint8)
_RING8[1, 1] = 0
_BOX9 = np.ones((3, 3), np.uint8)


@dataclass
class Detections:
    """Keypoints of one frame in detector order (REQ-KP-6), one array per field."""

    octave: np.ndarray  #: k
    layer: np.ndarray  #: i, 1..3
    r: np.ndarray  #: octave row
    c: np.ndarray  #: octave column
    x: np.ndarray  #: refined full-resolution column X
    y: np.ndarray  #: refined full-resolution row Y
    value: np.ndarray  #: DoG value v
    polarity: np.ndarray  #: 1 for a minimum
    step: np.ndarray  #: scale step t, -1..1: which window of the layer (REQ-KP-5)
    #: 1 for a keypoint's second orientation, right after its first (REQ-ORI-5)
    second: np.ndarray

    def __len__(self) -> int:
        return int(self.octave.shape[0])

    @property
    def score(self) -> np.ndarray:
        """|v|, the keypoint's rank in the feature budget (REQ-KPS-1, REQ-MATCH-3)."""
        return np.abs(self.value)

    def take(self, idx: np.ndarray) -> Detections:
        """The subset ``idx``, in that order."""
        return Detections(**{f: getattr(self, f)[idx] for f in self.__dataclass_fields__})


def div_round(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Quotient rounded to nearest, halves away from zero (SPEC conventions)."""
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    mag = (2 * np.abs(a) + np.abs(b)) // (2 * np.abs(b))
    return np.sign(a) * np.sign(b) * mag


def _extrema(
    dm: np.ndarray, d: np.ndarray, dp: np.ndarray, threshold: int, margin: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows, columns and polarity of strict 26-neighbour extrema (REQ-KP-1..3)."""
    h, w = d.shape
    if h - 2 * margin <= 0 or w - 2 * margin <= 0:
        empty = np.empty(0, np.int64)
        return empty, empty, empty
    # Morphology over the whole layer, then the margin window: the 3x3
    # neighbourhood of every pixel in the window lies inside the layer, so the
    # filter's own border rule never matters.
    win = (slice(margin, h - margin), slice(margin, w - margin))
    v = d[win]
    is_max = (
        (v >= threshold)
        & (v > cv2.dilate(d, _RING8)[win])
        & (v > cv2.dilate(dm, _BOX9)[win])
        & (v > cv2.dilate(dp, _BOX9)[win])
    )
    is_min = (
        (v <= -threshold)
        & (v < cv2.erode(d, _RING8)[win])
        & (v < cv2.erode(dm, _BOX9)[win])
        & (v < cv2.erode(dp, _BOX9)[win])
    )
    rr, cc = np.nonzero(is_max | is_min)
    pol = is_min[rr, cc].astype(np.int64)
    return rr.astype(np.int64) + margin, cc.astype(np.int64) + margin, pol


def _passes_edge_test(d: np.ndarray, r: np.ndarray, c: np.ndarray) -> np.ndarray:
    """REQ-KP-4 in exact integer arithmetic."""
    D = d.astype(np.int64)
    v = D[r, c]
    dxx = D[r, c + 1] + D[r, c - 1] - 2 * v
    dyy = D[r + 1, c] + D[r - 1, c] - 2 * v
    dxy4 = D[r + 1, c + 1] - D[r + 1, c - 1] - D[r - 1, c + 1] + D[r - 1, c - 1]
    tr = dxx + dyy
    det16 = 16 * dxx * dyy - dxy4 * dxy4
    return (det16 > 0) & (16 * EDGE_R * tr * tr < (EDGE_R + 1) ** 2 * det16)


def _refine(
    d: np.ndarray, r: np.ndarray, c: np.ndarray, k: int, width: int, height: int
) -> tuple[np.ndarray, np.ndarray]:
    """Full-resolution (X, Y) from the per-axis parabola vertex (REQ-KP-5)."""
    D = d.astype(np.int64)
    v = D[r, c]
    ax, bx = D[r, c - 1] - v, D[r, c + 1] - v
    ay, by = D[r - 1, c] - v, D[r + 1, c] - v
    x = (c << k) + div_round((ax - bx) << k, 2 * (ax + bx))
    y = (r << k) + div_round((ay - by) << k, 2 * (ay + by))
    return np.clip(x, 0, width - 1), np.clip(y, 0, height - 1)


def scale_step(
    dm: np.ndarray, d: np.ndarray, dp: np.ndarray, r: np.ndarray, c: np.ndarray
) -> np.ndarray:
    """Step t = round(3 * the parabola vertex across layers i-1, i, i+1) (REQ-KP-5).

    ``a`` and ``b`` share a sign and are non-zero at a strict extremum (REQ-KP-3),
    so the vertex lies within half a layer and ``t`` is -1, 0 or +1.
    """
    v = d[r, c].astype(np.int64)
    a = dm[r, c].astype(np.int64) - v
    b = dp[r, c].astype(np.int64) - v
    return div_round(3 * (a - b), 2 * (a + b))


def detect(octaves: list[Octave], threshold: int, width: int, height: int) -> Detections:
    """All keypoints of one frame, in the detector's streaming order (REQ-KP-6)."""
    parts: list[dict[str, np.ndarray]] = []
    for octv in octaves:
        k = octv.index
        for i in DETECT_LAYERS:
            d = octv.dog[i]
            r, c, pol = _extrema(octv.dog[i - 1], d, octv.dog[i + 1], threshold, MARGIN[i])
            keep = _passes_edge_test(d, r, c)
            r, c, pol = r[keep], c[keep], pol[keep]
            x, y = _refine(d, r, c, k, width, height)
            step = scale_step(octv.dog[i - 1], d, octv.dog[i + 1], r, c)
            n = r.shape[0]
            parts.append(
                {
                    "octave": np.full(n, k, np.int64),
                    "layer": np.full(n, i, np.int64),
                    "r": r,
                    "c": c,
                    "x": x,
                    "y": y,
                    "value": d[r, c].astype(np.int64),
                    "polarity": pol,
                    "step": step,
                    "second": np.zeros(n, np.int64),
                }
            )
    det = Detections(**{f: np.concatenate([p[f] for p in parts]) for f in parts[0]})
    emit = (det.r + EMIT_LAG) << det.octave
    order = np.lexsort((det.layer, det.c, det.octave, emit))
    return det.take(order)
