"""Images in, GVSP capture file out (dut/SPEC.md REQ-CAM-1..4).

``load_image`` reads a file or a scikit-image bundled picture
(``skimage:NAME``); ``images_to_pcap`` fits, mosaics and streams a list of
them into a classic pcap the receiver model and the RTL testbench replay.
"""

from __future__ import annotations

import io
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig
from siftqual.net.pcap import write_frames

from .camera import GvspCamera
from .fit import FitTransform, fit
from .mosaic import mosaic_rggb

BUILTIN_PREFIX = "skimage:"

#: scikit-image pictures that ship inside the wheel (no download), 2-D, integer.
_SKIMAGE_PLAIN = (
    "astronaut",
    "brick",
    "camera",
    "cat",
    "cell",
    "checkerboard",
    "chelsea",
    "clock",
    "coffee",
    "coins",
    "colorwheel",
    "grass",
    "gravel",
    "horse",
    "hubble_deep_field",
    "immunohistochemistry",
    "logo",
    "microaneurysms",
    "moon",
    "page",
    "retina",
    "rocket",
    "text",
)
#: The Middlebury stereo pair bundled as ``skimage.data.stereo_motorcycle()``.
_SKIMAGE_STEREO = {"motorcycle_left": 0, "motorcycle_right": 1}
BUILTIN_NAMES = tuple(sorted((*_SKIMAGE_PLAIN, *_SKIMAGE_STEREO)))


def builtin_image(name: str) -> np.ndarray:
    """A scikit-image bundled picture by name (``NAME`` of ``skimage:NAME``).

    ``motorcycle_left`` and ``motorcycle_right`` are the two views of
    ``skimage.data.stereo_motorcycle()``; see :func:`motorcycle_disparity`
    for its ground truth.
    """
    import skimage.data  # deferred: importing scikit-image costs about a second

    if name in _SKIMAGE_STEREO:
        return np.asarray(skimage.data.stereo_motorcycle()[_SKIMAGE_STEREO[name]])
    if name not in _SKIMAGE_PLAIN:
        raise SiftqualError(
            f"unknown built-in image {BUILTIN_PREFIX}{name}; known: {', '.join(BUILTIN_NAMES)}"
        )
    try:
        return np.asarray(getattr(skimage.data, name)())
    except Exception as exc:  # scikit-image raises several types for missing data
        raise SiftqualError(f"cannot load {BUILTIN_PREFIX}{name}: {exc}") from None


def motorcycle_disparity() -> np.ndarray:
    """Ground-truth disparity (pixels, float) of the left motorcycle view.

    A left pixel ``(x, y)`` is seen at ``(x - d, y)`` in the right view;
    non-finite where unknown.  Multiply by :attr:`FitTransform.scale_x` for
    sensor pixels.
    """
    import skimage.data

    return np.asarray(skimage.data.stereo_motorcycle()[2], dtype=np.float64)


def _decode_pil(data: bytes) -> np.ndarray | None:
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(io.BytesIO(data)) as im:
            im.load()
            if im.mode not in ("1", "L", "LA", "RGB", "RGBA", "I;16", "I;16B"):
                im = im.convert("RGBA" if "A" in im.getbands() else "RGB")
            return np.array(im)
    except (UnidentifiedImageError, OSError, ValueError):
        return None


def load_image(path: str | os.PathLike[str]) -> np.ndarray:
    """An image file (PNG, JPEG, TIFF, BMP, ...) or ``skimage:NAME`` as an array.

    Colour comes back in RGB(A) order; grey, alpha and 16-bit are kept for
    :func:`~siftqual.camera.fit.fit` to convert (REQ-CAM-1).  A
    missing or unreadable file raises :class:`SiftqualError`.
    """
    name = os.fspath(path)
    if name.startswith(BUILTIN_PREFIX):
        return builtin_image(name[len(BUILTIN_PREFIX) :])
    try:
        with open(name, "rb") as f:
            data = f.read()
    except FileNotFoundError:
        raise SiftqualError(f"{name}: no such image file") from None
    except IsADirectoryError:
        raise SiftqualError(f"{name}: is a directory, not an image") from None
    except OSError as exc:
        raise SiftqualError(f"{name}: cannot read: {exc.strerror or exc}") from None
    img = None
    if data:
        img = cv2.imdecode(np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_UNCHANGED)
    if img is not None:
        if img.ndim == 3 and img.shape[2] == 3:
            img = cv2.cvtColor(img, cv2.COLOR_BGR2RGB)
        elif img.ndim == 3 and img.shape[2] == 4:
            img = cv2.cvtColor(img, cv2.COLOR_BGRA2RGBA)
        return img
    img = _decode_pil(data) if data else None
    if img is None:
        raise SiftqualError(f"{name}: not a readable image file")
    return img


@dataclass(frozen=True)
class CaptureInfo:
    """What :func:`images_to_pcap` wrote."""

    transforms: list[FitTransform]  #: per image, image -> sensor coordinates
    packets: int  #: Ethernet frames in the file
    duration_s: float  #: timestamp of the last packet


def images_to_pcap(
    images: Sequence[np.ndarray],
    path: str | os.PathLike[str],
    cfg: PipelineConfig,
    payload_size: int = 1464,
    faults: Mapping[int, Sequence[str]] | None = None,
    seed: int = 0,
) -> CaptureInfo:
    """Fit, mosaic and stream ``images`` (one GVSP block each) into a pcap.

    ``faults`` maps an image index to REQ-CAM-4 fault names
    (:data:`~siftqual.camera.faults.FAULTS`); ``seed`` fixes the
    packets they pick.
    """
    for k in faults or {}:
        if not 0 <= k < len(images):
            raise SiftqualError(f"fault on image {k}, but there are {len(images)} images")
    mosaics: list[np.ndarray] = []
    transforms: list[FitTransform] = []
    for img in images:
        rgb, t = fit(img, cfg.width, cfg.height)
        mosaics.append(mosaic_rggb(rgb))
        transforms.append(t)
    cam = GvspCamera(cfg, payload_size)
    frames, times = cam.stream(mosaics, faults, seed)
    write_frames(path, frames, times)
    return CaptureInfo(transforms, len(frames), times[-1] if times else 0.0)
