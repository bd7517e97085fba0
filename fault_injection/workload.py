"""What every block's campaign workload is made of: a camera panning over a photograph.

A campaign replays real images (REQ-FI-4): ``frames`` frames of a camera
panning over a scikit-image bundled photograph, 6 px across and 2 down a
frame, each frame ``width`` x ``height`` RGB.  A block's plugin turns them
into what its top sees in flight (the matching core the model's keypoint
stream, the front end the camera's GVSP packets, the pyramid the grey
frames) and into its harness's stimulus, which
``CampaignPlugin.stimulus_file`` makes once and caches under :data:`ROOT`,
named by the block, a hash of the workload and a digest of the code that
makes it (:func:`package_files` and the plugin's own), so a change of the
model or of a stimulus format never replays a stale file.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT
from siftqual.model.config import PipelineConfig

#: Photographs a campaign may fly over (scikit-image bundled data).
PHOTOS = ("astronaut", "coffee", "rocket", "chelsea", "hubble_deep_field")
#: The cached stimulus files.
ROOT = REPO_ROOT / "build" / "fault_injection" / "workloads"


@dataclass(frozen=True)
class PanWorkload:
    """A pan over a photograph: the fields every block's workload has (a block's adds
    its own after them, and may change their defaults); part of a campaign's identity."""

    photo: str = "astronaut"
    frames: int = 3
    width: int = 2048
    height: int = 1088

    def config(self) -> PipelineConfig:
        """The model's configuration at this shape (validates REQ-SYS-1)."""
        return PipelineConfig(width=self.width, height=self.height)

    def rgb(self) -> list[np.ndarray]:
        """The pan's RGB frames (:func:`pan`)."""
        return pan(self.photo, self.width, self.height, self.frames)


def _panorama(photo: str, width: int, height: int, frames: int) -> np.ndarray:
    """The photograph scaled to cover the pan: 6 px per frame across, 2 down, 4 of margin."""
    import cv2
    from skimage import data

    loader = getattr(data, photo, None)
    if photo not in PHOTOS or loader is None:
        raise SiftqualError(f"unknown workload photo {photo!r} (choose from {', '.join(PHOTOS)})")
    img = loader()
    if img.ndim == 2:
        img = np.stack([img] * 3, axis=-1)
    img = np.ascontiguousarray(img[..., :3])
    need_w, need_h = width + 6 * frames + 8, height + 2 * frames + 8
    s = max(need_w / img.shape[1], need_h / img.shape[0])
    size = (int(np.ceil(img.shape[1] * s)), int(np.ceil(img.shape[0] * s)))
    return cv2.resize(img, size, interpolation=cv2.INTER_CUBIC)


def pan(photo: str, width: int, height: int, frames: int) -> list[np.ndarray]:
    """The workload's RGB frames, (height, width, 3) uint8, one per frame of the pan."""
    if frames < 1:
        raise SiftqualError("a workload needs at least one frame")
    big = _panorama(photo, width, height, frames)
    out = []
    for k in range(frames):
        dx, dy = 6 * k, 2 * k
        out.append(np.ascontiguousarray(big[4 + dy : 4 + dy + height, 4 + dx : 4 + dx + width]))
    return out


def package_files(*packages: str) -> list[Path]:
    """The Python files of ``siftqual.<package>`` (model, camera, net), for a maker digest."""
    folders = [Path(importlib.import_module(f"siftqual.{p}").__file__).parent for p in packages]
    return [f for d in folders for f in sorted(d.glob("*.py"))]
