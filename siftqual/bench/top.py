"""The whole pipeline's cycles per frame, real-time margin and simulation speed.

Each workload is a capture of real photographs from the camera simulator
into ``siftqual_top`` (its block build: 12, 8, 4, 2 engines) in its plain
Verilator C++ harness, compared with the model (``top_compare``):

* ``line rate``: the frames back to back at one byte per clock (the input
  link full, harder than a camera), the output never stalled.  The frame
  period is the mean interval between the front end's successive first
  pixels, against ``W*H`` (the input's headers cost a little over 1 %);
  the latency runs from a frame's first RGB pixel out of the front end to
  the last byte of its FRAME_END packet.
* ``24 fps``: the frames as a 24 frames/s camera sends them (each frame's
  first packet 125e6 / 24 clocks after the previous one's), the output
  stalled on half of the cycles (seeded), REQ-TOP-5's envelope: every
  frame and keypoint arrives (``kp_lost`` 0, bit-exact), and the margin is
  the fraction of the frame period left after a frame's last packet.

Beside them: simulated frames per second of wall time in the harness and
the model's time per frame (``top_compare.predict``), measured in the same
run.  The pipeline-level environment's speed joins when it exists.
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
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.top.dv import top_compare as compare
from siftqual.dut.top.dv import top_harness as harness
from siftqual.ground import regmap
from siftqual.ground.paths import REPO_ROOT
from siftqual.model.config import PipelineConfig

CLOCK_HZ = 125e6
CAMERA_FPS = 24
PHOTOS = ("astronaut", "coffee", "chelsea")
#: The paper's chain at 2048x1088 (its section 5: 33 ms a frame).
PAPER_MS = 33.0


@dataclass
class TopFigure:
    """One workload's measurement."""

    workload: str
    width: int
    height: int
    frames: int
    keypoints: int
    packets: int
    period_cycles: float  #: mean interval between the frames' first pixels
    ratio_to_pixels: float  #: period_cycles / (W*H)
    frame_ms: float  #: period at 125 MHz
    latency_cycles: float  #: mean, the front end's first pixel to the FRAME_END's last byte
    margin: float  #: 24 fps: the least fraction of a period left after a frame's packets
    kp_lost: int
    bit_exact: bool
    sim_seconds: float
    sim_frames_per_second: float
    model_seconds_per_frame: float


def capture(width: int, height: int, payload: int = 8192) -> list[list[bytes]]:
    """Each bench photograph's Ethernet frames at ``width`` x ``height``."""
    cam = GvspCamera(PipelineConfig(width=width, height=height), payload_size=payload)
    return [cam.block(mosaic_rggb(fit_image(builtin_image(p), width, height))) for p in PHOTOS]


def _stimulus(blocks: list[list[bytes]], cfg: PipelineConfig, paced: bool) -> harness.Stimulus:
    """The frames back to back, or one every 1/24 s, after the register writes."""
    st = harness.Stimulus(seed=7, stall_percent=50 if paced else 0)
    for addr, value in regmap.pipeline_config_writes(cfg):
        st.write_reg(addr, value)
    period = int(CLOCK_HZ / CAMERA_FPS)
    for blk in blocks:
        sent = 0
        for eth in blk:
            st.frame(eth)
            sent += len(eth)
        if paced and period > sent:  # the camera idles until its next frame
            st.idle(period - sent)
    st.eos()
    return st


def measure(width: int, height: int) -> list[TopFigure]:
    """Both workloads at ``width`` x ``height``."""
    cfg = PipelineConfig(width=width, height=height)
    params = harness.build_parameters({"W": width, "H": height})
    exe = harness.build(params)
    blocks = capture(width, height)
    packets = [p for b in blocks for p in b]
    t0 = time.perf_counter()
    exp = compare.predict(packets, cfg, params)
    model_s = (time.perf_counter() - t0) / len(blocks)
    out = []
    for name, paced in (("line rate", False), (f"{CAMERA_FPS} fps", True)):
        st = _stimulus(blocks, cfg, paced)
        budget = 8 * sum(len(p) for p in packets) + (len(blocks) + 2) * int(CLOCK_HZ / CAMERA_FPS)
        work = REPO_ROOT / "build" / "bench" / f"top-{width}x{height}-{'paced' if paced else 'lr'}"
        t0 = time.perf_counter()
        res = harness.run(exe, st, Path(work), budget)
        secs = time.perf_counter() - t0
        out.append(_figure(name, cfg, exp, res, secs, model_s, paced))
    return out


