"""Frame pairs of known geometry: one photograph on a sensor, seen twice.

Frame 0 is the photograph scaled about its centre onto a ``W x H`` sensor;
frame 1 is frame 0's geometry mapped by a similarity ``Hs`` (a rotation and a
scale about the sensor centre), with a photometric change (gain, gamma).
Both frames carry Gaussian sensor noise of the same standard deviation,
drawn independently (seeded).  Frame 0's zoom is the smallest that leaves
photograph under every pixel of *both* frames, with a pixel to spare for the
interpolation, so neither frame has a border to fill.

``Hs`` (2x3, frame 0 pixel coordinates to frame 1 pixel coordinates) is the
ground truth: a point of frame 0 at ``p`` shows the same photo content as
frame 1 at ``Hs p``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import cv2
import numpy as np

#: Photo pixels kept between every frame pixel's source and the photo's edge.
EDGE_PX = 1.0


@dataclass(frozen=True)
class Transform:
    """Frame 0 -> frame 1: similarity, photometric change and sensor noise."""

    rotation_deg: float = 0.0  #: counter-clockwise on screen, about the sensor centre
    scale: float = 1.0  #: > 1 zooms in (frame 1 shows less of the photo)
    gain: float = 1.0  #: frame 1 brightness factor (after gamma), clipped at 255
    gamma: float = 1.0  #: frame 1 = 255 * gain * (frame 0 / 255) ** gamma
    noise_sigma: float = 0.0  #: Gaussian sensor noise (8-bit DN), on both frames
    seed: int = 0  #: noise seed

    def __post_init__(self) -> None:
        if self.scale <= 0 or self.gain <= 0 or self.gamma <= 0 or self.noise_sigma < 0:
            raise ValueError(f"bad transform {self}")

    @property
    def kinds(self) -> tuple[str, ...]:
        """The changes this transform makes: brightness, gamma, rotation, scale, noise."""
        out = []
        if self.gain != 1.0:
            out.append("brightness")
        if self.gamma != 1.0:
            out.append("gamma")
        if self.rotation_deg != 0.0:
            out.append("rotation")
        if self.scale != 1.0:
            out.append("scale")
        if self.noise_sigma > 0:
            out.append("noise")
        return tuple(out)

    @property
    def label(self) -> str:
        """Short name, e.g. ``rot30 x0.7 gain1.5 gamma0.8 noise4``."""
        parts = []
        if self.rotation_deg != 0.0:
            parts.append(f"rot{self.rotation_deg:g}")
        if self.scale != 1.0:
            parts.append(f"x{self.scale:g}")
        if self.gain != 1.0:
            parts.append(f"gain{self.gain:g}")
        if self.gamma != 1.0:
            parts.append(f"gamma{self.gamma:g}")
        if self.noise_sigma > 0:
            parts.append(f"noise{self.noise_sigma:g}")
        return " ".join(parts) or "identity"

    def similarity(self, width: int, height: int) -> np.ndarray:
        """``Hs``: the 2x3 frame 0 -> frame 1 map about the sensor centre."""
        return cv2.getRotationMatrix2D((width / 2, height / 2), self.rotation_deg, self.scale)

    def to_dict(self) -> dict[str, object]:
        """JSON form, with the label and kinds."""
        return {**asdict(self), "label": self.label, "kinds": list(self.kinds)}


@dataclass(frozen=True)
class PairSpec:
    """One pair of a benchmark set: a named photograph, a transform, a sensor size."""

    photo: str
    transform: Transform
    width: int
    height: int

    @property
    def name(self) -> str:
        """``photo transform-label``."""
        return f"{self.photo} {self.transform.label}"

    @property
    def size(self) -> tuple[int, int]:
        """(W, H)."""
        return self.width, self.height


@dataclass
class FramePair:
    """Two RGB frames of one photograph related by ``hs``."""

    name: str
    frame0: np.ndarray  #: (H, W, 3) uint8, the earlier frame
    frame1: np.ndarray  #: (H, W, 3) uint8, frame 0 mapped by hs, photometric change
    hs: np.ndarray  #: 2x3, frame 0 coordinates -> frame 1 coordinates
    zoom: float  #: frame 0's scale, photo pixels to sensor pixels
    transform: Transform


def affine3(m: np.ndarray) -> np.ndarray:
    """2x3 affine matrix to its 3x3 homogeneous form."""
    return np.vstack([np.asarray(m, np.float64), [0.0, 0.0, 1.0]])


def _corners(width: int, height: int) -> np.ndarray:
    """(4, 2) centres of a sensor's corner pixels."""
    return np.array([[0, 0], [width - 1, 0], [0, height - 1], [width - 1, height - 1]], float)


