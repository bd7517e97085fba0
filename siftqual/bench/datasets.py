"""Benchmark stimulus: real photographs with known geometry between two frames.

Two kinds of frame pair, both built from images bundled with scikit-image
(no network access):

* *Homography pairs*: one photograph seen twice, the second time through a
  :class:`~siftqual.bench.pairs.Transform` (rotation and scale about the
  sensor centre, gain, gamma, sensor noise); ``pairs.py`` builds them and
  ``sets.py`` lists the benchmark's sets.  The transform ``Hs`` between the
  frames is known exactly.  :func:`make_homography_pair` is the paper's
  Figure 5 transform (5 degrees, scale 0.75).
* *Stereo pair*: the Middlebury motorcycle pair with the disparity map of the
  left image, so the true position of a left pixel in the right image is known
  wherever the disparity is.

Frame 0 is always the earlier frame (the matcher's previous bank) and frame 1
the later one, whose keypoints are the query side of every match.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from skimage import data

# The camera simulator's own fitting and mosaic (REQ-CAM-1, REQ-CAM-2), re-exported.
from siftqual.camera.fit import fit_image as fit  # noqa: F401  (re-export)
from siftqual.camera.fit import to_rgb8
from siftqual.camera.mosaic import mosaic_rggb as mosaic_rggb

from .pairs import FramePair, PairSpec, Transform, make_pair

#: Default sensor of the quality benchmark (the paper's figures are VGA-like).
SENSOR_W, SENSOR_H = 640, 480

#: Photographs used for the homography pairs, in report order.
HOMOGRAPHY_PHOTOS: tuple[str, ...] = (
    "astronaut",
    "coffee",
    "rocket",
    "chelsea",
    "hubble_deep_field",
    "retina",
    "camera",
)

#: Photographs never looked at while the model's constants and reset values
#: were chosen (the tuning used HOMOGRAPHY_PHOTOS): the honest figure.
#: (``cat`` is left out: scikit-image's cat is chelsea, a tuning photograph.)
HELD_OUT_PHOTOS: tuple[str, ...] = (
    "coins",
    "moon",
    "immunohistochemistry",
    "brick",
    "gravel",
    "grass",
    "text",
    "page",
    "logo",
)

#: The subset used by the quick benchmark (``full=False``).
QUICK_PHOTOS: tuple[str, ...] = HOMOGRAPHY_PHOTOS[:3]

#: Similarity between the frames of a homography pair (paper, Figure 5).
ROTATION_DEG, SCALE = 5.0, 0.75
FIG5 = Transform(rotation_deg=ROTATION_DEG, scale=SCALE)

#: Stereo frames are centre-cropped to this size (multiples of 16, REQ-SYS-1).
STEREO_W, STEREO_H = 736, 496

#: Names of the stereo pair's two images, loadable as photographs.
STEREO_IMAGES = ("motorcycle_left", "motorcycle_right")


def load_photo(name: str) -> np.ndarray:
    """A scikit-image bundled photograph by name, as (h, w, 3) uint8 RGB.

    ``motorcycle_left`` and ``motorcycle_right`` are the stereo pair's images.
    """
    if name in STEREO_IMAGES:
        return to_rgb8(data.stereo_motorcycle()[STEREO_IMAGES.index(name)])
    loader = getattr(data, name, None)
    if loader is None or not callable(loader):
        raise ValueError(f"scikit-image has no bundled image {name!r}")
    return to_rgb8(loader())


def similarity(width: int, height: int) -> np.ndarray:
    """``Hs`` of the Figure 5 pairs: 2x3, 5 degrees, 0.75, about the sensor centre."""
    return FIG5.similarity(width, height)


def make_spec_pair(spec: PairSpec) -> FramePair:
    """The frame pair a set lists: its photograph under its transform."""
    return make_pair(load_photo(spec.photo), spec.width, spec.height, spec.transform, spec.name)


#: The Figure 5 pairs keep their historical name.
HomographyPair = FramePair


def make_homography_pair(
    name: str, width: int = SENSOR_W, height: int = SENSOR_H
) -> HomographyPair:
    """The Figure 5 pair of one photograph (5 degrees, scale 0.75)."""
    return make_spec_pair(PairSpec(name, FIG5, width, height))


@dataclass
class StereoPair:
    """Rectified stereo pair with the disparity of the left image."""

    name: str
    left: np.ndarray  #: (H, W, 3) uint8, frame 0
    right: np.ndarray  #: (H, W, 3) uint8, frame 1
    disparity: np.ndarray  #: (H, W) float32, left x - right x; inf where unknown


def make_stereo_pair(width: int = STEREO_W, height: int = STEREO_H) -> StereoPair:
    """``skimage.data.stereo_motorcycle`` centre-cropped to ``width x height``.

    Both images and the disparity are cropped at the same offset, so the
    disparity (a difference of columns) is unchanged by the crop.
    """
    left, right, disp = data.stereo_motorcycle()
    h, w = disp.shape
    if w < width or h < height:
        raise ValueError(f"stereo pair is {w}x{h}, smaller than the crop {width}x{height}")
    x0, y0 = (w - width) // 2, (h - height) // 2
    win = (slice(y0, y0 + height), slice(x0, x0 + width))
    return StereoPair(
        "stereo_motorcycle",
        to_rgb8(left[win]),
        to_rgb8(right[win]),
        np.ascontiguousarray(disp[win], dtype=np.float32),
    )
