"""Matching quality: correct matches and precision of the model next to OpenCV SIFT.

Every method produces matches as an (M, 4) float64 array with columns
``x, y, px, py``: ``(x, y)`` a keypoint of frame 1 (the current frame, the
query side) and ``(px, py)`` the keypoint of frame 0 it was matched to.  A
ground-truth *judge* turns such an array into two boolean arrays, ``correct``
and ``valid`` (matches whose truth is unknown are not valid and are left out
of the precision, but counted).

The two methods: the model at its reset values (``PipelineConfig()`` with
only the sensor size set) and OpenCV SIFT (490 features, brute-force L1
nearest neighbour, Lowe's ratio 0.8) on ``cv2.cvtColor(RGB2GRAY)`` of the
same RGB frames: the model's grey conversion without its demosaic.
``quality_table.py`` sums the pairs into sets and prints them.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np

from siftqual.model.config import PipelineConfig
from siftqual.model.pipeline import FramePipeline, FrameResult
from siftqual.model.record import unpack
from siftqual.model.types import RxFrame

from . import datasets, spread
from .pairs import PairSpec
from .spread import Spread

#: A match is correct when it lands within this many pixels of the truth.
TOL_PX = 3.0

#: Frames of this size get their spatial spread measured.
SPREAD_SIZE = (2048, 1088)

#: Two-sided 95 % normal quantile for the Wilson interval.
Z95 = 1.959963984540054

#: The baseline's settings, fixed: 490 features (the paper's feature limit), Lowe's ratio.
CV_NFEATURES = 490
CV_RATIO = 0.8

#: Compared methods, in report order, with their table labels.
METHODS: dict[str, str] = {
    "model": "model (reset values)",
    "opencv": f"OpenCV SIFT {CV_NFEATURES}, ratio {CV_RATIO:g}",
}

#: How OpenCV's grey image is made (stated in the table header).
CV_GREY = "cv2.cvtColor(RGB2GRAY) of the RGB frames (the model's grey without its demosaic)"

#: Ground truth: (M, 4) x, y, px, py -> (correct, valid), both (M,) bool.
Judge = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


# --------------------------------------------------------------------------- ground truth


def homography_correct(xy: np.ndarray, hs: np.ndarray, tol: float = TOL_PX) -> np.ndarray:
    """Whether ``Hs^-1 (x, y)`` lies within ``tol`` px (Euclidean) of ``(px, py)``.

    ``hs`` is the 2x3 affine map from frame 0 to frame 1 coordinates.
    """
    xy = np.asarray(xy, np.float64).reshape(-1, 4)
    inv = cv2.invertAffineTransform(np.asarray(hs, np.float64))
    back = xy[:, :2] @ inv[:, :2].T + inv[:, 2]
    return np.hypot(back[:, 0] - xy[:, 2], back[:, 1] - xy[:, 3]) <= tol


def stereo_correct(
    xy: np.ndarray, disparity: np.ndarray, tol: float = TOL_PX
) -> tuple[np.ndarray, np.ndarray]:
    """``(correct, valid)`` of matches right ``(x, y)`` -> left ``(px, py)``.

    The left pixel ``(px, py)`` appears in the right image at
    ``(px - disp[py, px], py)``; a match is correct when ``x`` and ``y`` are
    each within ``tol`` of that.  It is valid only where the disparity at the
    (rounded) left position is inside the image and finite.
    """
    xy = np.asarray(xy, np.float64).reshape(-1, 4)
    h, w = disparity.shape
    col = np.rint(xy[:, 2]).astype(np.int64)
    row = np.rint(xy[:, 3]).astype(np.int64)
    inside = (col >= 0) & (col < w) & (row >= 0) & (row < h)
    d = np.full(xy.shape[0], np.inf)
    d[inside] = disparity[row[inside], col[inside]]
    valid = np.isfinite(d)
    with np.errstate(invalid="ignore"):
        correct = (np.abs(xy[:, 2] - d - xy[:, 0]) <= tol) & (np.abs(xy[:, 3] - xy[:, 1]) <= tol)
    return correct & valid, valid


def homography_judge(hs: np.ndarray, tol: float = TOL_PX) -> Judge:
    """A judge for one homography pair (every match is valid)."""

    def judge(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ok = homography_correct(xy, hs, tol)
        return ok, np.ones_like(ok)

    return judge


def stereo_judge(disparity: np.ndarray, tol: float = TOL_PX) -> Judge:
    """A judge for one stereo pair."""

    def judge(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return stereo_correct(xy, disparity, tol)

    return judge


# --------------------------------------------------------------------------- statistics


def wilson_interval(correct: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion; ``(0, 1)`` when ``n = 0``."""
    if n < 0 or not 0 <= correct <= n:
        raise ValueError(f"need 0 <= correct <= n, got correct={correct}, n={n}")
    if n == 0:
        return 0.0, 1.0
    p = correct / n
    z2 = z * z
    denom = 1.0 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = z * math.sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


