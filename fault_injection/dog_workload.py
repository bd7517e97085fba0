"""Pyramid campaign workloads: grey frames of a real photograph (REQ-FI-4, REQ-FI-9).

What the pyramid (``dog_pyramid``) sees in flight is the demosaic's grey
stream.  A workload is ``frames`` frames of the front end's pan over a
scikit-image photograph (frontend_workload.py: 6 px across and 2 down a
frame, each frame fitted to ``width`` x ``height``), each taken through the
model's RGGB mosaic, demosaic and grey (REQ-BAYER, REQ-GREY) so the pyramid
gets the grey image the front end would deliver, then driven back to back at
one pixel per clock (no idle cycle, no gap: the pyramid's hardest timing,
REQ-SYS-2).  The stimulus is the pyramid harness's format
(dut/dog/dv/harness/dog_tb.cpp, ``dog_harness.Stimulus``), cached under
build/fault_injection/workloads/ by a hash of its spec and of the code that
makes it.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from siftqual.dut.dog.dv import dog_harness
from siftqual.fault_injection.frontend_workload import FrontendWorkload, mosaics
from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT
from siftqual.model.config import PipelineConfig
from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey

#: The pyramid's default campaign shape: small enough that a run to the end
#: costs about 51,000 cycles, large enough that octave 1 (80x48) has room for
#: all three detection layers (REQ-KP-1's margins 12, 15, 18; octaves 2 and
#: 3, 40x24 and 20x12, have no candidate position).
DEFAULT_SIZE = (160, 96)


@dataclass(frozen=True)
class DogWorkload:
    """What a pyramid campaign replays; part of its identity in the database."""

    photo: str = "astronaut"
    frames: int = 3
    width: int = DEFAULT_SIZE[0]
    height: int = DEFAULT_SIZE[1]

    def key(self) -> str:
        return hashlib.sha1(repr(self).encode()).hexdigest()[:12]

    def config(self) -> PipelineConfig:
        """The model's configuration at this shape (validates REQ-SYS-1)."""
        return PipelineConfig(width=self.width, height=self.height)


def greys(spec: DogWorkload) -> list[np.ndarray]:
    """The workload's grey frames, (H, W) uint8, one per frame."""
    if spec.frames < 1:
        raise SiftqualError("a workload needs at least one frame")
    spec.config()
    fe = FrontendWorkload(
        photo=spec.photo, frames=spec.frames, width=spec.width, height=spec.height
    )
    return [rgb_to_grey(demosaic_rggb(m)) for m in mosaics(fe)]


def stimulus(spec: DogWorkload) -> dog_harness.Stimulus:
    """The harness stimulus: every frame back to back at one pixel per clock."""
    st = dog_harness.Stimulus(seed=1)
    for g in greys(spec):
        st.frame(g, 0)
    return st


def _maker_digest() -> str:
    """Digest of the code a stimulus file is made by (this file, the harness format,
    the photographs' pan, mosaic, demosaic and grey)."""
    files = [
        Path(__file__).resolve(),
        Path(dog_harness.__file__).resolve(),
        REPO_ROOT / "fault_injection" / "frontend_workload.py",
        REPO_ROOT / "fault_injection" / "workload.py",
        REPO_ROOT / "uvm_env" / "camera" / "mosaic.py",
        REPO_ROOT / "uvm_env" / "model" / "demosaic.py",
    ]
    h = hashlib.sha1()
    for f in files:
        h.update(f.read_bytes())
    return h.hexdigest()[:8]


def stimulus_file(spec: DogWorkload, root: Path | None = None) -> Path:
    """The workload's stimulus file, made once and cached."""
    root = root or REPO_ROOT / "build" / "fault_injection" / "workloads"
    name = f"dog-{spec.photo}-{spec.width}x{spec.height}-{spec.frames}f"
    path = root / f"{name}-{spec.key()}-{_maker_digest()}.bin"
    if not path.is_file():
        root.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")  # concurrent makers never share it
        stimulus(spec).write(tmp)
        tmp.replace(path)
    return path
