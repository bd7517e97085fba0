"""`siftqual sim CAPTURE.pcap -o OUTDIR`: the whole RTL pipeline on a capture.

The capture's Ethernet frames go at one byte per clock, each no earlier
than its capture time at 125 MHz (``--line-rate``: back to back), into
``siftqual_top`` (built with the top's block parameters at the capture's
sensor size), after the configuration registers are written through its
one register port, in the plain Verilator C++ harness
(``dut/top/dv/harness``).  OUTDIR gets what ``siftqual model`` writes, from
the RTL: ``tx.pcap`` (the output packets), ``matches.jsonl`` (decoded from
them), ``keypoints.jsonl`` (the keypoint stream between the keypoint core
and the matching core, one line per record with its decoded fields),
``frames.jsonl`` (each frame's metadata and the counts of its FRAME_END
packet) and ``status.json`` (the configuration, every status register
under the model's names, the RTL's cycle figures).  With ``--dump-stages``
each frame's RGB and grey are written too, and every Gaussian and DoG
layer of the RTL pyramid run on the RTL's grey frames in its own harness
(``stages/frame_NNNNN/``, the model's layout: the top's pyramid has no
observation port of 26 layer streams).

The model runs on the same frames (``dut/top/dv/top_compare.py``) and the
first difference is named, in pipeline order: a front-end frame (with
``--dump-stages`` its first differing RGB or grey pixel, then the first
differing pyramid layer), a keypoint-stream beat and its field, an output
packet, its byte and field, a register.  Exit 1 then, 0 when everything is
equal.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import cv2
import numpy as np

from siftqual.dut.top.dv import top_compare as compare
from siftqual.dut.top.dv import top_harness as harness
from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig
from siftqual.model.gvsp_rx import flag_names
from siftqual.model.record import unpack
from siftqual.model.tx import parse_output
from siftqual.net.pcap import write_frames
from siftqual.sim import match_rows
from siftqual.sim_frontend import is_capture

#: What this block's ``siftqual sim`` takes (the block's sim plugin, block.yaml).
INPUT = "a GVSP capture (.pcap or .pcapng)"
#: Of the plugins that take a capture, the whole pipeline's runs by default.
PRECEDENCE = 1
#: Clock cycles a run may take per input byte and per pixel before the watchdog
#: stops it (a pipeline runs at about one of each; this is a hang).
_CYCLES_PER_BYTE = 8


def accepts(path: Path) -> bool:
    """The sim plugin's test: a capture."""
    return is_capture(path)


def keypoint_rows(beats: list[harness.Beat]) -> list[dict]:
    """keypoints.jsonl rows of the RTL's keypoint stream: each KP beat's record decoded."""
    rows: list[dict] = []
    frame = block_id = -1
    index = 0
    kps = [b for b in beats if b.kind == harness.KP]
    dec = unpack(np.frombuffer(b"".join(b.data for b in kps), np.uint8).reshape(-1, 225))
    k = 0
    for b in beats:
        if b.kind == harness.SOF:
            f = compare.beat_fields(b.kind, b.data, b.score)
            frame, block_id, index = int(f["frame_count"]), int(f["block_id"]), 0
        elif b.kind == harness.KP:
            rows.append(
                {
                    "frame": frame,
                    "block_id": block_id,
                    "index": index,
                    "octave": int(dec.octave[k]),
                    "x": int(dec.x[k]),
                    "y": int(dec.y[k]),
                    "orientation": int(dec.orient[k]) << 3,
                    "polarity": int(dec.polarity[k]),
                    "second": int(dec.second[k]),
                    "score": b.score,
                    "cycle": b.cycle,
                    "descriptor": dec.desc[k].tolist(),
                    "record": b.data.hex(),
                }
            )
            index += 1
            k += 1
    return rows


def frame_rows(res: harness.Result) -> list[dict]:
    """frames.jsonl rows: each front-end frame with its FRAME_END packet's counts."""
    ends = {f.frame_count: f for f in parse_output(res.packets)}
    rows = []
    for f in res.frames:
        row: dict = {
            "frame": f.frame_count,
            "block_id": f.block_id,
            "flags": f.flags,
            "flag_names": flag_names(f.flags),
            "sof_cycle": f.sof_cycle,
            "eof_cycle": f.eof_cycle,
        }
        end = ends.get(f.frame_count)
        if end is not None:
            row.update(
                kp_in=end.kp_in,
                kp_suppressed=end.kp_suppressed,
                kp_over_limit=end.kp_over_limit,
                kp_stored=end.kp_stored,
                matches=int(end.matches.shape[0]),
                prev_stored=end.prev_stored,
                output_flags=end.flags,
            )
        rows.append(row)
    return rows


