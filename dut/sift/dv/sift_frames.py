"""Synthetic grey frames of the keypoint benches: Gaussian spots placed where the
detector's corners are (the layers' margins, a row of keypoints, a ridge the
edge test rejects, a burst beyond the detector's FIFO).  The detector's bench
and the block's pyuvm sequences both draw them from here."""

from __future__ import annotations

import numpy as np

from siftqual.model import constants


def blobs(
    W: int, H: int, spots: list[tuple[float, float, float, float]], base: float = 128.0
) -> np.ndarray:
    """A grey frame of Gaussian spots (y, x, sigma, amplitude) on a flat ``base``."""
    yy, xx = np.mgrid[0:H, 0:W].astype(np.float64)
    img = np.full((H, W), base)
    for y, x, s, a in spots:
        img += a * np.exp(-((yy - y) ** 2 + (xx - x) ** 2) / (2 * s * s))
    return np.clip(np.round(img), 0, 255).astype(np.uint8)


def margin_frame(W: int, H: int, rng: np.random.Generator) -> np.ndarray:
    """Spots along the margins of layers 1..3 of octaves 0 and 1, both signs, a row of them."""
    spots: list[tuple[float, float, float, float]] = []
    for k in (0, 1):
        f = 1 << k
        for m in constants.MARGIN.values():
            s = 1.6 * (m / 12.0) * f
            for y, x in ((m, m + 3), (H / f - 1 - m, W / f - 1 - m), (m + 5, W / f - 1 - m)):
                spots.append((y * f, x * f, s, float(rng.choice([-90, 90]))))
    # several keypoints on one row, alternating minima and maxima
    for j, x in enumerate(range(16, W - 16, 9)):
        spots.append((30.0, float(x), 1.5, 80.0 if j % 2 else -80.0))
    # a ridge: the edge test rejects its extrema
    yy = np.arange(W)
    ridge = np.exp(-((yy - W * 0.7) ** 2) / (2 * 30.0**2))
    img = blobs(W, H, spots).astype(np.float64)
    img[44:47, :] += 60 * ridge
    return np.clip(img, 0, 255).astype(np.uint8)


def burst_frame(W: int, H: int) -> np.ndarray:
    """Spots every 6 columns on two rows: far more keypoints than the FIFO holds."""
    xs = range(14, W - 14, 6)
    spots = [(24.0, float(x), 2.0, 90.0 if j % 2 else -90.0) for j, x in enumerate(xs)]
    spots += [(40.0, float(x), 2.0, 90.0) for x in xs]
    return blobs(W, H, spots)