@dataclass(frozen=True)
class Score:
    """Match counts of one method on one pair (or summed over pairs)."""

    matches: int = 0  #: matches with a known truth (the precision's denominator)
    correct: int = 0  #: of those, correct
    excluded: int = 0  #: matches whose truth is unknown (not in the precision)

    @property
    def precision(self) -> float | None:
        """correct / matches, None without matches."""
        return self.correct / self.matches if self.matches else None

    @property
    def interval(self) -> tuple[float, float]:
        """Wilson 95 % interval of the precision."""
        return wilson_interval(self.correct, self.matches)

    def __add__(self, other: Score) -> Score:
        return Score(
            self.matches + other.matches,
            self.correct + other.correct,
            self.excluded + other.excluded,
        )

    def to_dict(self) -> dict[str, object]:
        """JSON form, with precision and its interval."""
        lo, hi = self.interval
        return {
            "matches": self.matches,
            "correct": self.correct,
            "excluded": self.excluded,
            "precision": self.precision,
            "ci95": [lo, hi],
        }


def score(correct: np.ndarray, valid: np.ndarray | None = None) -> Score:
    """Score from per-match booleans; matches not ``valid`` are counted as excluded."""
    correct = np.asarray(correct, bool)
    valid = np.ones_like(correct) if valid is None else np.asarray(valid, bool)
    if correct.shape != valid.shape:
        raise ValueError(f"shape mismatch: correct {correct.shape}, valid {valid.shape}")
    return Score(int(valid.sum()), int((correct & valid).sum()), int((~valid).sum()))


def aggregate(scores: Sequence[Score]) -> Score:
    """Sum of matches, correct and excluded (precision = sum correct / sum matches)."""
    total = Score()
    for s in scores:
        total = total + s
    return total


# --------------------------------------------------------------------------- methods


def model_xy(matches: np.ndarray) -> np.ndarray:
    """Model match rows (REQ-MATCH-8 columns) to ``x, y, px, py``."""
    return np.asarray(matches, np.int64).reshape(-1, 7)[:, 2:6].astype(np.float64)


def run_model(
    frame0: np.ndarray, frame1: np.ndarray, cfg: PipelineConfig
) -> tuple[FrameResult, FrameResult]:
    """Frame 0 then frame 1 (RGB) as RGGB mosaics through one FramePipeline."""
    pipe = FramePipeline(cfg)
    r0 = pipe.process(RxFrame(0, 1, 0, datasets.mosaic_rggb(frame0)))
    r1 = pipe.process(RxFrame(1, 2, 0, datasets.mosaic_rggb(frame1)))
    return r0, r1


def model_reset_values() -> dict[str, object]:
    """The model's reset register values that shape matching (not the size or network)."""
    cfg = PipelineConfig()
    return {
        f.name: getattr(cfg, f.name)
        for f in dataclasses.fields(cfg)
        if f.name not in ("width", "height") and not f.name.startswith(("rx_", "tx_"))
    }


@dataclass
class CvResult:
    """OpenCV SIFT on one pair: matches and the keypoints of both frames."""

    xy: np.ndarray  #: (M, 4) x, y, px, py
    kp0: np.ndarray  #: (N0, 2) frame 0 keypoints x, y
    kp1: np.ndarray  #: (N1, 2) frame 1 keypoints x, y


def opencv_match(
    grey0: np.ndarray,
    grey1: np.ndarray,
    nfeatures: int = CV_NFEATURES,
    ratio: float = CV_RATIO,
) -> CvResult:
    """OpenCV SIFT matches of frame 1 (query) against frame 0, with Lowe's ratio.

    A query with a single candidate in frame 0 passes the ratio test, as in
    the model (REQ-MATCH-7).
    """
    sift = cv2.SIFT_create(nfeatures=nfeatures)
    kp0, d0 = sift.detectAndCompute(grey0, None)
    kp1, d1 = sift.detectAndCompute(grey1, None)
    p0 = np.array([k.pt for k in kp0], np.float64).reshape(-1, 2)
    p1 = np.array([k.pt for k in kp1], np.float64).reshape(-1, 2)
    none = CvResult(np.zeros((0, 4)), p0, p1)
    if d0 is None or d1 is None or not kp0 or not kp1:
        return none
    pairs = cv2.BFMatcher(cv2.NORM_L1).knnMatch(d1, d0, k=2)
    keep = [
        (m[0].queryIdx, m[0].trainIdx)
        for m in pairs
        if m and (len(m) == 1 or m[0].distance < ratio * m[1].distance)
    ]
    if not keep:
        return none
    q, t = np.array(keep, np.int64).T
    return CvResult(np.hstack([p1[q], p0[t]]), p0, p1)