def write_outputs(
    out: Path, cfg: PipelineConfig, params: dict[str, int], res: harness.Result
) -> dict:
    """OUTDIR from the RTL's run (the model's files and layout); the status written."""
    out.mkdir(parents=True, exist_ok=True)
    ts, t = [], 0.0
    for p in res.packets:  # back to back at 1 Gb/s, as the model writes them
        ts.append(t)
        t += (len(p) + 24) * 8e-9
    write_frames(out / "tx.pcap", res.packets, ts)
    try:
        matches, frames = match_rows(res.packets), frame_rows(res)
    except SiftqualError:  # the comparison names the packet that does not decode
        matches, frames = [], []
    for name, rows in (
        ("matches.jsonl", matches),
        ("keypoints.jsonl", keypoint_rows(res.beats)),
        ("frames.jsonl", frames),
    ):
        with open(out / name, "w") as f:
            f.writelines(json.dumps(r, separators=(",", ":")) + "\n" for r in rows)
    for f in res.frames:
        if f.pixels.size:
            d = out / "stages" / f"frame_{f.frame_count:05d}"
            d.mkdir(parents=True, exist_ok=True)
            px = f.pixels.reshape(cfg.height, cfg.width, 4)
            cv2.imwrite(str(d / "rgb.png"), np.ascontiguousarray(px[..., 2::-1]))
            cv2.imwrite(str(d / "grey.png"), np.ascontiguousarray(px[..., 3]))
    cycles = [f.eof_cycle - f.sof_cycle + 1 for f in res.frames]
    status = {
        "config": {k: getattr(cfg, k) for k in ("width", "height", "rx_udp_port",
                                                 "contrast_threshold", "feature_limit",
                                                 "suppress_radius", "match_threshold",
                                                 "ratio_enable", "ratio_q8")},
        "counters": compare.rtl_registers(res.registers),
        "frames": frames,
        "rtl": {
            "top": "siftqual_top",
            "parameters": params,
            "total_cycles": res.total_cycles,
            "front_end_cycles_per_frame": cycles,
            "tready_low_cycles": res.tready_low_cycles,
            "timed_out": res.timed_out,
        },
    }  # fmt: skip
    (out / "status.json").write_text(json.dumps(status, indent=2) + "\n")
    return status


def simulate(
    packets: list[bytes],
    out: Path,
    cfg: PipelineConfig,
    params: dict[str, int],
    pixels: bool = False,
    stall_percent: int = 0,
    seed: int = 1,
    times: list[float] | None = None,
) -> tuple[harness.Result, str | None]:
    """The RTL pipeline on ``packets`` (at their capture ``times``, else back to back);
    OUTDIR written; the first difference from the model."""
    from siftqual.ground import regmap

    exe = harness.build(params)
    stim = harness.stimulus_for(
        packets,
        regmap.pipeline_config_writes(cfg),
        times=times,
        seed=seed,
        stall_percent=stall_percent,
        pixels=pixels,
    )
    budget = _CYCLES_PER_BYTE * (sum(len(p) for p in packets) + 4 * cfg.width * cfg.height)
    if times:
        budget += round((times[-1] - times[0]) * harness.CLOCK_HZ)
    res = harness.run(exe, stim, out / "work", max_cycles=budget + 1_000_000)
    write_outputs(out, cfg, params, res)
    expected = compare.predict(packets, cfg, params, pixels=pixels)
    difference = compare.frames_difference(expected, res)
    if pixels and difference is None:
        difference = _pyramid(expected, res, out)
    return res, difference or compare.compare(expected, res)


def _pyramid(expected: compare.Expected, res: harness.Result, out: Path) -> str | None:
    """The RTL pyramid on the RTL's grey frames, its layers written beside each frame's
    RGB; its first difference from the model's pyramid of the same frames."""
    from siftqual.dut.dog.dv.dog_run import dump_layers, run_grey

    frames = [f for f in res.frames if f.pixels.size]
    if not frames:
        return None
    h, w = expected.cfg.height, expected.cfg.width
    greys = [np.ascontiguousarray(f.pixels[:, 3].reshape(h, w)) for f in frames]
    p = run_grey(greys, out / "work" / "pyramid")
    for k, f in enumerate(frames):
        dump_layers(p.result, k, out / "stages" / f"frame_{f.frame_count:05d}")
    return p.difference


def run(args: argparse.Namespace) -> int:
    """``siftqual sim CAPTURE``: the whole RTL pipeline on a GVSP capture, compared with
    the model (frames, keypoint stream, packets, registers)."""
    from siftqual.cli_args import capture_size, config, sim_verdict
    from siftqual.net.pcap import read_frames

    args.pcap = args.keypoints
    captured = list(read_frames(args.pcap))
    packets = [d for _, d in captured]
    # As the camera sent them (a 24 frames/s camera's idle link is idle input,
    # REQ-TOP-5), unless asked for line rate; a packet stamped earlier than the
    # one before it follows it at once.
    times = None if args.line_rate else [float(t) for t, _ in captured]
    w, h = capture_size(args, packets)
    cfg = config(args, w, h)
    if not 0 <= args.stall < 100:
        raise SiftqualError(f"--stall {args.stall}: a percentage from 0 to 99")
    params = harness.build_parameters({"W": w, "H": h})
    res, difference = simulate(
        packets, args.output, cfg, params, pixels=args.dump_stages,
        stall_percent=args.stall, seed=args.seed, times=times,
    )  # fmt: skip
    n_kp = sum(1 for b in res.beats if b.kind == harness.KP)
    print(
        f"{args.output}: RTL siftqual_top {w}x{h}: {len(res.frames)} frame(s), {n_kp} keypoints, "
        f"{len(res.packets)} output packets, {res.total_cycles} cycles"
    )
    return sim_verdict(difference, "frames, keypoint stream, packets and status registers")
