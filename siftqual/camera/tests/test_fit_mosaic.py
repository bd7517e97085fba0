"""Image fitting (REQ-CAM-1) and RGGB mosaic (REQ-CAM-2, REQ-BAYER-1)."""

from fractions import Fraction

import cv2
import numpy as np
import pytest

from siftqual.camera.fit import FitTransform, fit, fit_image, to_rgb8
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.ground.errors import SiftqualError

RNG = np.random.default_rng(5)


@pytest.mark.parametrize(
    ("src", "dst", "resized", "off"),
    [
        ((741, 500), (160, 96), (160, 108), (0, 6)),  # motorcycle-sized: width limits
        ((512, 512), (160, 96), (160, 160), (0, 32)),
        ((100, 48), (160, 96), (200, 96), (20, 0)),  # enlarge, height limits
        ((160, 120), (160, 96), (160, 120), (0, 12)),  # s = 1
        ((256, 129), (128, 64), (128, 65), (0, 0)),  # h*s = 64.5 exactly: halves up
        ((2048, 1088), (2048, 1088), (2048, 1088), (0, 0)),
    ],
)
def test_fit_geometry(src, dst, resized, off):
    """REQ-CAM-1: s = max(W/w, H/h), exact rounding with halves up, centre-crop offsets."""
    t = FitTransform.for_size(*src, *dst)
    assert t.scale == max(Fraction(dst[0], src[0]), Fraction(dst[1], src[1]))
    assert (t.resized_width, t.resized_height) == resized
    assert (t.off_x, t.off_y) == off


def test_no_resampling_when_scale_is_one():
    """REQ-CAM-1: s = 1 is a pure centre crop."""
    img = RNG.integers(0, 256, (120, 160, 3), dtype=np.uint8)
    assert np.array_equal(fit_image(img, 160, 96), img[12:108])


@pytest.mark.parametrize(
    ("shape", "interp"), [((500, 741, 3), cv2.INTER_AREA), ((48, 100, 3), cv2.INTER_LINEAR)]
)
def test_interpolation_choice(shape, interp):
    """REQ-CAM-1: INTER_AREA when shrinking, INTER_LINEAR when enlarging, then crop."""
    img = RNG.integers(0, 256, shape, dtype=np.uint8)
    out, t = fit(img, 160, 96)
    ref = cv2.resize(img, (t.resized_width, t.resized_height), interpolation=interp)
    assert out.shape == (96, 160, 3) and out.dtype == np.uint8 and out.flags.c_contiguous
    assert np.array_equal(out, ref[t.off_y : t.off_y + 96, t.off_x : t.off_x + 160])


def test_channel_and_depth_conversion():
    """REQ-CAM-1: grey replicated, alpha dropped, 16-bit >> 8, bool to 0/255."""
    g = RNG.integers(0, 256, (96, 160), dtype=np.uint8)
    assert np.array_equal(to_rgb8(g), np.dstack([g, g, g]))
    assert np.array_equal(to_rgb8(g[:, :, None]), np.dstack([g, g, g]))
    assert np.array_equal(to_rgb8(np.dstack([g, 255 - g])), np.dstack([g, g, g]))
    rgba = RNG.integers(0, 256, (96, 160, 4), dtype=np.uint8)
    assert np.array_equal(to_rgb8(rgba), rgba[:, :, :3])
    w = np.array([[0x1234, 0xFFFF, 0x00FF]], dtype=np.uint16)
    assert to_rgb8(w)[0, :, 0].tolist() == [0x12, 0xFF, 0x00]
    assert to_rgb8(np.array([[True, False]]))[0, :, 1].tolist() == [255, 0]
    for bad in (np.zeros((4, 4), np.float32), np.zeros((4, 4, 5), np.uint8), np.zeros(4, np.uint8)):
        with pytest.raises(SiftqualError):
            to_rgb8(bad)


def test_depth_conversion_precedes_scaling():
    """REQ-CAM-1: a 16-bit image is shifted to 8 bits before it is resized."""
    img16 = RNG.integers(0, 65536, (48, 100), dtype=np.uint16)
    out, _t = fit(img16, 160, 96)
    grey8 = (img16 >> 8).astype(np.uint8)
    ref = cv2.resize(np.dstack([grey8] * 3), (200, 96), interpolation=cv2.INTER_LINEAR)
    assert np.array_equal(out, ref[:, 20:180])


def test_transform_maps_a_blob_to_its_sensor_position():
    """REQ-CAM-1: FitTransform.to_sensor carries image points to where the fitted image
    shows them (a blob's centroid), and to_image inverts it."""
    h, w = 48, 100
    yy, xx = np.mgrid[0:h, 0:w]
    cx, cy = 41.0, 23.0
    img = (200 * np.exp(-((xx - cx) ** 2 + (yy - cy) ** 2) / 18.0)).astype(np.uint8)
    out, t = fit(img, 160, 96)
    g = out[:, :, 0].astype(np.float64)
    sy, sx = np.mgrid[0:96, 0:160]
    centroid = np.array([(g * sx).sum() / g.sum(), (g * sy).sum() / g.sum()])
    want = t.to_sensor(np.array([cx, cy]))
    assert np.allclose(centroid, want, atol=0.05)
    pts = RNG.uniform(0, 40, (10, 2))
    assert np.allclose(t.to_image(t.to_sensor(pts)), pts)
    assert t.on_sensor(np.array([[0, 0], [159.4, 95.4], [-0.6, 3], [3, 95.6]])).tolist() == [
        True,
        True,
        False,
        False,
    ]


def test_mosaic_sampling():
    """REQ-CAM-2, REQ-BAYER-1: R at (even, even), G at (even, odd) and (odd, even),
    B at (odd, odd)."""
    rgb = RNG.integers(0, 256, (64, 128, 3), dtype=np.uint8)
    m = mosaic_rggb(rgb)
    assert m.shape == (64, 128) and m.dtype == np.uint8
    for r, c in [(0, 0), (0, 1), (1, 0), (1, 1), (10, 33), (63, 127), (62, 126)]:
        ch = {(0, 0): 0, (0, 1): 1, (1, 0): 1, (1, 1): 2}[(r % 2, c % 2)]
        assert m[r, c] == rgb[r, c, ch]
    with pytest.raises(ValueError):
        mosaic_rggb(rgb[:, :, 0])