def _figure(
    name: str,
    cfg: PipelineConfig,
    exp: compare.Expected,
    res: harness.Result,
    secs: float,
    model_s: float,
    paced: bool,
) -> TopFigure:
    w, h = cfg.width, cfg.height
    sofs = [f.sof_cycle for f in res.frames]
    period = float(np.mean(np.diff(sofs))) if len(sofs) > 1 else float("nan")
    ends = _frame_end_cycles(res)
    lat = [e - s for s, e in zip(sofs, ends, strict=False)]
    budget = CLOCK_HZ / CAMERA_FPS
    margin = min((1 - lt / budget for lt in lat), default=float("nan")) if paced else float("nan")
    got = compare.rtl_registers(res.registers)
    return TopFigure(
        workload=name,
        width=w,
        height=h,
        frames=len(res.frames),
        keypoints=sum(1 for b in res.beats if b.kind == harness.KP),
        packets=len(res.packets),
        period_cycles=period,
        ratio_to_pixels=period / (w * h),
        frame_ms=1e3 * period / CLOCK_HZ,
        latency_cycles=float(np.mean(lat)) if lat else float("nan"),
        margin=margin,
        kp_lost=sum(got[f"kp_lost_o{k}"] for k in range(4)),
        bit_exact=compare.compare(exp, res) is None,
        sim_seconds=secs,
        sim_frames_per_second=len(res.frames) / secs if secs else 0.0,
        model_seconds_per_frame=model_s,
    )


def _frame_end_cycles(res: harness.Result) -> list[int]:
    """The cycle of each frame's FRAME_END packet (its last byte), in frame order."""
    from siftqual.model.tx import parse_output

    ends, k = [], 0
    for fr in parse_output(res.packets):
        k += fr.packets
        ends.append(res.packet_cycles[k - 1])
    return ends


def format_table(figs: list[TopFigure]) -> str:
    """The figures as printed by ``make bench``."""
    lines = [
        f"{'workload':9s} {'size':>9s} {'frames':>6s} {'kps':>5s} {'packets':>7s} "
        f"{'cycles/frame':>12s} {'x W*H':>6s} {'ms@125':>6s} {'latency':>9s} {'margin':>6s} "
        f"{'lost':>4s} {'bit-exact':>9s} {'sim fr/s':>8s} {'model s/fr':>10s}",
        "-" * 118,
    ]
    for f in figs:
        margin = "-" if f.margin != f.margin else f"{f.margin:.2f}"
        lines.append(
            f"{f.workload:9s} {f'{f.width}x{f.height}':>9s} {f.frames:>6d} {f.keypoints:>5d} "
            f"{f.packets:>7d} {f.period_cycles:>12.0f} {f.ratio_to_pixels:>6.3f} "
            f"{f.frame_ms:>6.2f} {f.latency_cycles:>9.0f} {margin:>6s} {f.kp_lost:>4d} "
            f"{'yes' if f.bit_exact else 'NO':>9s} {f.sim_frames_per_second:>8.3f} "
            f"{f.model_seconds_per_frame:>10.2f}"
        )
    if figs:
        f = figs[0]
        lines.append(
            f"frame period {f.frame_ms:.2f} ms at 125 MHz against the paper's {PAPER_MS:.0f} ms "
            f"chain; simulation {f.sim_frames_per_second:.3f} frames/s in the C++ harness, "
            f"the model {f.model_seconds_per_frame:.2f} s a frame (the pipeline-level "
            "environment's speed: not measured yet)"
        )
    return "\n".join(lines)


#: Printed above the section's table (siftqual/bench/section.py).
TITLE = (
    "RTL whole pipeline (siftqual_top: receiver to transmitter; Verilator C++ harness,"
    " photographs at one byte per clock):"
)
AFTER: tuple[str, ...] = ()


def section(full: bool, earlier: Mapping[str, Section]) -> Section:
    """The whole pipeline's period, latency, real-time margin and simulation speed."""
    figs = measure(2048, 1088) if full else measure(640, 480)
    return Section(figs, format_table(figs), [asdict(f) for f in figs])
