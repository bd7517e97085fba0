"""Spatial spread of keypoints and matches over a frame, per eighth of rows and columns.

A point at row ``Y`` of an ``H``-row frame falls in row-eighth ``Y*8//H``
(column-eighth ``X*8//W`` likewise): integer coordinates by integer
division, fractional ones (OpenCV's) by the floor of the same quotient.

The target, at 2048x1088: every row-eighth of frame 1 where the detector
finds at least ``feature_limit/8`` keypoints keeps at least
``feature_limit/16`` of them in the bank.  A matcher that stores the first
``feature_limit`` keypoints in stream order fails it on a busy frame: the
bank fills in the top rows and the bottom of the frame has nothing to match.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

#: Bins per axis.
EIGHTHS = 8

#: Counted series, in report order, with their labels.
SERIES: dict[str, str] = {
    "detected": "model detected",
    "stored": "model stored",
    "model_correct": "model correct matches",
    "opencv_keypoints": "OpenCV keypoints",
    "opencv_correct": "OpenCV correct matches",
}


def eighth(v: np.ndarray, n: int) -> np.ndarray:
    """Bin index ``v*8//n`` of coordinates ``v`` in ``[0, n)``, clipped to 0..7."""
    a = np.asarray(v)
    if np.issubdtype(a.dtype, np.integer):
        idx = a.astype(np.int64) * EIGHTHS // n
    else:
        idx = np.floor(a.astype(np.float64) * EIGHTHS / n).astype(np.int64)
    return np.clip(idx, 0, EIGHTHS - 1)


def per_eighth(v: np.ndarray, n: int) -> list[int]:
    """How many of the coordinates ``v`` fall in each eighth of ``[0, n)``."""
    idx = eighth(np.asarray(v).ravel(), n)
    return np.bincount(idx, minlength=EIGHTHS).astype(int).tolist()


def row_min_detections(feature_limit: int) -> float:
    """A row-eighth is held to the target from this many detections on."""
    return feature_limit / 8


def row_min_stored(feature_limit: int) -> float:
    """What such a row-eighth must keep in the bank."""
    return feature_limit / 16


@dataclass
class Spread:
    """Counts per row-eighth and column-eighth of frame 1, per series."""

    width: int
    height: int
    feature_limit: int
    rows: dict[str, list[int]]  #: series -> 8 counts, top to bottom
    cols: dict[str, list[int]]  #: series -> 8 counts, left to right

    @property
    def qualifying_rows(self) -> list[int]:
        """Row-eighths with at least feature_limit/8 detections."""
        return [i for i, d in enumerate(self.rows["detected"]) if 8 * d >= self.feature_limit]

    @property
    def failing_rows(self) -> list[int]:
        """Qualifying row-eighths that keep fewer than feature_limit/16 stored."""
        return [i for i in self.qualifying_rows if 16 * self.rows["stored"][i] < self.feature_limit]

    @property
    def passed(self) -> bool:
        """Every qualifying row-eighth keeps enough (vacuously true without one)."""
        return not self.failing_rows

    @property
    def worst_stored(self) -> int | None:
        """Fewest stored keypoints of a qualifying row-eighth, None without one."""
        q = self.qualifying_rows
        return min(self.rows["stored"][i] for i in q) if q else None

    def to_dict(self) -> dict[str, object]:
        """JSON form, with the target's verdict."""
        return {
            "size": [self.width, self.height],
            "feature_limit": self.feature_limit,
            "rows": self.rows,
            "cols": self.cols,
            "row_min_detections": row_min_detections(self.feature_limit),
            "row_min_stored": row_min_stored(self.feature_limit),
            "qualifying_rows": self.qualifying_rows,
            "failing_rows": self.failing_rows,
            "pass": self.passed,
        }


def measure(
    width: int, height: int, feature_limit: int, points: Mapping[str, np.ndarray]
) -> Spread:
    """Spread of each series of ``(N, 2)`` x, y points (every series of SERIES needed)."""
    missing = set(SERIES) - set(points)
    if missing:
        raise ValueError(f"spread needs the series {sorted(missing)}")
    rows: dict[str, list[int]] = {}
    cols: dict[str, list[int]] = {}
    for name in SERIES:
        xy = np.asarray(points[name]).reshape(-1, 2)
        cols[name] = per_eighth(xy[:, 0], width)
        rows[name] = per_eighth(xy[:, 1], height)
    return Spread(width, height, feature_limit, rows, cols)


def verdict(s: Spread) -> str:
    """PASS or FAIL with the row-eighths that decide it."""
    q, f = s.qualifying_rows, s.failing_rows
    if not q:
        return "PASS (no row-eighth reaches the detection floor)"
    floor = f"{row_min_detections(s.feature_limit):g}"
    if not f:
        return f"PASS (row-eighths {q} have >= {floor} detections, each keeps enough)"
    keep = f"{row_min_stored(s.feature_limit):g}"
    return f"FAIL (row-eighths {f} of {q} with >= {floor} detections keep < {keep} stored)"


def format_spread(label: str, s: Spread) -> list[str]:
    """Text lines of one pair's spread: the verdict, then rows and columns per series."""
    head = "".join(f"{i:>5}" for i in range(EIGHTHS))
    lines = [f"{label}: {verdict(s)}", f"  {'frame 1':<24} rows{head}  | cols{head}"]
    for name, title in SERIES.items():
        r = "".join(f"{v:>5}" for v in s.rows[name])
        c = "".join(f"{v:>5}" for v in s.cols[name])
        lines.append(f"  {title:<24}     {r}  |     {c}")
    return lines
