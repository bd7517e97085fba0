"""REQ-GREY-1: Q15 luma, equal to OpenCV for every RGB triple."""

from __future__ import annotations

import cv2
import numpy as np
from skimage import data

from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey


def _all_rgb() -> np.ndarray:
    """All 2^24 RGB triples as one 4096 x 4096 x 3 uint8 image."""
    v = np.arange(1 << 24, dtype=np.uint32)
    rgb = np.empty((1 << 24, 3), np.uint8)
    rgb[:, 0] = v >> 16
    rgb[:, 1] = (v >> 8) & 255
    rgb[:, 2] = v & 255
    return rgb.reshape(4096, 4096, 3)


def test_all_2_24_inputs_equal_opencv():
    """REQ-GREY-1: rgb_to_grey equals cv2 COLOR_RGB2GRAY on all 2^24 inputs."""
    rgb = _all_rgb()
    ours = rgb_to_grey(rgb)
    assert ours.dtype == np.uint8 and ours.shape == (4096, 4096)
    ref = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    bad = np.count_nonzero(ours != ref)
    assert bad == 0, f"{bad} of 2^24 inputs differ from OpenCV"
    # and the SPEC formula itself (exact in int32: at most 255 * 2^15 + 2^14), same inputs
    y = rgb[..., 0].astype(np.int32) * 9798
    y += rgb[..., 1].astype(np.int32) * 19235
    y += rgb[..., 2].astype(np.int32) * 3735
    y += 16384
    y >>= 15
    assert np.array_equal(ours, y)


def test_formula_spot_values():
    """REQ-GREY-1: Y = (9798 R + 19235 G + 3735 B + 16384) >> 15 at hand-picked triples."""
    cases = [
        (0, 0, 0),
        (255, 255, 255),
        (255, 0, 0),
        (0, 255, 0),
        (0, 0, 255),
        (1, 2, 3),
        (128, 64, 200),
        (17, 250, 9),
    ]
    for r, g, b in cases:
        want = (9798 * r + 19235 * g + 3735 * b + 16384) >> 15
        got = int(rgb_to_grey(np.array([[[r, g, b]]], np.uint8))[0, 0])
        assert got == want, (r, g, b)
    # the coefficients sum to 2^15: white stays 255, every grey stays itself
    assert 9798 + 19235 + 3735 == 1 << 15
    greys = np.repeat(np.arange(256, dtype=np.uint8)[:, None], 3, axis=1)[None]
    assert np.array_equal(rgb_to_grey(greys)[0], np.arange(256))


def test_q14_set_would_differ():
    """REQ-GREY-1: the SPEC's note holds: Q14 4899/9617/1868 differs from OpenCV somewhere."""
    rgb = _all_rgb()[::4]  # 4M inputs are enough to find one
    r, g, b = (rgb[..., i].astype(np.int64) for i in range(3))
    q14 = (4899 * r + 9617 * g + 1868 * b + 8192) >> 14
    assert np.count_nonzero(q14 != cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)) > 0


def test_real_image_equals_opencv(spec):
    """REQ-GREY-1: astronaut RGB and its demosaiced mosaic convert exactly as OpenCV does."""
    rgb = data.astronaut()
    assert np.array_equal(rgb_to_grey(rgb), cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY))
    dem = demosaic_rggb(spec.mosaic_rggb(rgb))
    assert np.array_equal(rgb_to_grey(dem), cv2.cvtColor(dem, cv2.COLOR_RGB2GRAY))
