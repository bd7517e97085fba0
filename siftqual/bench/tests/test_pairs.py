"""The pair generator: ground truth, coverage, photometry, noise; the sets' make-up."""

import cv2
import numpy as np
import pytest

from siftqual.bench import datasets, pairs, quality, sets
from siftqual.bench.pairs import PairSpec, Transform

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

W, H = 640, 480

#: Dot centres of the synthetic photo (x, y), away from its edges.
DOTS = [(x, y) for x in range(40, 500, 60) for y in range(40, 380, 55)]


def _dot_photo() -> np.ndarray:
    """A 540 x 420 grey photo with Gaussian dots of known centres."""
    yy, xx = np.mgrid[0:420, 0:540].astype(float)
    img = np.full((420, 540), 40.0)
    for x, y in DOTS:
        img += 200.0 * np.exp(-((xx - x) ** 2 + (yy - y) ** 2) / (2 * 3.0**2))
    grey = np.clip(np.rint(img), 0, 255).astype(np.uint8)
    return np.repeat(grey[:, :, None], 3, axis=2)


def _centroids(frame: np.ndarray) -> np.ndarray:
    """(N, 2) intensity centroids of the bright blobs fully inside the frame."""
    g = frame[:, :, 0].astype(float)
    n, labels, stats, _ = cv2.connectedComponentsWithStats((g > 120).astype(np.uint8))
    out = []
    for k in range(1, n):
        x, y, w, h, _ = stats[k]
        if x == 0 or y == 0 or x + w >= frame.shape[1] or y + h >= frame.shape[0]:
            continue
        ys, xs = np.nonzero(labels == k)
        wt = g[ys, xs] - 40.0
        out.append((np.sum(xs * wt) / wt.sum(), np.sum(ys * wt) / wt.sum()))
    return np.array(out).reshape(-1, 2)


@pytest.mark.parametrize(
    "t",
    [Transform(25.0, 0.8), Transform(-30.0, 1.4), Transform(0.0, 0.7), Transform(12.0, 1.0)],
    ids=lambda t: t.label,
)
def test_hs_maps_frame0_content_onto_the_same_content_in_frame1(t):
    p = pairs.make_pair(_dot_photo(), W, H, t)
    c0, c1 = _centroids(p.frame0), _centroids(p.frame1)
    assert len(c0) >= 6 and len(c1) >= 6
    mapped = c0 @ p.hs[:, :2].T + p.hs[:, 2]
    inside = (mapped[:, 0] > 10) & (mapped[:, 0] < W - 10)
    inside &= (mapped[:, 1] > 10) & (mapped[:, 1] < H - 10)
    assert inside.sum() >= 4
    dist = np.hypot(*(mapped[inside, None, :] - c1[None, :, :]).transpose(2, 0, 1)).min(axis=1)
    assert dist.max() < 0.5  # every frame-0 dot lands on a frame-1 dot


@pytest.mark.parametrize("size", [(W, H), (2048, 1088)])
@pytest.mark.parametrize(
    "t", [Transform(30.0, 0.7), Transform(-30.0, 1.4), Transform(17.0, 1.0)], ids=lambda t: t.label
)
def test_both_frames_show_photograph_everywhere_at_the_smallest_zoom(size, t):
    photo = np.full((300, 451, 3), 200, np.uint8)  # a border would show as 0
    p = pairs.make_pair(photo, *size, t)
    assert p.frame0.min() == p.frame1.min() == 200
    assert p.frame0.max() == p.frame1.max() == 200
    # The zoom is the smallest that covers: 2 % less and a frame would need a border.
    m0 = pairs.placement(p.zoom * 0.98, 451, 300, *size)
    m1 = (pairs.affine3(p.hs) @ pairs.affine3(m0))[:2]
    worst = []
    for m in (m0, m1):
        x0, x1, y0, y1 = pairs.photo_source_bounds(m, *size)
        worst.append(min(x0, y0, 450 - x1, 299 - y1))
    assert min(worst) < 0


