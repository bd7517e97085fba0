"""`siftqual sim CAPTURE.pcap`: the RTL front end (receiver, demosaic, grey) on a capture.

The capture's Ethernet frames go into ``frontend_top`` back to back at one
byte per clock, then the end-of-stream strobe (REQ-RX-17), in the plain
Verilator C++ harness.  Every frame the RTL delivers is written in the
layout of ``siftqual model --dump-stages`` (``stages/frame_NNNNN/`` with
``bayer.npy``, ``rgb.png`` and ``grey.png``), with ``frames.jsonl`` and
``status.json`` (configuration, the REQ-RX counters, the frames, the RTL's
cycle figures).  The model's receiver and demosaic run on the same frames
and the first difference is named: a frame's metadata, its first differing
pixel of the mosaic, RGB or grey, or a counter (``frontend_compare``).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from siftqual.dut.dog.dv.dog_run import PyramidOutcome, dump_layers, run_grey
from siftqual.dut.frontend.dv import frontend_harness as harness
from siftqual.dut.frontend.dv.frontend_run import FrontendOutcome, run_frames
from siftqual.model.config import PipelineConfig
from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey
from siftqual.model.gvsp_rx import flag_names, receive

#: The first bytes of a pcap (either byte order, micro- or nanosecond) or pcapng file.
CAPTURE_MAGICS = (
    b"\xd4\xc3\xb2\xa1",
    b"\xa1\xb2\xc3\xd4",
    b"\x4d\x3c\xb2\xa1",
    b"\xa1\xb2\x3c\x4d",
    b"\x0a\x0d\x0d\x0a",
)


def is_capture(path: Path) -> bool:
    """Whether ``path`` starts like a pcap or pcapng file."""
    with open(path, "rb") as f:
        return f.read(4) in CAPTURE_MAGICS


#: The registers that shape the front end's output (REQ-SYS-3), written to status.json.
_CONFIG_KEYS = ("width", "height", "rx_udp_port", "rx_max_payload")


def _write_outputs(
    out: Path, cfg: PipelineConfig, rtl: harness.Result, pyramid: PyramidOutcome | None
) -> None:
    h, w = cfg.height, cfg.width
    rows = []
    for b, f in zip(rtl.bayer, rtl.rgb, strict=False):
        d = out / "stages" / f"frame_{b.frame_count:05d}"
        d.mkdir(parents=True, exist_ok=True)
        if b.pixels.size == w * h:
            np.save(d / "bayer.npy", b.pixels.reshape(h, w))
        if f.pixels.shape[0] == w * h:
            px = f.pixels.reshape(h, w, 4)
            cv2.imwrite(str(d / "rgb.png"), np.ascontiguousarray(px[..., 2::-1]))
            cv2.imwrite(str(d / "grey.png"), np.ascontiguousarray(px[..., 3]))
        rows.append(
            {
                "frame": b.frame_count,
                "block_id": b.block_id,
                "flags": b.flags,
                "flag_names": flag_names(b.flags),
            }
        )
    with open(out / "frames.jsonl", "w") as fj:
        fj.writelines(json.dumps(r) + "\n" for r in rows)
    status = {
        "config": {
            k: getattr(cfg, k) for k in ("width", "height", "rx_udp_port", "rx_max_payload")
        },
        "counters": rtl.counters,
        "frames": rows,
        "rtl": {
            "top": "frontend_top",
            "total_cycles": rtl.total_cycles,
            "cycles_per_frame": [b.eof_cycle - b.sof_cycle + 1 for b in rtl.bayer],
            "tready_low_cycles": rtl.tready_low_cycles,
            "timed_out": rtl.timed_out,
        },
    }
    if pyramid is not None:
        status["pyramid"] = {
            "top": "dog_pyramid",
            "frames": pyramid.frames,
            "total_cycles": pyramid.total_cycles,
            "cycles_per_frame": pyramid.cycles_per_frame,
            "latency": {f"G{k}{i}": v for (k, i), v in sorted(pyramid.latency.items())},
            "difference": pyramid.difference,
        }
    (out / "status.json").write_text(json.dumps(status, indent=2) + "\n")


@dataclass
class CaptureOutcome:
    """The front end's run and, with ``--dump-stages``, the pyramid's."""

    frontend: FrontendOutcome
    pyramid: PyramidOutcome | None

    @property
    def difference(self) -> str | None:
        """The first difference from the model: the front end's, else the pyramid's."""
        if self.frontend.difference:
            return self.frontend.difference
        return self.pyramid.difference if self.pyramid else None


def _pyramid(
    packets: list[bytes], out: Path, cfg: PipelineConfig, rtl: harness.Result
) -> PyramidOutcome | None:
    """The RTL front end's grey frames through the RTL pyramid, back to back."""
    n = cfg.width * cfg.height
    frames = [f for f in rtl.rgb if f.pixels.shape[0] == n]
    if not frames:
        return None
    greys = [np.ascontiguousarray(f.pixels[:, 3].reshape(cfg.height, cfg.width)) for f in frames]
    model_frames, _ = receive(packets, cfg)
    model = [rgb_to_grey(demosaic_rggb(f.bayer)) for f in model_frames if f.bayer.size == n]
    if len(model) != len(greys):
        model = greys  # the front end's comparison names this difference
    p = run_grey(greys, out / "work" / "pyramid", model_greys=model)
    for k, f in enumerate(frames):
        dump_layers(p.result, k, out / "stages" / f"frame_{f.frame_count:05d}")
    return p


