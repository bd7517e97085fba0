"""Cycles per frame, latency and simulation cost of the RTL pyramid.

Each workload is grey frames of real photographs at the paper's sensor size
(demosaiced and converted as the front end does), sent into ``dog_pyramid``
in its plain Verilator C++ harness and compared layer by layer with the
model (``dog_run``).  A frame's cycles are the period of its layer streams:
from one frame's first value of a layer to the next frame's, the worst over
all 24 layers; with frames
back to back at one pixel per clock it is ``W*H``.  The latency is the
first input pixel to the first value of each octave's deepest layer.  The
matching core's simulation speed is measured in the same run, so the two
costs stand side by side on the same machine load.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from siftqual.bench.section import Section
from siftqual.camera.capture import builtin_image
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.dog.dv.dog_harness import Result, build
from siftqual.dut.dog.dv.dog_run import run_grey
from siftqual.ground.paths import REPO_ROOT
from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey

from . import match as rtl

CLOCK_HZ = 125e6
PHOTOS = ("astronaut", "coffee", "rocket")
#: (name, idle cycles at the input in percent)
WORKLOADS = (("back to back", 0), ("25 % idle", 25))


@dataclass
class PyramidFigure:
    """One workload's measurement."""

    workload: str
    width: int
    height: int
    frames: int
    input_cycles_per_frame: float  #: mean, first to next first input pixel
    cycles_per_frame: float  #: mean output frame period, worst layer
    ratio_to_pixels: float  #: cycles_per_frame / (W*H)
    latency: dict[str, int]  #: first input pixel to the first value of G[k][5]
    fps: float  #: frames/s at 125 MHz from cycles_per_frame
    bit_exact: bool
    sim_seconds: float
    sim_frames_per_second: float
    sim_cycles_per_second: float


def greys(width: int, height: int) -> list[np.ndarray]:
    """The bench photographs as the front end delivers them."""
    return [
        rgb_to_grey(demosaic_rggb(mosaic_rggb(fit_image(builtin_image(p), width, height))))
        for p in PHOTOS
    ]


def _frame_period(res: Result) -> float:
    """The mean period between a layer's frames, worst over the 24 layers."""
    worst = 0.0
    for frames in res.streams.values():
        starts = [f.first for f in frames]
        if len(starts) > 1:
            worst = max(worst, (starts[-1] - starts[0]) / (len(starts) - 1))
    return worst


def measure(width: int = 2048, height: int = 1088) -> list[PyramidFigure]:
    """Every workload at ``width`` x ``height``."""
    frames = greys(width, height)
    build(width, height)  # outside the timed runs
    out: list[PyramidFigure] = []
    for name, idle in WORKLOADS:
        work = REPO_ROOT / "build" / "bench" / f"pyramid-{width}x{height}-{idle}"
        t0 = time.perf_counter()
        o = run_grey(frames, Path(work), idle_percent=idle)
        secs = time.perf_counter() - t0
        ins = [a for a, _ in o.result.inputs]
        in_cpf = (ins[-1] - ins[0]) / (len(ins) - 1) if len(ins) > 1 else 0.0
        cpf = _frame_period(o.result)
        out.append(
            PyramidFigure(
                workload=name,
                width=width,
                height=height,
                frames=o.frames,
                input_cycles_per_frame=in_cpf,
                cycles_per_frame=cpf,
                ratio_to_pixels=cpf / (width * height),
                latency={f"G[{k}][5]": o.latency.get((k, 5), -1) for k in range(4)},
                fps=CLOCK_HZ / cpf if cpf else 0.0,
                bit_exact=o.difference is None,
                sim_seconds=secs,
                sim_frames_per_second=o.frames / secs if secs else 0.0,
                sim_cycles_per_second=o.total_cycles / secs if secs else 0.0,
            )
        )
    return out


def matcher_speed() -> float:
    """The matching core's simulated cycles per second at 490 features, measured now."""
    (fig,) = rtl.measure((490,), ways=rtl.DEFAULT_WAYS)
    return fig.sim_cycles_per_second


def format_table(figs: list[PyramidFigure], match_cps: float | None) -> str:
    """The figures as printed by ``make bench``."""
    lines = [
        f"{'workload':13s} {'size':>9s} {'in cyc/fr':>10s} {'cycles/frame':>12s} {'x W*H':>6s} "
        f"{'fps@125':>7s} {'latency G[k][5], k=0..3':>28s} {'bit-exact':>9s} {'sim fr/s':>8s} "
        f"{'sim kcyc/s':>10s}",
        "-" * 126,
    ]
    for f in figs:
        lat = " ".join(f"{v:>6d}" for v in f.latency.values())
        lines.append(
            f"{f.workload:13s} {f'{f.width}x{f.height}':>9s} {f.input_cycles_per_frame:>10.0f} "
            f"{f.cycles_per_frame:>12.0f} {f.ratio_to_pixels:>6.3f} {f.fps:>7.1f} {lat:>28s} "
            f"{'yes' if f.bit_exact else 'NO':>9s} {f.sim_frames_per_second:>8.3f} "
            f"{f.sim_cycles_per_second / 1e3:>10.0f}"
        )
    if match_cps and figs:
        p = figs[0].sim_cycles_per_second
        lines.append(
            f"simulation cost: pyramid {p / 1e3:.0f} kcycles/s, matching core (490 features) "
            f"{match_cps / 1e3:.0f} kcycles/s in the same run: the pyramid simulates "
            f"{match_cps / p:.1f}x slower per clock"
            if p
            else ""
        )
    return "\n".join(lines)


def to_dict(figs: list[PyramidFigure]) -> list[dict]:
    return [asdict(f) for f in figs]


#: Printed above the section's table (siftqual/bench/section.py).
TITLE = (
    "RTL pyramid (dog_pyramid: 4 octaves of 6 Gaussian and 5 DoG layers; Verilator C++"
    " harness, grey frames of photographs):"
)
#: The matching core's harness of the same run gives the simulation cost beside.
AFTER = ("match",)


def section(full: bool, earlier: Mapping[str, Section]) -> Section:
    """The pyramid's cycles per frame on photographs; its simulation cost per clock
    beside the matching core's, measured in the same run."""
    figs = measure() if full else measure(640, 480)
    m = earlier.get("match")
    match_cps = m.figures[0].sim_cycles_per_second if m and m.figures else matcher_speed()
    return Section(figs, format_table(figs, match_cps), to_dict(figs))