def _apply(m: np.ndarray, pts: np.ndarray) -> np.ndarray:
    return pts @ np.asarray(m, np.float64)[:, :2].T + np.asarray(m, np.float64)[:, 2]


def placement(zoom: float, photo_w: int, photo_h: int, width: int, height: int) -> np.ndarray:
    """``M0``: the 2x3 photo -> frame 0 map, scale ``zoom``, photo centre on sensor centre."""
    cx, cy = (photo_w - 1) / 2, (photo_h - 1) / 2
    sx, sy = (width - 1) / 2, (height - 1) / 2
    return np.array([[zoom, 0.0, sx - zoom * cx], [0.0, zoom, sy - zoom * cy]])


def cover_zoom(photo_w: int, photo_h: int, width: int, height: int, hs: np.ndarray) -> float:
    """Smallest zoom of frame 0 that puts photograph under every pixel of both frames.

    Frame 0's pixel ``p`` shows the photo at ``M0^-1 p``, frame 1's at
    ``M0^-1 Hs^-1 p``.  With ``M0`` a scale about the centres, the condition
    on the four sensor corners (the image of a rectangle is convex) is a
    lower bound on the zoom per corner and axis.
    """
    half_w = (photo_w - 1) / 2 - EDGE_PX
    half_h = (photo_h - 1) / 2 - EDGE_PX
    if half_w <= 0 or half_h <= 0:
        raise ValueError(f"photo {photo_w}x{photo_h} is too small")
    centre = np.array([(width - 1) / 2, (height - 1) / 2])
    corners = _corners(width, height)
    back = _apply(cv2.invertAffineTransform(np.asarray(hs, np.float64)), corners)
    q = np.abs(np.vstack([corners, back]) - centre)
    return float(max(q[:, 0].max() / half_w, q[:, 1].max() / half_h))


def photo_source_bounds(
    m: np.ndarray, width: int, height: int
) -> tuple[float, float, float, float]:
    """``(min x, max x, min y, max y)`` of the photo points behind a frame made with ``m``."""
    back = _apply(cv2.invertAffineTransform(np.asarray(m, np.float64)), _corners(width, height))
    return back[:, 0].min(), back[:, 0].max(), back[:, 1].min(), back[:, 1].max()


def _develop(
    linear: np.ndarray, gain: float, gamma: float, sigma: float, rng: np.random.Generator
) -> np.ndarray:
    """Float RGB (0..255) through gamma, gain and noise to uint8."""
    out = linear
    if gamma != 1.0:
        out = 255.0 * np.power(np.clip(out, 0.0, 255.0) / 255.0, gamma)
    if gain != 1.0:
        out = out * gain
    if sigma > 0:
        out = out + rng.normal(0.0, sigma, out.shape)
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def make_pair(
    photo: np.ndarray, width: int, height: int, t: Transform, name: str = ""
) -> FramePair:
    """Frame 0 and frame 1 of ``photo`` ((h, w, 3) uint8 RGB) under ``t``.

    Where a frame shows the photo smaller than its own pixels, the photo is
    first reduced with area averaging (no aliasing), so that the warps only
    enlarge or keep the size.
    """
    hs = t.similarity(width, height)
    src = np.asarray(photo)
    if src.ndim != 3 or src.shape[2] != 3 or src.dtype != np.uint8:
        raise ValueError(f"expected (h, w, 3) uint8 RGB, got {src.shape} {src.dtype}")
    h, w = src.shape[:2]
    zoom = cover_zoom(w, h, width, height, hs)
    finest = zoom * min(1.0, t.scale)
    if finest < 1.0:
        size = (max(8, math.ceil(w * finest)), max(8, math.ceil(h * finest)))
        src = cv2.resize(src, size, interpolation=cv2.INTER_AREA)
        h, w = src.shape[:2]
        zoom = cover_zoom(w, h, width, height, hs)
    m0 = placement(zoom, w, h, width, height)
    m1 = (affine3(hs) @ affine3(m0))[:2]
    srcf = src.astype(np.float32)
    rng = np.random.default_rng(t.seed)
    frames = []
    for k, m in enumerate((m0, m1)):
        x0, x1, y0, y1 = photo_source_bounds(m, width, height)
        if x0 < 0 or y0 < 0 or x1 > w - 1 or y1 > h - 1:  # cover_zoom guarantees this
            raise AssertionError(f"frame {k} of {name!r} would show a border")
        warped = cv2.warpAffine(
            srcf, m, (width, height), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT
        ).astype(np.float64)
        if k == 0:
            frames.append(_develop(warped, 1.0, 1.0, t.noise_sigma, rng))
        else:
            frames.append(_develop(warped, t.gain, t.gamma, t.noise_sigma, rng))
    return FramePair(name, frames[0], frames[1], hs, zoom, t)
