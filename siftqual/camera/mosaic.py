"""RGGB Bayer sampling of an RGB image (dut/SPEC.md REQ-CAM-2, REQ-BAYER-1)."""

from __future__ import annotations

import numpy as np


def mosaic_rggb(rgb: np.ndarray) -> np.ndarray:
    """``(H, W) uint8`` BayerRG8 mosaic of an ``(H, W, 3)`` uint8 RGB image.

    R at (even row, even column), G at (even, odd) and (odd, even), B at
    (odd, odd).
    """
    a = np.asarray(rgb)
    if a.ndim != 3 or a.shape[2] != 3 or a.dtype != np.uint8:
        raise ValueError(f"expected (H, W, 3) uint8 RGB, got {a.shape} {a.dtype}")
    m = np.empty(a.shape[:2], dtype=np.uint8)
    m[0::2, 0::2] = a[0::2, 0::2, 0]
    m[0::2, 1::2] = a[0::2, 1::2, 1]
    m[1::2, 0::2] = a[1::2, 0::2, 1]
    m[1::2, 1::2] = a[1::2, 1::2, 2]
    return m
