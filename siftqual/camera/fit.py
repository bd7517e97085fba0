"""Fit an arbitrary image to the sensor (dut/SPEC.md REQ-CAM-1).

Scale so the image covers ``W x H``, then centre-crop.  The scale and crop
offsets are kept in a :class:`FitTransform` so that ground truth given in
image coordinates (a disparity map, a homography) can be carried to sensor
coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import cv2
import numpy as np

from siftqual.ground.errors import SiftqualError


@dataclass(frozen=True)
class FitTransform:
    """Where a ``src_width x src_height`` image lands on a ``width x height`` sensor.

    The image is resized to ``resized_width x resized_height`` and the
    sensor window starts at ``(off_x, off_y)`` of the resized image.
    """

    src_width: int
    src_height: int
    width: int
    height: int
    scale: Fraction  #: s = max(W/w, H/h), exact
    resized_width: int
    resized_height: int
    off_x: int
    off_y: int

    @classmethod
    def for_size(cls, src_width: int, src_height: int, width: int, height: int) -> FitTransform:
        """The REQ-CAM-1 fit of a ``src_width x src_height`` image."""
        if src_width < 1 or src_height < 1:
            raise SiftqualError(f"empty image ({src_width}x{src_height})")
        s = max(Fraction(width, src_width), Fraction(height, src_height))
        # Exact rationals and halves rounded up: no dependence on float rounding.
        rw = int(src_width * s + Fraction(1, 2))
        rh = int(src_height * s + Fraction(1, 2))
        return cls(
            src_width, src_height, width, height, s, rw, rh, (rw - width) // 2, (rh - height) // 2
        )

    @property
    def scale_x(self) -> float:
        """Actual horizontal scale (``resized_width / src_width``)."""
        return self.resized_width / self.src_width

    @property
    def scale_y(self) -> float:
        """Actual vertical scale (``resized_height / src_height``)."""
        return self.resized_height / self.src_height

    def to_sensor(self, xy: np.ndarray) -> np.ndarray:
        """Map image points ``(..., 2)`` ``[x, y]`` to sensor coordinates.

        Pixel centres map to pixel centres, as in ``cv2.resize``:
        ``x' = (x + 0.5) * scale_x - 0.5 - off_x``.
        """
        p = np.asarray(xy, dtype=np.float64)
        out = np.empty_like(p)
        out[..., 0] = (p[..., 0] + 0.5) * self.scale_x - 0.5 - self.off_x
        out[..., 1] = (p[..., 1] + 0.5) * self.scale_y - 0.5 - self.off_y
        return out

    def to_image(self, xy: np.ndarray) -> np.ndarray:
        """Inverse of :meth:`to_sensor`."""
        p = np.asarray(xy, dtype=np.float64)
        out = np.empty_like(p)
        out[..., 0] = (p[..., 0] + 0.5 + self.off_x) / self.scale_x - 0.5
        out[..., 1] = (p[..., 1] + 0.5 + self.off_y) / self.scale_y - 0.5
        return out

    def on_sensor(self, xy: np.ndarray) -> np.ndarray:
        """Boolean mask of sensor points ``(..., 2)`` that lie on the sensor."""
        p = np.asarray(xy, dtype=np.float64)
        x, y = p[..., 0], p[..., 1]
        return (x >= -0.5) & (x < self.width - 0.5) & (y >= -0.5) & (y < self.height - 0.5)


def to_rgb8(img: np.ndarray) -> np.ndarray:
    """REQ-CAM-1 channel and depth conversion to ``(h, w, 3)`` uint8.

    Grey is replicated to three channels, alpha dropped, 16-bit shifted
    right by 8; a boolean mask becomes 0/255.  Other pixel types raise
    :class:`SiftqualError`.
    """
    a = np.asarray(img)
    if a.dtype == np.bool_:
        a = a.astype(np.uint8) * np.uint8(255)
    elif a.dtype == np.uint16:
        a = (a >> 8).astype(np.uint8)
    elif a.dtype != np.uint8:
        raise SiftqualError(f"unsupported pixel type {a.dtype} (need 8- or 16-bit integers)")
    if a.ndim == 2:
        a = a[:, :, None]
    if a.ndim != 3 or a.shape[2] not in (1, 2, 3, 4):
        raise SiftqualError(f"unsupported image shape {a.shape}")
    c = a.shape[2]
    if c in (1, 2):  # grey, grey + alpha
        a = np.repeat(a[:, :, :1], 3, axis=2)
    elif c == 4:
        a = a[:, :, :3]
    return np.ascontiguousarray(a)


def fit(img: np.ndarray, width: int, height: int) -> tuple[np.ndarray, FitTransform]:
    """REQ-CAM-1: the ``(height, width, 3)`` uint8 sensor image and its transform.

    Channel and depth conversion come first, then scaling by
    ``s = max(W/w, H/h)`` (none when ``s = 1``, ``cv2.INTER_AREA`` when
    shrinking, ``cv2.INTER_LINEAR`` when enlarging), then the centre crop.
    """
    rgb = to_rgb8(img)
    h, w = rgb.shape[:2]
    t = FitTransform.for_size(w, h, width, height)
    if t.scale != 1:
        interp = cv2.INTER_AREA if t.scale < 1 else cv2.INTER_LINEAR
        rgb = cv2.resize(rgb, (t.resized_width, t.resized_height), interpolation=interp)
    out = rgb[t.off_y : t.off_y + height, t.off_x : t.off_x + width]
    return np.ascontiguousarray(out), t


def fit_image(img: np.ndarray, width: int, height: int) -> np.ndarray:
    """REQ-CAM-1: ``img`` fitted to a ``width x height`` sensor, ``(H, W, 3)`` uint8."""
    return fit(img, width, height)[0]