def opencv_xy(
    grey0: np.ndarray,
    grey1: np.ndarray,
    nfeatures: int = CV_NFEATURES,
    ratio: float = CV_RATIO,
) -> tuple[np.ndarray, int, int]:
    """:func:`opencv_match` as ``(xy, n_kp0, n_kp1)``."""
    r = opencv_match(grey0, grey1, nfeatures, ratio)
    return r.xy, len(r.kp0), len(r.kp1)


def cv_grey(rgb: np.ndarray) -> np.ndarray:
    """OpenCV's grey image of an RGB frame."""
    return cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2GRAY)


@dataclass
class PairResult:
    """Both methods on one frame pair."""

    set: str  #: "tuning", "held_out" or "stereo"
    name: str
    size: tuple[int, int]  #: (W, H)
    scores: dict[str, Score]  #: method -> score
    keypoints: dict[str, int]  #: keypoints of frame 1 per method family
    transform: dict[str, object] | None = None  #: Transform.to_dict(); None for stereo
    spread: Spread | None = None  #: frame 1 per eighth (the large size only)
    seconds: dict[str, float] = field(default_factory=dict)

    @property
    def ratio(self) -> float | None:
        """Model correct over OpenCV correct; None when OpenCV has none."""
        cv = self.scores["opencv"].correct
        return self.scores["model"].correct / cv if cv else None

    def to_dict(self) -> dict[str, object]:
        """JSON form."""
        return {
            "set": self.set,
            "name": self.name,
            "size": list(self.size),
            "transform": self.transform,
            "keypoints": self.keypoints,
            "methods": {m: s.to_dict() for m, s in self.scores.items()},
            "ratio_correct": self.ratio,
            "spread": self.spread.to_dict() if self.spread else None,
            "seconds": self.seconds,
        }


def evaluate_pair(
    set_name: str,
    name: str,
    frame0: np.ndarray,
    frame1: np.ndarray,
    judge: Judge,
    transform: dict[str, object] | None = None,
    with_spread: bool | None = None,
) -> PairResult:
    """The model (reset values) and OpenCV on one RGB pair, judged.

    ``with_spread`` (default: at the large size) adds frame 1's spread.
    """
    h, w = frame0.shape[:2]
    cfg = PipelineConfig(width=w, height=h)
    t0 = time.perf_counter()
    _, r1 = run_model(frame0, frame1, cfg)
    t1 = time.perf_counter()
    cv = opencv_match(cv_grey(frame0), cv_grey(frame1))
    t2 = time.perf_counter()
    m_xy = model_xy(r1.tx.matches)
    m_ok, m_valid = judge(m_xy)
    c_ok, c_valid = judge(cv.xy)
    scores = {"model": score(m_ok, m_valid), "opencv": score(c_ok, c_valid)}
    keypoints = {
        "model_detected": r1.tx.kp_in,
        "model_stored": r1.tx.kp_stored,
        "opencv": len(cv.kp1),
    }
    result = PairResult(set_name, name, (w, h), scores, keypoints, transform)
    result.seconds = {"model": round(t1 - t0, 3), "opencv": round(t2 - t1, 3)}
    if with_spread is None:
        with_spread = (w, h) == SPREAD_SIZE
    if with_spread:
        stored = unpack(r1.tx.records)
        points = {
            "detected": np.column_stack([r1.det.x, r1.det.y]),
            "stored": np.column_stack([stored.x, stored.y]),
            "model_correct": m_xy[m_ok & m_valid, :2],
            "opencv_keypoints": cv.kp1,
            "opencv_correct": cv.xy[c_ok & c_valid, :2],
        }
        result.spread = spread.measure(w, h, cfg.feature_limit, points)
    return result


def evaluate_spec(set_name: str, spec: PairSpec) -> PairResult:
    """One listed homography pair: generated, run and judged."""
    pair = datasets.make_spec_pair(spec)
    return evaluate_pair(
        set_name,
        spec.name,
        pair.frame0,
        pair.frame1,
        homography_judge(pair.hs),
        spec.transform.to_dict(),
    )


def evaluate_stereo(set_name: str = "stereo") -> PairResult:
    """The stereo pair, judged by its disparity."""
    sp = datasets.make_stereo_pair()
    return evaluate_pair(set_name, sp.name, sp.left, sp.right, stereo_judge(sp.disparity))


def evaluate(specs: Sequence[PairSpec], set_name: str) -> list[PairResult]:
    """Every pair of one set."""
    return [evaluate_spec(set_name, s) for s in specs]
