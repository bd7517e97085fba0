"""Front-end campaign workloads: a GVSP capture of real-image frames (REQ-FI-4).

What the front end (``frontend_top``: gvsp_rx into bayer_demosaic) sees in
flight is the camera's Ethernet stream.  A workload is ``frames`` frames of
a camera panning over a scikit-image photograph (the pan of the matching
core's workload, fault_injection/workload.py: 6 px across and 2 down a
frame), each frame fitted to ``width`` x ``height``, mosaicked RGGB and sent
by the camera simulator as one GVSP block (leader, payload packets of
``payload`` bytes, trailer), back to back at one byte per clock, then the
end-of-stream strobe.  The stimulus is the front-end harness's format
(dut/frontend/dv/harness/frontend_tb.cpp, ``frontend_harness.Stimulus``),
cached under build/fault_injection/workloads/ by a hash of its spec and of
the code that makes it.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from siftqual.camera.camera import GvspCamera
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.frontend.dv import frontend_harness
from siftqual.fault_injection.workload import PHOTOS, _panorama
from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT
from siftqual.model.config import PipelineConfig

#: The front end's default campaign shape: small frames (the ring of the
#: receiver is two 16 KiB buffers whatever the size, so at 256x128 a frame is
#: exactly one ring's worth and every buffer word is written every frame).
DEFAULT_SIZE = (256, 128)
#: The GVSP payload of the paper's camera (a standard 1500-byte MTU).
DEFAULT_PAYLOAD = 1464


@dataclass(frozen=True)
class FrontendWorkload:
    """What a front-end campaign replays; part of its identity in the database."""

    photo: str = "astronaut"
    frames: int = 3
    width: int = DEFAULT_SIZE[0]
    height: int = DEFAULT_SIZE[1]
    payload: int = DEFAULT_PAYLOAD

    def key(self) -> str:
        return hashlib.sha1(repr(self).encode()).hexdigest()[:12]

    def config(self) -> PipelineConfig:
        return PipelineConfig(width=self.width, height=self.height)


def mosaics(spec: FrontendWorkload) -> list[np.ndarray]:
    """The workload's RGGB mosaics, one per frame."""
    if spec.frames < 1:
        raise SiftqualError("a workload needs at least one frame")
    if spec.photo not in PHOTOS:
        raise SiftqualError(
            f"unknown workload photo {spec.photo!r} (choose from {', '.join(PHOTOS)})"
        )
    big = _panorama(spec.photo, spec.width, spec.height, spec.frames)
    out = []
    for k in range(spec.frames):
        dx, dy = 6 * k, 2 * k
        f = big[4 + dy : 4 + dy + spec.height, 4 + dx : 4 + dx + spec.width]
        out.append(mosaic_rggb(np.ascontiguousarray(f)))
    return out


def packets(spec: FrontendWorkload) -> list[bytes]:
    """The camera's Ethernet frames of the workload, every block in order."""
    cfg = spec.config()
    cam = GvspCamera(cfg, payload_size=spec.payload)
    return [p for m in mosaics(spec) for p in cam.block(m)]


def stimulus(spec: FrontendWorkload) -> frontend_harness.Stimulus:
    """The harness stimulus: every frame back to back, then end of stream (REQ-RX-17)."""
    cfg = spec.config()
    return frontend_harness.stimulus_for(packets(spec), cfg.rx_udp_port, cfg.rx_max_payload)


def _maker_digest() -> str:
    """Digest of the code a stimulus file is made by (camera, packets, this file)."""
    here = Path(__file__).resolve()
    files = [here, Path(frontend_harness.__file__).resolve()]
    for pkg in ("camera", "net"):
        files += sorted((REPO_ROOT / "uvm_env" / pkg).glob("*.py"))
    h = hashlib.sha1()
    for f in files:
        h.update(f.read_bytes())
    return h.hexdigest()[:8]


def stimulus_file(spec: FrontendWorkload, root: Path | None = None) -> Path:
    """The workload's stimulus file, made once and cached."""
    root = root or REPO_ROOT / "build" / "fault_injection" / "workloads"
    name = f"frontend-{spec.photo}-{spec.width}x{spec.height}-{spec.frames}f-{spec.payload}"
    path = root / f"{name}-{spec.key()}-{_maker_digest()}.bin"
    if not path.is_file():
        root.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")  # concurrent makers never share it
        stimulus(spec).write(tmp)
        tmp.replace(path)
    return path
