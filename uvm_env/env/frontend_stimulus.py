"""Stimulus of the front end's pyuvm tests: captures of real photographs as Ethernet
source operations (:class:`~siftqual.uvm_env.agents.frontend_items.EthOp`).

:class:`FrontendStimulus` holds the sensor's configuration, a seeded generator and
the camera state that runs through a test (the next block id, so that blocks never
collide by accident); :func:`cycles` is the watchdog's estimate of a list of
operations, from the model's own run of it.  The error classes are in
``frontend_errors``, the fuzz in ``frontend_fuzz``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from siftqual.camera.camera import GvspCamera
from siftqual.camera.capture import builtin_image
from siftqual.camera.faults import apply_faults
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.model.config import PipelineConfig
from siftqual.model.gvsp_rx import GvspReceiver
from siftqual.uvm_env.agents.frontend_items import EthOp, Ops

#: Colour photographs bundled with scikit-image (no download).
PHOTOS = ("astronaut", "coffee", "chelsea", "rocket", "motorcycle_left")
#: Payload sizes of the clean captures: many packets per frame, one, the last short.
CLEAN_PAYLOADS = (100, 1000, 1464, 4000, 8192)
_MOSAICS: dict[tuple[str, int, int], np.ndarray] = {}


def photo_mosaic(name: str, width: int, height: int) -> np.ndarray:
    """The RGGB mosaic of photograph ``name`` fitted to ``width`` x ``height`` (cached)."""
    key = (name, width, height)
    if key not in _MOSAICS:
        img = np.asarray(builtin_image(name))
        if img.ndim == 2:
            img = np.stack([img] * 3, axis=-1)
        _MOSAICS[key] = mosaic_rggb(fit_image(np.ascontiguousarray(img[..., :3]), width, height))
    return _MOSAICS[key]


def frames(packets: Iterable[bytes], mac_error: Sequence[int] = ()) -> Ops:
    """Frame operations for ``packets``; those at the indices ``mac_error`` flagged bad."""
    bad = set(mac_error)
    return [EthOp.frame(p, k in bad) for k, p in enumerate(packets)]


class FrontendStimulus:
    """Blocks of the camera for one test: photographs in turn, block ids from 1 up."""

    def __init__(self, cfg: PipelineConfig, seed: int) -> None:
        self.cfg = cfg
        self.rng = np.random.default_rng(seed)
        self.block_id = 1
        self.image = 0

    def mosaic(self) -> np.ndarray:
        """The next photograph's mosaic."""
        name = PHOTOS[self.image % len(PHOTOS)]
        self.image += 1
        return photo_mosaic(name, self.cfg.width, self.cfg.height)

    def noise(self) -> np.ndarray:
        """A random mosaic (every byte value likely)."""
        shape = (self.cfg.height, self.cfg.width)
        return self.rng.integers(0, 256, shape, dtype=np.uint8)

    def block(
        self,
        payload: int = 1000,
        mosaic: np.ndarray | None = None,
        faults: Sequence[str] = (),
        **camera: object,
    ) -> list[bytes]:
        """One block (leader, payload packets, trailer) of the next photograph (or
        ``mosaic``) with ``payload`` bytes per packet, ``faults`` applied (REQ-CAM-4)."""
        cam = GvspCamera(self.cfg, payload_size=payload, first_block_id=self.block_id, **camera)
        self.block_id = self.block_id % 0xFFFF + 1
        pkts = cam.block(self.mosaic() if mosaic is None else mosaic)
        return apply_faults(list(faults), pkts, self.rng) if faults else pkts

    def clean(self, payloads: Sequence[int] = CLEAN_PAYLOADS, per_payload: int = 1) -> Ops:
        """Clean captures: ``per_payload`` photographs at each payload size."""
        ops: Ops = []
        for p in payloads:
            for _ in range(per_payload):
                ops += frames(self.block(p))
        return ops


def model_frames(cfg: PipelineConfig, ops: Iterable[EthOp]) -> int:
    """Frames the model delivers for ``ops`` from a fresh receiver."""
    rx = GvspReceiver(cfg)
    n = 0
    for op in ops:
        if op.kind == "frame":
            n += len(rx.feed(op.data, op.mac_error))
        elif op.kind == "eos":
            n += len(rx.finish())
        else:
            rx = GvspReceiver(cfg)
    return n


def cycles(cfg: PipelineConfig, ops: Sequence[EthOp], gap_percent: int = 0) -> int:
    """Cycles ``ops`` should take at most, for the watchdog: a cycle per input byte (and
    per frame boundary, gap and delay), the reset holds, and W*H cycles of pixels plus
    the demosaic's tail of a few rows per frame the model delivers, all in sequence."""
    w, h = cfg.width, cfg.height
    n_in = 0
    for op in ops:
        if op.kind == "frame":
            n_in += len(op.data) + 1 + op.gap
        elif op.kind == "eos":
            n_in += op.delay + 1
        else:
            n_in += op.cut_at + op.cycles + 64
    if gap_percent:
        n_in = int(n_in * 100 / (100 - min(95, gap_percent)))
    return n_in + model_frames(cfg, ops) * (w * h + 8 * w)


def quiet_cycles(cfg: PipelineConfig, ops: Sequence[EthOp], gap_percent: int = 0) -> int:
    """The longest stretch ``ops`` may leave without a byte taken, for the progress
    window: the longest gap, end-of-stream delay or reset of the ops (a random idle run
    at ``gap_percent`` besides), then the receiver's wait between frames (REQ-RX-18:
    s_tready_o falls only there, until the ring can take a frame), which ends once
    the frames it holds are out, at most two frames of pixels and their tails."""
    w, h = cfg.width, cfg.height
    longest = 0
    for op in ops:
        if op.kind == "frame":
            longest = max(longest, op.gap)
        elif op.kind == "eos":
            longest = max(longest, op.delay)
        else:
            longest = max(longest, op.cut_at + op.cycles + 64)
    if gap_percent:
        longest += 64
    return longest + 2 * (w * h + 8 * w)
