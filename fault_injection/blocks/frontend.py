"""The front end's campaign (``--block frontend``, or its part ``rx`` or ``bayer``; frontend_top).

Workload: what the front end (the GVSP receiver ``u_rx`` into the demosaic
``u_bayer``) sees in flight is the camera's Ethernet stream: the pan's frames
(fault_injection/workload.py), each mosaicked RGGB and sent by the camera
simulator as one GVSP block with ``payload`` bytes per packet, back to back at
one byte per clock, then the end-of-stream strobe (REQ-RX-17); the stimulus
is frontend_tb.cpp's format.  Harness: harness/fi_frontend_tb.cpp, no RTL
assertion and no checker (gvsp_rx_block's eight states fill its three bits),
so a crash is the child dying.  Its outputs are frames, judged frame by frame
(frontend_judge.py); the effects table holds each injection's frame-level
effect and the summary's ``frontend`` key counts them.
"""

from __future__ import annotations

import struct
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from siftqual.camera.camera import GvspCamera
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.frontend.dv import frontend_harness
from siftqual.fault_injection.blocks.frontend_judge import EFFECTS, FrontendRaw, classify, effect
from siftqual.fault_injection.classify import effect_lines, median_max, spread_line, tally
from siftqual.fault_injection.plugin import CampaignPlugin
from siftqual.fault_injection.simulator import ACCESS
from siftqual.fault_injection.sites import Site
from siftqual.fault_injection.workload import PanWorkload, package_files
from siftqual.ground.errors import SiftqualError
from siftqual.ground.outcomes import Outcome

#: The GVSP payload of the paper's camera (a standard 1500-byte MTU).
DEFAULT_PAYLOAD = 1464


@dataclass(frozen=True)
class FrontendWorkload(PanWorkload):
    """What a front-end campaign replays; part of its identity in the database.

    The default shape is small: the receiver's ring is two 16 KiB buffers
    whatever the size, so at 256x128 a frame is exactly one ring's worth and
    every buffer word is written every frame.
    """

    width: int = 256
    height: int = 128
    payload: int = DEFAULT_PAYLOAD


def mosaics(w: FrontendWorkload) -> list[np.ndarray]:
    """The workload's RGGB mosaics, one per frame."""
    return [mosaic_rggb(f) for f in w.rgb()]


def packets(w: FrontendWorkload) -> list[bytes]:
    """The camera's Ethernet frames of the workload, every block in order."""
    cam = GvspCamera(w.config(), payload_size=w.payload)
    return [p for m in mosaics(w) for p in cam.block(m)]


@dataclass
class FrontendGolden:
    """The fault-free run of a front-end workload (fi_frontend_tb.cpp's, SQFIFE01)."""

    cycles: int
    final_hash: int
    interval: int
    registers: list[int]  #: the REQ-RX counters at the end, RxCounters order
    #: (cycle, hash, hash without the traced RAMs, receiver beats, demosaic beats)
    checkpoints: np.ndarray
    accesses: np.ndarray  #: every RAM access (simulator.ACCESS)
    frames_b: int  #: frames the receiver delivered
    frames_f: int  #: frames the demosaic delivered

    @classmethod
    def read(cls, path: Path) -> FrontendGolden:
        data = path.read_bytes()
        if data[:8] != b"SQFIFE01":
            raise SiftqualError(f"{path}: not a front-end golden file")
        hdr = struct.unpack_from("<12Q", data, 8)
        cycles, fhash, interval, _, n_cnt, n_acc, n_cp, _, _, n_fb, n_ff, _ = hdr
        i = 8 + 96
        regs = list(struct.unpack_from(f"<{n_cnt}I", data, i))
        i += 4 * n_cnt
        acc = np.frombuffer(data, ACCESS, n_acc, i)
        i += 16 * n_acc
        cps = np.frombuffer(data, "<u8", 5 * n_cp, i).reshape(-1, 5)
        return cls(cycles, fhash, interval, regs, cps, acc, n_fb, n_ff)


