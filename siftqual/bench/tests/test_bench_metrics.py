"""Ground truth, precision, Wilson interval and targets of the benchmark, on hand-made cases."""

import math

import cv2
import numpy as np
import pytest

from siftqual.bench import datasets, quality, quality_table

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

W, H = 640, 480


def _forward(hs, px, py):
    """Frame 0 point -> frame 1 point under the 2x3 affine hs."""
    return hs[0, 0] * px + hs[0, 1] * py + hs[0, 2], hs[1, 0] * px + hs[1, 1] * py + hs[1, 2]


def test_similarity_is_5_degrees_and_0_75_about_the_centre():
    hs = datasets.similarity(W, H)
    x, y = _forward(hs, W / 2, H / 2)
    assert (x, y) == pytest.approx((W / 2, H / 2))
    assert math.hypot(hs[0, 0], hs[1, 0]) == pytest.approx(0.75)
    assert math.degrees(math.atan2(hs[0, 1], hs[0, 0])) == pytest.approx(5.0)


def test_homography_known_correct_and_wrong_match():
    hs = datasets.similarity(W, H)
    px, py = 100.0, 50.0
    x, y = _forward(hs, px, py)
    xy = np.array(
        [
            [x, y, px, py],  # exact
            [x + 2.0 * 0.75, y, px, py],  # back-projects 2 px away: correct
            [x, y, px + 2.9, py + 0.0],  # 2.9 px: correct
            [x, y, px + 2.5, py + 2.5],  # 3.54 px Euclidean, each axis under 3: wrong
            [x, y, px + 40.0, py - 7.0],  # far: wrong
        ]
    )
    ok = quality.homography_correct(xy, hs)
    assert ok.tolist() == [True, True, True, False, False]


def test_homography_pair_frames_follow_hs():
    pair = datasets.make_homography_pair("camera", W, H)
    assert pair.frame0.shape == pair.frame1.shape == (H, W, 3)
    centre = (slice(H // 4, 3 * H // 4), slice(W // 4, 3 * W // 4))

    def residual(m):
        warped = cv2.warpAffine(pair.frame0, m, (W, H), flags=cv2.INTER_LINEAR)
        return np.abs(warped[centre].astype(float) - pair.frame1[centre]).mean()

    # frame 1 is frame 0 mapped by hs (up to double resampling), not by a near miss.
    unrotated = cv2.getRotationMatrix2D((W / 2, H / 2), 0.0, 0.75)
    assert residual(pair.hs) < 4.0
    assert residual(pair.hs) < residual(unrotated) / 3


def test_stereo_known_correct_wrong_and_excluded():
    disp = np.full((20, 30), 5.0, np.float32)
    disp[3, 4] = np.inf
    xy = np.array(
        [
            [10.0, 8.0, 15.0, 8.0],  # 15 - 5 = 10, same row: correct
            [12.0, 10.0, 15.0, 8.0],  # off by 2 in x and y: correct
            [6.0, 8.0, 15.0, 8.0],  # off by 4 in x: wrong
            [10.0, 12.0, 15.0, 8.0],  # off by 4 in y: wrong
            [0.0, 3.0, 4.0, 3.0],  # unknown disparity: excluded
            [0.0, 3.0, 40.0, 3.0],  # left point outside the map: excluded
        ]
    )
    correct, valid = quality.stereo_correct(xy, disp)
    assert correct.tolist() == [True, True, False, False, False, False]
    assert valid.tolist() == [True, True, True, True, False, False]
    s = quality.score(correct, valid)
    assert (s.matches, s.correct, s.excluded) == (4, 2, 2)
    assert s.precision == pytest.approx(0.5)


def test_stereo_pair_crop_keeps_disparity_consistent():
    sp = datasets.make_stereo_pair()
    assert sp.left.shape == sp.right.shape == (datasets.STEREO_H, datasets.STEREO_W, 3)
    assert sp.disparity.shape == (datasets.STEREO_H, datasets.STEREO_W)
    assert np.isfinite(sp.disparity).mean() > 0.5


def test_wilson_interval_reference_values():
    # Reference: 8/10 -> (0.4902, 0.9433), 0/10 -> (0, 0.2775), 10/10 -> (0.7225, 1).
    assert quality.wilson_interval(8, 10) == pytest.approx((0.4902, 0.9433), abs=1e-4)
    assert quality.wilson_interval(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    assert quality.wilson_interval(10, 10) == pytest.approx((0.7225, 1.0), abs=1e-4)
    assert quality.wilson_interval(0, 0) == (0.0, 1.0)
    lo, hi = quality.wilson_interval(900, 1000)
    assert lo < 0.9 < hi and hi - lo < 0.04
    with pytest.raises(ValueError):
        quality.wilson_interval(3, 2)


def test_aggregate_is_sum_of_correct_over_sum_of_matches():
    a = quality.Score(matches=10, correct=10)
    b = quality.Score(matches=90, correct=45, excluded=3)
    total = quality.aggregate([a, b])
    assert (total.matches, total.correct, total.excluded) == (100, 55, 3)
    assert total.precision == pytest.approx(0.55)  # not the mean of 1.0 and 0.5
    assert quality.Score().precision is None


def test_model_rows_map_to_current_and_previous_coordinates():
    rows = np.array([[0, 7, 11, 12, 21, 22, 500]])
    assert quality.model_xy(rows).tolist() == [[11.0, 12.0, 21.0, 22.0]]


def test_mosaic_rggb_sites():
    rgb = np.zeros((4, 4, 3), np.uint8)
    rgb[..., 0], rgb[..., 1], rgb[..., 2] = 10, 20, 30
    m = datasets.mosaic_rggb(rgb)
    assert m.tolist() == [[10, 20, 10, 20], [20, 30, 20, 30]] * 2


def test_targets_pass_and_fail():
    assert quality_table.Target("t", 0.95, 0.9).passed
    assert quality_table.Target("t", 0.9, 0.9).passed
    assert not quality_table.Target("t", 0.85, 0.9).passed
    assert not quality_table.Target("t", None, 0.9).passed
    assert quality_table.Target("t", None, 30.0, none_passes=True).passed
    assert quality_table.Target("t", 0.5, None).passed


def test_stage_times_runs_the_pipelines_stages_on_a_small_frame() -> None:
    """The speed table's per-stage loop drives the model as FramePipeline.process does."""
    from siftqual.bench import datasets
    from siftqual.bench.speed import STAGES, stage_times
    from siftqual.model.config import PipelineConfig
    from siftqual.model.pipeline import FramePipeline

    rgb = datasets.fit(datasets.load_photo("astronaut"), 320, 240)
    pipe = FramePipeline(PipelineConfig(width=320, height=240))
    for _ in range(2):  # the second frame matches against the first
        out = stage_times(pipe, datasets.mosaic_rggb(rgb))
    assert set(out) == set(STAGES) and all(t >= 0 for t in out.values())
