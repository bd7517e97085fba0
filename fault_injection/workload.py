"""Campaign workloads: keypoint streams of real photographs through the model.

A workload is what the matching core sees in flight: the reference model's
keypoint stream (REQ-KPS-1) of a camera panning over a scikit-image bundled
photograph, ``frames`` frames, every detection a KP beat, the core storing
up to ``feature_limit`` (490, the paper's figure) of each.  The register
writes that program the configuration come first, so a fault in a
configuration register lands on a value the workload set.  Workloads are
cached as harness stimulus files under build/fault_injection/workloads/.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.match.dv import match_harness as harness
from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Beat
from siftqual.model.pipeline import FramePipeline
from siftqual.model.types import RxFrame

#: Photographs a campaign may fly over (scikit-image bundled data).
PHOTOS = ("astronaut", "coffee", "rocket", "chelsea", "hubble_deep_field")


@dataclass(frozen=True)
class WorkloadSpec:
    """What a campaign replays; part of its identity in the database."""

    photo: str = "astronaut"
    frames: int = 3
    width: int = 2048
    height: int = 1088
    feature_limit: int = 490
    stall_percent: int = 0  #: output backpressure, % of cycles with tready low

    def key(self) -> str:
        return hashlib.sha1(repr(self).encode()).hexdigest()[:12]

    def config(self) -> PipelineConfig:
        return PipelineConfig(
            width=self.width, height=self.height, feature_limit=self.feature_limit
        )


def _panorama(photo: str, width: int, height: int, frames: int) -> np.ndarray:
    from skimage import data

    loader = getattr(data, photo, None)
    if photo not in PHOTOS or loader is None:
        raise SiftqualError(f"unknown workload photo {photo!r} (choose from {', '.join(PHOTOS)})")
    img = loader()
    if img.ndim == 2:
        img = np.stack([img] * 3, axis=-1)
    img = np.ascontiguousarray(img[..., :3])
    # Enough room for the pan: 6 px per frame across, 2 down.
    need_w, need_h = width + 6 * frames + 8, height + 2 * frames + 8
    s = max(need_w / img.shape[1], need_h / img.shape[0])
    size = (int(np.ceil(img.shape[1] * s)), int(np.ceil(img.shape[0] * s)))
    return cv2.resize(img, size, interpolation=cv2.INTER_CUBIC)


def beats(spec: WorkloadSpec) -> list[Beat]:
    """The model's keypoint stream of the workload."""
    if spec.frames < 1:
        raise SiftqualError("a workload needs at least one frame")
    cfg = spec.config()
    big = _panorama(spec.photo, spec.width, spec.height, spec.frames)
    pipe = FramePipeline(cfg)
    out: list[Beat] = []
    for k in range(spec.frames):
        dx, dy = 6 * k, 2 * k
        f = np.ascontiguousarray(big[4 + dy : 4 + dy + spec.height, 4 + dx : 4 + dx + spec.width])
        res = pipe.process(RxFrame(k, k + 1, 0, mosaic_rggb(f)))
        out.extend(res.beats())
    return out


def stimulus(spec: WorkloadSpec) -> harness.Stimulus:
    """The harness stimulus of the workload (configuration writes, then the stream)."""
    return harness.stimulus_for(beats(spec), spec.config(), stall_percent=spec.stall_percent)


def _maker_digest() -> str:
    """Digest of the code a stimulus file is made by: the model, the camera, the writer.

    Part of the cached file's name, so a change of the model's keypoints or of
    the stimulus format never replays a stale file.
    """
    here = Path(__file__).resolve()
    files = [here, Path(harness.__file__).resolve()]
    for pkg in ("model", "camera"):
        files += sorted((REPO_ROOT / "uvm_env" / pkg).glob("*.py"))
    h = hashlib.sha1()
    for f in files:
        h.update(f.read_bytes())
    return h.hexdigest()[:8]


def stimulus_file(spec: WorkloadSpec, root: Path | None = None) -> Path:
    """The workload's stimulus file, made once and cached."""
    root = root or REPO_ROOT / "build" / "fault_injection" / "workloads"
    name = f"{spec.photo}-{spec.width}x{spec.height}-{spec.frames}f-{spec.key()}"
    path = root / f"{name}-{_maker_digest()}.bin"
    if not path.is_file():
        root.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")  # concurrent makers never share it
        stimulus(spec).write(tmp)
        tmp.replace(path)
    return path
