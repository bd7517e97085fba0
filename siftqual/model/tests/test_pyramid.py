"""REQ-DOG-1..5: every Gaussian and DoG layer against an independent integer oracle.

The oracle (conftest ``spec.oracle_pyramid``) uses ``scipy.ndimage.correlate1d``
in int64 with the kernels parsed from the SPEC's own table.
"""

from __future__ import annotations

import numpy as np
import pytest

from siftqual.model.constants import K_INIT, K_LAYER, N_DOG, N_GAUSS, N_OCTAVES
from siftqual.model.pyramid import blur_sum, build_pyramid


def _compare(grey: np.ndarray, spec) -> None:
    model = build_pyramid(grey)
    oracle = spec.oracle_pyramid(grey)
    assert len(model) == len(oracle) == 4
    for k, (mo, oo) in enumerate(zip(model, oracle, strict=True)):
        assert mo.index == k
        assert len(mo.gauss) == 6 and len(mo.dog) == 5
        for i in range(6):
            g = mo.gauss[i].astype(np.int64)
            assert g.shape == oo["gauss"][i].shape, (k, i)
            bad = np.argwhere(g != oo["gauss"][i])
            assert bad.size == 0, f"G[{k}][{i}] differs at {len(bad)} pixels, e.g. {bad[:3]}"
        for i in range(5):
            d = mo.dog[i].astype(np.int64)
            assert np.array_equal(d, oo["dog"][i]), f"D[{k}][{i}]"
            # DoG = difference of the model's own layers (REQ-DOG-2)
            assert np.array_equal(d, mo.gauss[i + 1].astype(np.int64) - mo.gauss[i])


@pytest.mark.parametrize(
    "name,w,h", [("camera", 256, 128), ("astronaut", 256, 192), ("coins", 160, 96)]
)
def test_real_image_every_layer(spec, name, w, h):
    """REQ-DOG-1, REQ-DOG-2, REQ-DOG-3, REQ-DOG-4, REQ-DOG-5: real photographs, all 24 G layers."""
    _compare(spec.real_grey(name, w, h), spec)


@pytest.mark.parametrize("w,h", [(128, 64), (144, 80), (256, 128)])
def test_random_every_layer(spec, w, h):
    """REQ-DOG-3, REQ-DOG-4, REQ-DOG-5: uniform random grey (worst case for rounding)."""
    rng = np.random.default_rng(w * h)
    _compare(rng.integers(0, 256, (h, w), dtype=np.uint8), spec)


def test_extreme_images_every_layer(spec):
    """REQ-DOG-2, REQ-DOG-4: 0/255 checkerboard and stripes reach the value extremes exactly."""
    yy, xx = np.mgrid[0:64, 0:128]
    for img in (((yy + xx) & 1) * 255, (xx & 1) * 255, ((yy >> 3) & 1) * 255):
        _compare(img.astype(np.uint8), spec)


def test_tiny_octaves_kernel_wider_than_image(spec):
    """REQ-DOG-1, REQ-DOG-4, REQ-DOG-5: octave 3 of 128x64 is 16x8: fewer rows than K_5 has taps.

    Octave 3 is also recomputed with the SPEC's double sum over clamped indices.
    """
    rng = np.random.default_rng(5)
    grey = rng.integers(0, 256, (64, 128), dtype=np.uint8)
    model = build_pyramid(grey)
    assert [o.gauss[0].shape for o in model] == [(64, 128), (32, 64), (16, 32), (8, 16)]
    _compare(grey, spec)
    o3 = model[3]
    for i in range(1, 6):
        taps = spec.kernels()[f"K_{i}"]
        prev = o3.gauss[i - 1].astype(np.int64)
        want = (spec.blur_sum_loops(prev, taps) + (1 << 19)) >> 20
        assert np.array_equal(o3.gauss[i], want), f"G[3][{i}]"


def test_blur_sum_exact_and_order_free(spec):
    """REQ-DOG-4: S is the exact separable sum (no rounding between passes, either order)."""
    rng = np.random.default_rng(11)
    for shape in [(7, 5), (12, 20), (3, 30)]:
        x = rng.integers(0, 4081, shape).astype(np.int16)
        for taps in (K_INIT, *K_LAYER.values()):
            got = blur_sum(x, taps)
            assert got.dtype == np.int64
            assert np.array_equal(got, spec.blur_sum_loops(x, taps)), (shape, len(taps))
            assert np.array_equal(got, spec.blur_sum(x.T, taps).T)


