"""The benchmark's sets of homography pairs: tuning, held-out and quick.

* **Tuning**: the photographs the model's constants and reset values were
  chosen on, under a spread of transforms (brightness, gamma, rotation,
  scale, noise and combinations) at 640x480 and a few at 2048x1088.
* **Held-out**: photographs never in the tuning set, under transforms that
  are none of the tuning transforms (each reaches the same extremes, gain
  0.6 and 1.5, gamma 0.8 and 1.25, rotation 30 degrees, scale 0.7 and 1.4,
  but with other values on the other axes, other combinations and other
  noise seeds), at both sizes: the honest figure, reported apart.
* **Quick**: a handful of small pairs from both, for the tests.

Pairs cycle through the photographs and the transforms together, so that
every transform is seen on several photographs and every photograph under
several transforms, at a bench time of a few minutes.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import cycle, islice

from . import datasets
from .pairs import PairSpec, Transform

#: The two sensor sizes of the benchmark (W, H).
SMALL: tuple[int, int] = (datasets.SENSOR_W, datasets.SENSOR_H)
LARGE: tuple[int, int] = (2048, 1088)

#: Set names, in report order (the stereo pair is a set of its own).
TUNING, HELD_OUT, STEREO = "tuning", "held_out", "stereo"

TUNING_PHOTOS: tuple[str, ...] = datasets.HOMOGRAPHY_PHOTOS

#: Held-out photographs: none of them in the tuning set (``motorcycle_left`` is
#: the stereo pair's left image, there only as a stereo frame).  scikit-image's
#: ``cell`` is left out: a handful of keypoints for either method, no figure.
HELD_OUT_PHOTOS: tuple[str, ...] = (*datasets.HELD_OUT_PHOTOS, "motorcycle_left")

#: Tuning transforms, the paper's Figure 5 transform first.
TUNING_TRANSFORMS: dict[str, Transform] = {
    "fig5": datasets.FIG5,
    "gain0.6": Transform(gain=0.6),
    "gain1.5": Transform(gain=1.5),
    "gamma0.8": Transform(gamma=0.8),
    "gamma1.25": Transform(gamma=1.25),
    "rot15": Transform(rotation_deg=15.0),
    "rot30": Transform(rotation_deg=30.0),
    "x0.7": Transform(scale=0.7),
    "x1.4": Transform(scale=1.4),
    "noise4": Transform(noise_sigma=4.0, seed=101),
    "mix1": Transform(10.0, 1.2, gain=0.8, gamma=1.1, noise_sigma=2.0, seed=102),
    "mix2": Transform(-20.0, 0.8, gain=1.3, gamma=0.9, noise_sigma=3.0, seed=103),
    "mix3": Transform(15.0, 0.7, gain=0.6, gamma=1.25, noise_sigma=2.0, seed=104),
    "mix4": Transform(-25.0, 1.4, gain=1.5, gamma=0.8, noise_sigma=4.0, seed=105),
}

#: Held-out transforms: the same extremes as the tuning ones, other combinations.
HELD_OUT_TRANSFORMS: dict[str, Transform] = {
    "gain0.6": Transform(rotation_deg=3.0, gain=0.6),
    "gain1.5": Transform(scale=0.95, gain=1.5),
    "gamma0.8": Transform(rotation_deg=-4.0, gamma=0.8),
    "gamma1.25": Transform(scale=1.05, gamma=1.25),
    "rot-30": Transform(rotation_deg=-30.0),
    "rot22": Transform(rotation_deg=22.0, scale=0.9),
    "x0.7": Transform(rotation_deg=-8.0, scale=0.7),
    "x1.4": Transform(rotation_deg=12.0, scale=1.4),
    "noise6": Transform(rotation_deg=2.0, noise_sigma=6.0, seed=201),
    "mix1": Transform(25.0, 0.85, gain=1.4, gamma=0.8, noise_sigma=3.0, seed=202),
    "mix2": Transform(-12.0, 1.3, gain=0.65, gamma=1.2, noise_sigma=5.0, seed=203),
    "mix3": Transform(30.0, 1.4, gain=1.5, gamma=1.25, noise_sigma=2.0, seed=204),
    "mix4": Transform(-30.0, 0.7, gain=0.6, gamma=0.8, noise_sigma=4.0, seed=205),
}


def cycled(
    photos: Sequence[str], transforms: Sequence[Transform], n: int, size: tuple[int, int]
) -> list[PairSpec]:
    """``n`` pairs taking photographs and transforms in turn (both lists cycle)."""
    return [
        PairSpec(p, t, *size)
        for p, t in islice(zip(cycle(photos), cycle(transforms), strict=False), n)
    ]


def _pick(table: dict[str, Transform], *keys: str) -> list[Transform]:
    return [table[k] for k in keys]


def _tuning(full: bool) -> list[PairSpec]:
    t = TUNING_TRANSFORMS
    if not full:
        return [
            PairSpec("astronaut", t["fig5"], *SMALL),
            PairSpec("coffee", t["mix2"], *SMALL),
        ]
    # Every tuning photograph at Figure 5, then the other transforms three times each.
    out = [PairSpec(p, t["fig5"], *SMALL) for p in TUNING_PHOTOS]
    others = [v for k, v in t.items() if k != "fig5"]
    out += cycled(TUNING_PHOTOS[1:] + TUNING_PHOTOS[:1], others, 3 * len(others), SMALL)
    # At 2048x1088 the combinations cover what the single changes leave out.  (retina,
    # dark but for its vessels, shows a few dozen keypoints at this size: not used here.)
    large_photos = (
        "hubble_deep_field",
        "astronaut",
        "coffee",
        "camera",
        "rocket",
        "chelsea",
        "hubble_deep_field",
    )
    large = _pick(t, "fig5", "rot30", "mix3", "mix4", "gain0.6", "gamma1.25", "noise4")
    out += [PairSpec(p, tr, *LARGE) for p, tr in zip(large_photos, large, strict=True)]
    return out


def _held_out(full: bool) -> list[PairSpec]:
    t = HELD_OUT_TRANSFORMS
    if not full:
        return [
            PairSpec("coins", t["mix1"], *SMALL),
            PairSpec("motorcycle_left", t["x1.4"], *SMALL),
        ]
    out = cycled(HELD_OUT_PHOTOS, list(t.values()), 3 * len(t), SMALL)
    large_photos = (
        "motorcycle_left",
        "page",
        "immunohistochemistry",
        "moon",
        "coins",
        "gravel",
        "logo",
        "grass",
        "brick",
        "motorcycle_left",
    )
    large = _pick(
        t, "gain0.6", "gain1.5", "gamma0.8", "gamma1.25", "rot-30", "x0.7", "x1.4", "noise6",
        "mix1", "mix4",
    )  # fmt: skip
    out += [PairSpec(p, tr, *LARGE) for p, tr in zip(large_photos, large, strict=True)]
    return out


def homography_sets(full: bool = True) -> dict[str, list[PairSpec]]:
    """The tuning and held-out pairs (``full=False``: the quick handful)."""
    return {TUNING: _tuning(full), HELD_OUT: _held_out(full)}