def simulate_capture(
    packets: list[bytes], out: Path, cfg: PipelineConfig, dump_stages: bool = False
) -> CaptureOutcome:
    """Run the RTL front end on ``packets`` (and, with ``dump_stages``, the RTL pyramid
    on its grey frames); write OUTDIR; compare with the model."""
    o = run_frames(packets, cfg, out / "work")
    out.mkdir(parents=True, exist_ok=True)
    p = _pyramid(packets, out, cfg, o.result) if dump_stages else None
    _write_outputs(out, cfg, o.result, p)
    return CaptureOutcome(o, p)


#: What this block's ``siftqual sim`` takes (the block's sim plugin, block.yaml).
INPUT = "a GVSP capture (.pcap or .pcapng)"


def accepts(path: Path) -> bool:
    """The sim plugin's test: a capture."""
    return is_capture(path)


def run(args: argparse.Namespace) -> int:
    """``siftqual sim CAPTURE``: the RTL front end (receiver, demosaic, grey; the pyramid
    too with ``--dump-stages``) on a GVSP capture, compared with the model."""
    from siftqual.cli_args import capture_size, config, sim_verdict
    from siftqual.net.pcap import read_frames

    args.pcap = args.keypoints
    packets = [d for _, d in read_frames(args.pcap)]
    w, h = capture_size(args, packets)
    cfg = config(args, w, h)
    c = simulate_capture(packets, args.output, cfg, dump_stages=args.dump_stages)
    o = c.frontend
    mean = sum(o.cycles_per_frame) / len(o.cycles_per_frame) if o.cycles_per_frame else 0
    print(
        f"{args.output}: RTL frontend_top {w}x{h}: {o.frames} frame(s), "
        f"{mean:.0f} cycles/frame mean ({mean / (w * h):.3f} x W*H), {o.total_cycles} cycles, "
        f"tready low {o.tready_low_cycles} cycles"
    )
    if c.pyramid is not None:
        p = c.pyramid
        pm = sum(p.cycles_per_frame) / len(p.cycles_per_frame) if p.cycles_per_frame else 0
        print(
            f"{args.output}: RTL dog_pyramid {w}x{h}: {p.frames} frame(s), "
            f"{pm:.0f} cycles/frame mean ({pm / (w * h):.3f} x W*H), "
            f"latency {p.latency.get((0, 5), 0)} cycles to G[0][5]"
        )
    what = "frames, RGB, grey and receiver counters"
    if c.pyramid is not None:
        what += "; every Gaussian and DoG layer of every octave"
    return sim_verdict(c.difference, what)
