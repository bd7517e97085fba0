"""REQ-BAYER-1..3: the RGGB bilinear demosaic, against OpenCV and by hand."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from skimage import data

from siftqual.model.demosaic import demosaic_rggb


def _assert_equal_cv2(m: np.ndarray) -> None:
    ours = demosaic_rggb(m)
    ref = cv2.cvtColor(m, cv2.COLOR_BayerRGGB2RGB)
    assert ours.dtype == np.uint8
    assert ours.shape == (*m.shape, 3)
    diff = np.argwhere(ours != ref)
    assert diff.size == 0, f"{len(diff)} values differ from OpenCV, first at {diff[:5].tolist()}"


@pytest.mark.parametrize(
    "h,w",
    [(3, 3), (3, 4), (4, 3), (5, 7), (8, 8), (9, 16), (31, 17), (64, 128), (65, 129), (100, 37)],
)
def test_random_mosaic_equals_opencv(h, w):
    """REQ-BAYER-2, REQ-BAYER-3: random mosaics equal cv2 COLOR_BayerRGGB2RGB on every pixel."""
    rng = np.random.default_rng(1000 * h + w)
    for _ in range(3):
        _assert_equal_cv2(rng.integers(0, 256, (h, w), dtype=np.uint8))


def test_extreme_mosaics_equal_opencv():
    """REQ-BAYER-2, REQ-BAYER-3: all-0, all-255 and 0/255 checkerboards (rounding extremes)."""
    h, w = 64, 128
    yy, xx = np.mgrid[0:h, 0:w]
    for m in (
        np.zeros((h, w), np.uint8),
        np.full((h, w), 255, np.uint8),
        (((yy + xx) & 1) * 255).astype(np.uint8),
        ((yy & 1) * 255).astype(np.uint8),
        ((xx & 1) * 255).astype(np.uint8),
        (((yy >> 1) + (xx >> 1)) & 1).astype(np.uint8) * 255,
    ):
        _assert_equal_cv2(m)


def test_real_image_mosaic_equals_opencv(spec):
    """REQ-BAYER-1..3: skimage astronaut, mosaicked RGGB, equals OpenCV on every pixel."""
    rgb = data.astronaut()
    m = spec.mosaic_rggb(rgb)
    _assert_equal_cv2(m)
    # and on an odd-sized crop, so that the last row/column is of the other parity
    _assert_equal_cv2(np.ascontiguousarray(m[1:300, 3:258]))


def test_real_image_sites_keep_their_own_sample(spec):
    """REQ-BAYER-1, REQ-BAYER-2: every interior site outputs its own mosaic value in its colour."""
    rgb = data.astronaut()[:64, :128]
    m = spec.mosaic_rggb(rgb)
    out = demosaic_rggb(m)
    inner = (slice(1, -1), slice(1, -1))
    # sampled colour of every site, from the RGGB pattern
    colour = np.empty(m.shape, np.int64)
    colour[0::2, 0::2], colour[0::2, 1::2], colour[1::2, 0::2], colour[1::2, 1::2] = 0, 1, 1, 2
    rr, cc = np.mgrid[0 : m.shape[0], 0 : m.shape[1]]
    got = out[rr, cc, colour][inner]
    assert np.array_equal(got, m[inner])
    # ... and that value is the original image's channel (the mosaic samples RGGB)
    assert np.array_equal(got, rgb[rr, cc, colour][inner])


def _hand(m: list[list[int]], r: int, c: int) -> tuple[int, int, int]:
    """The REQ-BAYER-2 table written out for one interior pixel."""
    N, S, W, E = m[r - 1][c], m[r + 1][c], m[r][c - 1], m[r][c + 1]
    NW, NE, SW, SE = m[r - 1][c - 1], m[r - 1][c + 1], m[r + 1][c - 1], m[r + 1][c + 1]
    x = m[r][c]

    def avg4(a, b, c_, d):
        return (a + b + c_ + d + 2) >> 2

    def avg2(a, b):
        return (a + b + 1) >> 1

    if r % 2 == 0 and c % 2 == 0:  # R site
        return x, avg4(N, S, W, E), avg4(NW, NE, SW, SE)
    if r % 2 == 0:  # G on an R row
        return avg2(W, E), x, avg2(N, S)
    if c % 2 == 0:  # G on a B row
        return avg2(N, S), x, avg2(W, E)
    return avg4(NW, NE, SW, SE), avg4(N, S, W, E), x  # B site


def test_tiny_mosaic_by_hand():
    """REQ-BAYER-1, REQ-BAYER-2, REQ-BAYER-3: a 4x4 mosaic worked out by hand."""
    m = [
        [10, 20, 30, 40],
        [50, 61, 70, 81],
        [90, 100, 110, 120],
        [131, 140, 151, 160],
    ]
    # Interior pixels, by hand from the table:
    # (1,1) B site: R = avg4(10,30,90,110) = (240+2)>>2 = 60, G = avg4(20,100,50,70) = 60, B = 61
    # (1,2) G on a B row: R = avg2(30,110) = 70, G = 70, B = avg2(61,81) = 71
    # (2,1) G on an R row: R = avg2(90,110) = 100, G = 100, B = avg2(61,140) = 101
    # (2,2) R site: R = 110, G = avg4(70,151,100,120) = (441+2)>>2 = 110,
    #       B = avg4(61,81,140,160) = (442+2)>>2 = 111
    interior = {
        (1, 1): (60, 60, 61),
        (1, 2): (70, 70, 71),
        (2, 1): (100, 100, 101),
        (2, 2): (110, 110, 111),
    }
    for (r, c), rgb in interior.items():
        assert _hand(m, r, c) == rgb
    # REQ-BAYER-3: rows 0 and 3 copy rows 1 and 2, then columns 0 and 3 copy 1 and 2.
    row1 = [interior[(1, 1)], interior[(1, 1)], interior[(1, 2)], interior[(1, 2)]]
    row2 = [interior[(2, 1)], interior[(2, 1)], interior[(2, 2)], interior[(2, 2)]]
    expected = np.array([row1, row1, row2, row2], np.uint8)
    got = demosaic_rggb(np.array(m, np.uint8))
    assert np.array_equal(got, expected)
    assert np.array_equal(got, cv2.cvtColor(np.array(m, np.uint8), cv2.COLOR_BayerRGGB2RGB))


def test_interior_matches_hand_table_on_random_mosaic():
    """REQ-BAYER-2: every interior pixel of a random 9x12 mosaic equals the SPEC table."""
    rng = np.random.default_rng(7)
    m = rng.integers(0, 256, (9, 12), dtype=np.uint8)
    out = demosaic_rggb(m)
    ml = m.astype(int).tolist()
    for r in range(1, 8):
        for c in range(1, 11):
            assert tuple(int(v) for v in out[r, c]) == _hand(ml, r, c), (r, c)


def test_border_rule():
    """REQ-BAYER-3: rows 0/H-1 copy rows 1/H-2 on interior columns; columns 0/W-1 copy 1/W-2."""
    rng = np.random.default_rng(3)
    for h, w in [(6, 10), (7, 11), (64, 128)]:
        m = rng.integers(0, 256, (h, w), dtype=np.uint8)
        out = demosaic_rggb(m)
        assert np.array_equal(out[0, 1:-1], out[1, 1:-1])
        assert np.array_equal(out[-1, 1:-1], out[-2, 1:-1])
        assert np.array_equal(out[:, 0], out[:, 1])
        assert np.array_equal(out[:, -1], out[:, -2])
        # corners therefore come from the interior diagonal neighbour
        assert np.array_equal(out[0, 0], out[1, 1])
        assert np.array_equal(out[-1, -1], out[-2, -2])
        assert np.array_equal(out[0, -1], out[1, -2])
        assert np.array_equal(out[-1, 0], out[-2, 1])
        # the border never depends on the border of the mosaic
        m2 = m.copy()
        m2[0, :], m2[-1, :], m2[:, 0], m2[:, -1] = 0, 255, 17, 201
        out2 = demosaic_rggb(m2)
        assert np.array_equal(out2[2:-2, 2:-2], out[2:-2, 2:-2])


def test_rejects_too_small():
    """REQ-BAYER-2: a mosaic without an interior pixel is refused."""
    with pytest.raises(ValueError):
        demosaic_rggb(np.zeros((2, 8), np.uint8))
    with pytest.raises(ValueError):
        demosaic_rggb(np.zeros((8,), np.uint8))


def test_a_frame_depends_on_itself_only():
    """REQ-BAYER-5: in the pipeline, a frame's RGB and grey are a function of that
    frame's mosaic alone (what the RTL's clean start after an abandoned frame relies
    on): the same mosaic after two different frames gives the same pixels."""
    from siftqual.model.config import PipelineConfig
    from siftqual.model.pipeline import FramePipeline
    from siftqual.model.types import RxFrame

    rng = np.random.default_rng(21)
    w, h = 128, 64
    frames = [rng.integers(0, 256, (h, w), np.uint8) for _ in range(3)]
    outs = []
    for first in (frames[0], frames[2]):
        pipe = FramePipeline(PipelineConfig(width=w, height=h))
        pipe.process(RxFrame(0, 1, 0, first))
        outs.append(pipe.process(RxFrame(1, 2, 0, frames[1])))
    assert outs[0].rgb.shape == (h, w, 3)
    assert np.array_equal(outs[0].rgb, outs[1].rgb)
    assert np.array_equal(outs[0].grey, outs[1].grey)
    assert np.array_equal(outs[0].rgb, demosaic_rggb(frames[1]))
