"""RGGB bilinear demosaic and grey conversion (REQ-BAYER, REQ-GREY)."""

from __future__ import annotations

import numpy as np


def _avg4(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    return (a + b + c + d + 2) >> 2


def _avg2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (a + b + 1) >> 1


def demosaic_rggb(bayer: np.ndarray) -> np.ndarray:
    """(H, W) uint8 RGGB mosaic to (H, W, 3) uint8 RGB (REQ-BAYER-1..3)."""
    if bayer.ndim != 2 or bayer.shape[0] < 3 or bayer.shape[1] < 3:
        raise ValueError(f"mosaic must be 2-D and at least 3x3, got {bayer.shape}")
    m = bayer.astype(np.int32)
    h, w = m.shape
    # Neighbours of every interior pixel, as views of the full mosaic.
    c = m[1:-1, 1:-1]
    n, s = m[:-2, 1:-1], m[2:, 1:-1]
    west, e = m[1:-1, :-2], m[1:-1, 2:]
    nw, ne, sw, se = m[:-2, :-2], m[:-2, 2:], m[2:, :-2], m[2:, 2:]
    cross = _avg4(n, s, west, e)
    diag = _avg4(nw, ne, sw, se)
    horiz = _avg2(west, e)
    vert = _avg2(n, s)

    # Site class of interior pixel (r, c) in full coordinates (r = 1.., c = 1..).
    rows = np.arange(1, h - 1)[:, None] & 1
    cols = np.arange(1, w - 1)[None, :] & 1
    r_site = (rows == 0) & (cols == 0)
    b_site = (rows == 1) & (cols == 1)
    g_rrow = (rows == 0) & (cols == 1)  # G on an R row; the rest are G on a B row

    red = np.where(r_site, c, np.where(b_site, diag, np.where(g_rrow, horiz, vert)))
    green = np.where(r_site | b_site, cross, c)
    blue = np.where(b_site, c, np.where(r_site, diag, np.where(g_rrow, vert, horiz)))

    out = np.empty((h, w, 3), dtype=np.uint8)
    out[1:-1, 1:-1, 0] = red
    out[1:-1, 1:-1, 1] = green
    out[1:-1, 1:-1, 2] = blue
    # REQ-BAYER-3: rows first (over the interior columns), then columns over all rows.
    out[0, 1:-1] = out[1, 1:-1]
    out[-1, 1:-1] = out[-2, 1:-1]
    out[:, 0] = out[:, 1]
    out[:, -1] = out[:, -2]
    return out


#: Q15 luma coefficients of REQ-GREY-1.
GREY_R, GREY_G, GREY_B, GREY_SHIFT = 9798, 19235, 3735, 15


def rgb_to_grey(rgb: np.ndarray) -> np.ndarray:
    """(H, W, 3) uint8 RGB to (H, W) uint8 grey (REQ-GREY-1)."""
    r = rgb[..., 0].astype(np.int32)
    g = rgb[..., 1].astype(np.int32)
    b = rgb[..., 2].astype(np.int32)
    y = (GREY_R * r + GREY_G * g + GREY_B * b + (1 << (GREY_SHIFT - 1))) >> GREY_SHIFT
    return y.astype(np.uint8)
