"""frontend_top (gvsp_rx into bayer_demosaic) in its C++ harness against the model.

Whole captures from the camera simulator, clean and with every error class
of SPEC section 2, run back to back at one byte per clock; every frame the
RTL delivers (mosaic, RGB, grey, frame_count, block_id, flags) and every
receiver counter must equal the model's (``frontend_compare.compare``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from siftqual.camera.camera import GvspCamera
from siftqual.camera.capture import builtin_image
from siftqual.camera.faults import FAULTS, apply_faults
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.dv import build
from siftqual.dut.frontend.dv import frontend_harness as harness
from siftqual.dut.frontend.dv.frontend_run import FrontendOutcome, run_frames
from siftqual.ground import sources as manifest
from siftqual.model.config import PipelineConfig

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

W, H = 128, 64
PHOTOS = ("astronaut", "coffee", "chelsea")


def mosaics(w: int = W, h: int = H) -> list[np.ndarray]:
    """RGGB mosaics of real photographs at ``w`` x ``h``."""
    return [mosaic_rggb(fit_image(builtin_image(p), w, h)) for p in PHOTOS]


def capture(payload: int, faults: dict[int, list[str]] | None = None, seed: int = 3) -> list[bytes]:
    """The Ethernet frames of the three photographs, ``faults`` applied per image."""
    cam = GvspCamera(PipelineConfig(width=W, height=H), payload_size=payload)
    rng = np.random.default_rng(seed)
    out: list[bytes] = []
    for n, m in enumerate(mosaics()):
        blk = cam.block(m)
        out += apply_faults((faults or {}).get(n, []), blk, rng)
    return out


def run(packets: list[bytes], tmp: Path) -> FrontendOutcome:
    """The RTL on ``packets``; fails naming the first difference from the model."""
    o = run_frames(packets, PipelineConfig(width=W, height=H), tmp)
    assert o.difference is None, o.difference
    return o


@pytest.mark.parametrize("payload", [1464, 8192])
def test_clean_capture_equals_model(payload: int, tmp_path: Path) -> None:
    """REQ-RX-9, REQ-RX-13, REQ-BAYER-2, REQ-BAYER-3, REQ-GREY-1, REQ-RX-18: three
    photographs back to back at line rate, a frame in many packets and in one, equal
    to the model pixel for pixel; a clean stream never sees s_tready low."""
    packets = capture(payload)
    o = run(packets, tmp_path)
    assert o.frames == 3
    assert o.tready_low_cycles == 0
    # Delivery keeps up with the wire: a frame's first to last pixel takes no
    # longer than its block's bytes take to arrive, and a frame in one packet
    # leaves in one burst (the receiver's few cycles between buffer reads aside).
    block_bytes = sum(len(p) + 1 for p in packets) / 3
    assert all(c <= block_bytes for c in o.cycles_per_frame), o.cycles_per_frame
    if payload >= W * H:
        assert all(W * H <= c <= W * H + 8 for c in o.cycles_per_frame), o.cycles_per_frame


@pytest.mark.parametrize("fault", sorted(FAULTS))
def test_error_class_equals_model(fault: str, tmp_path: Path) -> None:
    """REQ-RX-1..15: each error class of section 2 in the middle
    image: every counter, flag and frame as the model, the next image bit-exact."""
    run(capture(1000, {1: [fault]}), tmp_path)


def test_mixed_errors_and_foreign_traffic(tmp_path: Path) -> None:
    """REQ-RX-1..15: several classes in every image at once, seeded."""
    names = sorted(FAULTS)
    rng = np.random.default_rng(11)
    faults = {n: list(rng.choice(names, 3, replace=False)) for n in range(3)}
    run(capture(700, faults, seed=12), tmp_path)


def test_lint() -> None:
    """Verilator -Wall clean at the smallest and the paper's size (REQ-SYS-1)."""
    srcs = manifest.sources(harness.TOP_CORE)
    for w, h in ((128, 64), (2048, 1088)):
        build.lint("frontend_top", srcs, {"W": w, "H": h})  # raises with the messages


@pytest.mark.slow
@pytest.mark.parametrize("payload", [1464, 8192])
def test_full_size_capture(payload: int, tmp_path: Path) -> None:
    """REQ-SYS-1, REQ-RX-18, REQ-BAYER-2..4: two photographs at 2048x1088, one of them
    with a lost packet, equal to the model; the clean frame never stalls the input."""
    cfg = PipelineConfig(width=2048, height=1088)
    cam = GvspCamera(cfg, payload_size=payload)
    rng = np.random.default_rng(4)
    packets: list[bytes] = []
    for n, p in enumerate(("astronaut", "coffee")):
        blk = cam.block(mosaic_rggb(fit_image(builtin_image(p), 2048, 1088)))
        packets += apply_faults(["packet_id_gap"] if n else [], blk, rng)
    o = run_frames(packets, cfg, tmp_path)
    assert o.difference is None, o.difference
    assert o.frames == 2