def test_gain_and_gamma_change_frame1_only():
    photo = np.full((300, 400, 3), 100, np.uint8)
    photo[:150] = 200
    p = pairs.make_pair(photo, W, H, Transform(gain=1.5, gamma=0.8))
    f0, f1 = p.frame0[:, :, 0], p.frame1[:, :, 0]
    assert set(np.unique(f0[[5, -5], W // 2]).tolist()) == {200, 100}
    dark = round(255 * 1.5 * (100 / 255) ** 0.8)  # 143
    assert f1[-5, W // 2] == dark
    assert f1[5, W // 2] == 255  # 200 saturates
    p2 = pairs.make_pair(photo, W, H, Transform(gain=0.6))
    assert p2.frame1[-5, W // 2, 0] == 60 and p2.frame0[-5, W // 2, 0] == 100


def test_noise_is_on_both_frames_independent_and_seeded():
    photo = np.full((300, 400, 3), 128, np.uint8)
    t = Transform(noise_sigma=4.0, seed=7)
    a, b = pairs.make_pair(photo, W, H, t), pairs.make_pair(photo, W, H, t)
    c = pairs.make_pair(photo, W, H, Transform(noise_sigma=4.0, seed=8))
    f0, f1 = a.frame0.astype(float) - 128, a.frame1.astype(float) - 128
    assert f0.std() == pytest.approx(4.0, rel=0.05) and f1.std() == pytest.approx(4.0, rel=0.05)
    assert abs(np.corrcoef(f0.ravel(), f1.ravel())[0, 1]) < 0.02
    assert np.array_equal(a.frame1, b.frame1)
    assert not np.array_equal(a.frame1, c.frame1)


def test_opencv_matches_judged_by_hs_are_mostly_correct_and_not_by_a_wrong_hs():
    spec = PairSpec("astronaut", Transform(30.0, 0.8, gain=1.3, noise_sigma=3.0, seed=1), W, H)
    p = datasets.make_spec_pair(spec)
    cv = quality.opencv_match(quality.cv_grey(p.frame0), quality.cv_grey(p.frame1))
    right = quality.score(*quality.homography_judge(p.hs)(cv.xy))
    wrong_hs = Transform(-30.0, 0.8).similarity(W, H)
    wrong = quality.score(*quality.homography_judge(wrong_hs)(cv.xy))
    assert right.matches > 100
    assert right.precision > 0.8
    assert wrong.precision < 0.1


def test_figure5_pairs_keep_their_transform():
    p = datasets.make_homography_pair("camera", W, H)
    assert np.allclose(p.hs, datasets.similarity(W, H))
    assert p.transform == datasets.FIG5
    assert p.frame0.shape == p.frame1.shape == (H, W, 3)


def test_stereo_images_load_as_photographs():
    sp = datasets.make_stereo_pair()
    left = datasets.load_photo("motorcycle_left")
    assert left.shape[2] == 3 and left.shape[0] >= sp.left.shape[0]
    with pytest.raises(ValueError):
        datasets.load_photo("no_such_photo")


def _kinds(specs, size):
    out = set()
    for s in specs:
        if s.size != size:
            continue
        t = s.transform
        out |= {f"gain{t.gain:g}", f"gamma{t.gamma:g}", f"x{t.scale:g}", *t.kinds}
        if abs(t.rotation_deg) >= 30:
            out.add("rot30")
        if len(t.kinds) >= 3:
            out.add("combination")
    return out


NEEDED = {"gain0.6", "gain1.5", "gamma0.8", "gamma1.25", "x0.7", "x1.4", "rot30", "noise"}


@pytest.mark.parametrize("name", [sets.TUNING, sets.HELD_OUT])
@pytest.mark.parametrize("size", [sets.SMALL, sets.LARGE])
def test_each_set_covers_every_kind_of_change_at_both_sizes(name, size):
    specs = sets.homography_sets(full=True)[name]
    assert NEEDED | {"combination"} <= _kinds(specs, size)


def test_held_out_shares_no_photograph_and_no_transform_with_tuning():
    full = sets.homography_sets(full=True)
    tune, held = full[sets.TUNING], full[sets.HELD_OUT]
    assert not {s.photo for s in tune} & {s.photo for s in held}
    assert not {s.transform for s in tune} & {s.transform for s in held}
    assert {s.photo for s in tune} <= set(sets.TUNING_PHOTOS)
    assert len({s.name + str(s.size) for s in held}) == len(held)  # no pair twice
    for s in {s.photo for s in tune + held}:
        assert datasets.load_photo(s).dtype == np.uint8


def test_quick_sets_are_a_handful_of_small_pairs():
    quick = sets.homography_sets(full=False)
    specs = [s for v in quick.values() for s in v]
    assert 2 <= len(specs) <= 6
    assert all(s.size == sets.SMALL for s in specs)
    full = sets.homography_sets(full=True)
    assert {s.photo for s in quick[sets.HELD_OUT]} <= {s.photo for s in full[sets.HELD_OUT]}
