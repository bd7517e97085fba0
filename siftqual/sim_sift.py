"""`siftqual sim --block sift CAPTURE.pcap -o OUTDIR`: the RTL keypoint core on a capture.

The model's receiver and demosaic take the capture's frames to grey (the RTL
front end equals them, ``siftqual sim`` without ``--block``); the grey frames
go back to back at one pixel per clock into ``sift_core_tb`` (the RTL
pyramid into the keypoint core, built with the block's parameters: 12, 8,
4, 2 engines) through cocotb on Verilator, and the keypoint stream it sends
is written to ``OUTDIR/keypoints.jsonl`` (one line per record: frame,
position, octave, orientation, polarity, second orientation, score, the
225-byte record in hex) with ``OUTDIR/status.json`` (per frame the records,
the keypoints the engine budget dropped per octave, the cycle of the EOF
after the frame's first pixel).  The model's keypoint stream of every frame
(``siftqual.model.keypoint_stream``) is compared beat by beat and the first
difference named: its position, octave, orientation and the first differing
descriptor value.  The frame metadata of the stream are the bench's
(frame count from 0, block id + 1, flags 0).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
from pathlib import Path

import numpy as np

from siftqual.ground.errors import SiftqualError
from siftqual.sim_frontend import is_capture

#: What this block's ``siftqual sim`` takes (the block's sim plugin, block.yaml).
INPUT = "a GVSP capture (.pcap or .pcapng)"


def accepts(path: Path) -> bool:
    """The sim plugin's test: a capture."""
    return is_capture(path)


def _records(beats: list[list], out: Path) -> list[dict]:
    """keypoints.jsonl from the RTL's beats; the per-frame status rows."""
    from siftqual.dut.sift.dv import sift_dv

    frames: list[dict] = []
    lines = []
    for kind, data_hex, score, cycle in beats:
        data = int(data_hex, 16)
        if kind == sift_dv.SOF:
            frames.append({"frame": len(frames), "records": 0, "sof_cycle": cycle})
        elif kind == sift_dv.KP and frames:
            f = sift_dv._fields(data)
            rec = data.to_bytes(225, "big").hex()
            lines.append({"frame": frames[-1]["frame"], **f, "score": score, "record": rec})
            frames[-1]["records"] += 1
        elif kind == sift_dv.EOF and frames:
            frames[-1]["eof_cycle"] = cycle
            frames[-1]["eof_flags"] = data & 0xFFFF
    with open(out / "keypoints.jsonl", "w") as fk:
        fk.writelines(json.dumps(x) + "\n" for x in lines)
    return frames


def run(args: argparse.Namespace) -> int:
    """``siftqual sim --block sift CAPTURE``: the RTL pyramid and keypoint core on the
    capture's grey frames, compared with the model's keypoint stream."""
    from siftqual.cli_args import capture_size, config, sim_verdict
    from siftqual.dut.dv import build
    from siftqual.dut.sift.dv import sift_dv
    from siftqual.ground import blocks
    from siftqual.ground import sources as manifest
    from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey
    from siftqual.model.gvsp_rx import receive
    from siftqual.net.pcap import read_frames

    args.pcap = args.keypoints
    packets = [d for _, d in read_frames(args.pcap)]
    w, h = capture_size(args, packets)
    cfg = config(args, w, h)
    frames, _ = receive(packets, cfg)
    greys = [rgb_to_grey(demosaic_rggb(f.bayer)) for f in frames if f.bayer.size == w * h]
    if not greys:
        raise SiftqualError(f"{args.pcap}: no complete {w}x{h} frame")
    params = {**blocks.block("sift").parameters, "W": w, "H": h}
    engines = tuple(params[f"NE{k}"] for k in range(4))
    out: Path = args.output
    (out / "work").mkdir(parents=True, exist_ok=True)
    case = sift_dv.write_case(f"sim-{w}x{h}", greys, 0, cfg.contrast_threshold, engines)
    beats_file = out / "work" / "rtl_beats.json"
    beats_file.unlink(missing_ok=True)
    dv = Path(sift_dv.__file__).parent
    env = {sift_dv.CASE_ENV: str(case), sift_dv.OUT_ENV: str(beats_file)}
    # A failing stream test still writes the beats; the comparison below names the
    # difference.
    with contextlib.suppress(AssertionError):
        build.run(
            "sift_core_tb", manifest.sources("siftqual:sift:core_tb"), "test_sift_core", dv,
            params, testcase="stream", extra_env=env,
        )  # fmt: skip
    if not beats_file.is_file():
        raise SiftqualError("the RTL run wrote no keypoint stream (see its log above)")
    doc = json.loads(beats_file.read_text())
    rows = _records(doc["beats"], out)
    with np.load(case) as z:
        drops = json.loads(bytes(z["meta"]).decode())["drops"]
    for row, first, dropped in zip(rows, doc["first_pixels"], drops, strict=False):
        row["first_pixel_cycle"] = first
        row["dropped"] = dropped
    status = {"top": "sift_core", "size": [w, h], "engines": engines, "frames": rows}
    (out / "status.json").write_text(json.dumps(status, indent=2) + "\n")
    got = [sift_dv.Beat(k, int(d, 16), s, c) for k, d, s, c in doc["beats"]]
    difference = None
    try:
        sift_dv.check(got, _expected(case))
    except AssertionError as e:
        difference = str(e)
    n = sum(r["records"] for r in rows)
    print(f"{out}: RTL sift_core {w}x{h}, engines {engines}: {len(rows)} frame(s), {n} records")
    return sim_verdict(difference, "every keypoint record, SOF and EOF of every frame")


def _expected(case: Path) -> list:
    from siftqual.dut.sift.dv import sift_dv

    os.environ[sift_dv.CASE_ENV] = str(case)
    return sift_dv.expected()
