"""Cycles per frame, packet rate held and simulation speed of the RTL front end.

Each workload is a capture of real photographs at the paper's sensor size
from the camera simulator, sent back to back at one byte per clock (line
rate with no inter-frame gap, harder than the wire's 20 bytes) into
``frontend_top`` in its plain Verilator C++ harness, then compared with the
model (``frontend_run``).  A frame's cycles run from the
receiver's first pixel to its last; ``s_tready`` low counts the cycles a
frame waited at the input (REQ-RX-18): none on a clean stream.  The lossy
workload drops one payload packet per image, whose fill is delivered at
one pixel per clock.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from siftqual.bench.section import Section
from siftqual.camera.camera import GvspCamera
from siftqual.camera.capture import builtin_image
from siftqual.camera.faults import apply_faults
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.frontend.dv.frontend_run import run_frames
from siftqual.ground.paths import REPO_ROOT
from siftqual.model.config import PipelineConfig

CLOCK_HZ = 125e6
PHOTOS = ("astronaut", "coffee")
#: (name, GVSP payload bytes per packet, fault applied to every image)
WORKLOADS = (("1500 MTU", 1464, None), ("jumbo", 8192, None), ("lossy", 1464, "packet_id_gap"))


@dataclass
class FrontendFigure:
    """One workload's measurement."""

    workload: str
    width: int
    height: int
    payload: int
    packets: int
    cycles_per_frame: float  #: mean, receiver first to last pixel
    ratio_to_pixels: float  #: cycles_per_frame / (W*H)
    input_bytes_per_cycle: float  #: bytes taken over the whole run's cycles
    tready_low_cycles: int
    fps: float  #: frames/s at 125 MHz from cycles_per_frame
    bit_exact: bool
    sim_seconds: float
    sim_frames_per_second: float


def capture(width: int, height: int, payload: int, fault: str | None) -> list[bytes]:
    """The Ethernet frames of the bench photographs at ``width`` x ``height``."""
    cam = GvspCamera(PipelineConfig(width=width, height=height), payload_size=payload)
    rng = np.random.default_rng(1)
    out: list[bytes] = []
    for p in PHOTOS:
        blk = cam.block(mosaic_rggb(fit_image(builtin_image(p), width, height)))
        out += apply_faults([fault], blk, rng) if fault else blk
    return out


def measure(width: int = 2048, height: int = 1088) -> list[FrontendFigure]:
    """Every workload at ``width`` x ``height``."""
    cfg = PipelineConfig(width=width, height=height)
    out: list[FrontendFigure] = []
    for name, payload, fault in WORKLOADS:
        packets = capture(width, height, payload, fault)
        work = REPO_ROOT / "build" / "bench" / f"frontend-{payload}-{fault or 'clean'}"
        t0 = time.perf_counter()
        o = run_frames(packets, cfg, Path(work))
        secs = time.perf_counter() - t0
        cpf = sum(o.cycles_per_frame) / max(1, len(o.cycles_per_frame))
        out.append(
            FrontendFigure(
                workload=name,
                width=width,
                height=height,
                payload=payload,
                packets=len(packets),
                cycles_per_frame=cpf,
                ratio_to_pixels=cpf / (width * height),
                input_bytes_per_cycle=sum(len(p) for p in packets) / max(1, o.total_cycles),
                tready_low_cycles=o.tready_low_cycles,
                fps=CLOCK_HZ / cpf if cpf else 0.0,
                bit_exact=o.difference is None,
                sim_seconds=secs,
                sim_frames_per_second=o.frames / secs if secs else 0.0,
            )
        )
    return out


def format_table(figs: list[FrontendFigure]) -> str:
    """The figures as printed by ``make bench``."""
    lines = [
        f"{'workload':9s} {'size':>9s} {'payload':>7s} {'packets':>7s} {'cycles/frame':>12s} "
        f"{'x W*H':>6s} {'in B/cyc':>8s} {'tready low':>10s} {'fps@125':>7s} "
        f"{'bit-exact':>9s} {'sim fr/s':>8s}",
        "-" * 104,
    ]
    for f in figs:
        lines.append(
            f"{f.workload:9s} {f'{f.width}x{f.height}':>9s} {f.payload:>7d} {f.packets:>7d} "
            f"{f.cycles_per_frame:>12.0f} {f.ratio_to_pixels:>6.3f} "
            f"{f.input_bytes_per_cycle:>8.3f} {f.tready_low_cycles:>10d} {f.fps:>7.1f} "
            f"{'yes' if f.bit_exact else 'NO':>9s} {f.sim_frames_per_second:>8.2f}"
        )
    return "\n".join(lines)


def to_dict(figs: list[FrontendFigure]) -> list[dict]:
    return [asdict(f) for f in figs]


#: Printed above the section's table (siftqual/bench/section.py).
TITLE = (
    "RTL front end (frontend_top: receiver, demosaic, grey; Verilator C++ harness,"
    " one byte per clock back to back):"
)
#: The matching core's harness of the same run gives the simulation cost beside.
AFTER = ("match",)


def section(full: bool, earlier: Mapping[str, Section]) -> Section:
    """The front end's cycles per frame on photographs over three link workloads."""
    figs = measure() if full else measure(640, 480)
    text = format_table(figs)
    m = earlier.get("match")
    if m and m.figures and figs:  # the simulation cost side by side
        text += (
            f"\nsimulation cost: front end {figs[0].sim_frames_per_second:.2f} frames/s "
            f"at {figs[0].width}x{figs[0].height}, matching core "
            f"{1 / m.figures[0].sim_seconds:.2f} runs/s of {m.figures[0].features} features "
            "(2 frames)"
        )
    return Section(figs, text, to_dict(figs))