def test_first_layer_rounding_shift():
    """REQ-DOG-4: G[0][0] = (S_init + 2^15) >> 16 (flat images give exactly grey * 16)."""
    for g in (0, 1, 100, 254, 255):
        grey = np.full((64, 128), g, np.uint8)
        octs = build_pyramid(grey)
        for o in octs:
            for layer in o.gauss:
                assert np.all(layer == 16 * g)
            for d in o.dog:
                assert not d.any()


def test_rounding_halfway_cases(spec):
    """REQ-DOG-4: (S + 2^19) >> 20 rounds halves up; an impulse makes S hit k * 2^20 / 2 sums."""
    # a single bright pixel: S values are products of taps, many exact halves after >> 20
    grey = np.zeros((64, 128), np.uint8)
    grey[32, 64] = 255
    grey[10, 10] = 1
    _compare(grey, spec)


def test_value_ranges(spec):
    """REQ-DOG-2: G is U8.4 (0..4080, fits 12 bits); D is 13-bit two's complement."""
    rng = np.random.default_rng(2)
    imgs = [
        spec.real_grey("camera", 256, 128),
        rng.integers(0, 256, (64, 128), dtype=np.uint8),
        (np.indices((64, 128)).sum(axis=0) % 2 * 255).astype(np.uint8),
    ]
    for img in imgs:
        for o in build_pyramid(img):
            for g in o.gauss:
                assert g.min() >= 0 and g.max() <= 4080
            for d in o.dog:
                assert d.min() >= -4096 and d.max() <= 4095


def test_octave_geometry_and_decimation():
    """REQ-DOG-1, REQ-DOG-5: W_k = W >> k, 6 G and 5 D layers; G[k+1][0] = G[k][3][::2, ::2]."""
    assert (N_OCTAVES, N_GAUSS, N_DOG) == (4, 6, 5)
    grey = np.random.default_rng(9).integers(0, 256, (96, 160), dtype=np.uint8)
    octs = build_pyramid(grey)
    for k, o in enumerate(octs):
        assert o.gauss[0].shape == (96 >> k, 160 >> k)
        assert all(g.shape == (96 >> k, 160 >> k) for g in o.gauss)
        assert all(d.shape == (96 >> k, 160 >> k) for d in o.dog)
        if k:
            prev = octs[k - 1].gauss[3]
            assert np.array_equal(o.gauss[0], prev[0::2, 0::2])


def test_layer_scales_follow_sigma_i(spec):
    """REQ-DOG-1: layer i has scale 1.0 * 2^(i/3): the measured blur of an impulse matches."""
    # The variance of a kernel cascade is the sum of the tap variances; an impulse's
    # G[0][i] second moment must be sigma_i^2 - 0.5^2 (the assumed camera blur) within 2 %.
    kern = spec.kernels()

    def var(taps):
        t = np.asarray(taps, float)
        u = np.arange(len(t)) - len(t) // 2
        return float((t * u * u).sum() / t.sum())

    total = var(kern["K_init"])
    assert abs(total - (1.0**2 - 0.25)) < 0.02 * 1.0**2
    for i in range(1, 6):
        total += var(kern[f"K_{i}"])
        sigma_i = 1.0 * 2 ** (i / 3)
        assert abs(total - (sigma_i**2 - 0.25)) < 0.02 * sigma_i**2, i


def test_a_frame_pyramid_depends_on_itself_only():
    """REQ-DOG-6: a frame's layers are the same alone, after another frame and after a cut one.

    The model side of the hardware rule: every layer of a frame is a function
    of that frame's grey pixels only, W_k x H_k values per layer, so the RTL's
    streams of back-to-back or abandoned frames have one reference each.
    """
    rng = np.random.default_rng(6)
    a, b = (rng.integers(0, 256, (64, 128), dtype=np.uint8) for _ in range(2))
    alone = build_pyramid(b)
    build_pyramid(a)
    build_pyramid(a[:17])  # a cut frame: fewer rows
    again = build_pyramid(b)
    for k, (x, y) in enumerate(zip(alone, again, strict=True)):
        for i in range(N_GAUSS):
            assert x.gauss[i].shape == (64 >> k, 128 >> k)
            assert x.gauss[i].flags.c_contiguous and np.array_equal(x.gauss[i], y.gauss[i])
        for i in range(N_DOG):
            assert np.array_equal(x.dog[i], y.dog[i])