@dataclass(frozen=True)
class EffectRow:
    """The frame-level effect of one injection, as stored (the effects table's columns)."""

    effect: str
    stage: str
    pixels: int
    frames: int
    mosaic_lost: int
    mosaic_extra: int
    mosaic_silent: int
    mosaic_flagged: int
    rgb_lost: int
    rgb_extra: int
    rgb_silent: int
    rgb_flagged: int
    px_mosaic: int
    px_rgb: int
    px_grey: int


class Plugin(CampaignPlugin):
    """The front end's campaign."""

    Workload = FrontendWorkload
    HARNESS_CORE = "siftqual:fi:frontend"
    EffectRow = EffectRow
    EFFECTS_TITLE = "frame-level effect"

    def stimulus(self, workload: FrontendWorkload) -> frontend_harness.Stimulus:
        """Every frame back to back, then end of stream (REQ-RX-17)."""
        cfg = workload.config()
        return frontend_harness.stimulus_for(packets(workload), cfg.rx_udp_port, cfg.rx_max_payload)

    def maker_files(self) -> list[Path]:
        own = [Path(frontend_harness.__file__).resolve(), *package_files("camera", "net")]
        return [*super().maker_files(), *own]

    def cflags(self, parameters: Mapping[str, int]) -> list[str]:
        return [f"-DSQ_W={parameters['W']}", f"-DSQ_H={parameters['H']}"]

    def check_stimulus(self) -> frontend_harness.Stimulus:
        return frontend_harness.Stimulus()

    def read_golden(self, path: Path) -> FrontendGolden:
        return FrontendGolden.read(path)

    def parse(self, line: str, work: Path) -> FrontendRaw:
        return FrontendRaw.parse(line)

    def judge(self, raw: FrontendRaw, site: Site, golden: Any) -> tuple[Outcome, EffectRow]:
        e = effect(raw)
        b, f = raw.mosaic, raw.rgb
        row = EffectRow(
            e.name,
            e.stage,
            e.pixels,
            e.frames,
            *(b.lost, b.extra, b.silent, b.flagged),
            *(f.lost, f.extra, f.silent, f.flagged),
            *(raw.px_mosaic, raw.px_rgb, raw.px_grey),
        )
        return classify(raw), row

    def summarise_effects(self, effects: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
        """The summary's ``frontend`` key (REQ-FI-6): ``effects``: effect ->
        injections; ``stages``: the stage a pixel or flag difference was first
        seen in -> injections; ``pixels``: for the ``pixels`` effect, the median
        and largest count of differing pixels; ``by_structure``: structure ->
        effect -> injections; ``outcome_of``: effect -> the outcome classes it
        mapped to."""
        t = tally(effects, EFFECTS)
        stages: dict[str, int] = {}
        for e in effects:
            if e["stage"]:
                stages[e["stage"]] = stages.get(e["stage"], 0) + 1
        return {
            "injections": len(effects),
            "effects": t["effects"],
            "stages": dict(sorted(stages.items())),
            "pixels": median_max(e["pixels"] for e in effects if e["effect"] == "pixels"),
            "by_structure": t["by_structure"],
            "outcome_of": t["outcome_of"],
        }

    def format_effects(self, summary: Mapping[str, Any]) -> str:
        lines = effect_lines(self.EFFECTS_TITLE, summary)
        if summary.get("stages"):
            stages = ", ".join(f"{s} {k}" for s, k in summary["stages"].items())
            lines.append(f"first stage differing: {stages}")
        lines += spread_line("pixels of a corrupted run", summary.get("pixels"))
        return "\n".join(lines)

    def markdown_effects(self, label: str, summary: Mapping[str, Any]) -> list[str]:
        lines = [f"## {label}: frame-level effects", ""]
        lines += ["| effect | injections | outcome |", "|---|---|---|"]
        for name, k in summary["effects"].items():
            if k:
                outcome = "/".join(summary["outcome_of"].get(name, ()))
                lines.append(f"| {name} | {k} | {outcome} |")
        if summary["stages"]:
            stages = ", ".join(f"{st} {k}" for st, k in summary["stages"].items())
            lines += ["", f"First stage differing: {stages}."]
        return [*lines, ""]
