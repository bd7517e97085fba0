"""Build and run the plain Verilator C++ harness of ``bayer_demosaic``.

Full-size frames (2048x1088, 2.2 M pixels each) are too many for a Python
loop per clock; the harness (dut/bayer/dv/harness/bayer_tb.cpp documents
both file formats) replays whole frames and records every input pixel's
and every output pixel's clock period, and :func:`check` holds the result
to the model and the cycle model as the cocotb bench does.  Builds are
cached under ``build/harness/`` by a hash of the RTL, the harness, the
frame size and the Verilator version.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from siftqual.dut.bayer.dv import bayer_dv
from siftqual.dut.dv import cpp_harness

HARNESS_CORE = "siftqual:bayer:harness"
TOP_CORE = "siftqual:bayer:demosaic"
BUILD_ROOT = cpp_harness.BUILD_ROOT
#: One output record: period, R, G, B, grey, flags (bit 0 sof, 1 eol, 2 eof).
_OUT = np.dtype([("p", "<u4"), ("rgby", "u1", 4), ("flags", "u1")])


class Stimulus(cpp_harness.PixelStimulus):
    """Ops of one harness run, in order: mosaic frames (``frame``) and idle periods."""

    MAGIC = b"SQBAY001"


@dataclass
class Result:
    """What one harness run recorded."""

    width: int
    height: int
    in_periods: np.ndarray  #: (n,) the period of every input pixel
    records: np.ndarray  #: (m, 8) period, R, G, B, grey, sof, eol, eof (bayer_dv.Result's)
    err_periods: list[int]
    total_cycles: int
    timed_out: bool


def build(width: int, height: int) -> Path:
    """The harness binary for a ``width`` x ``height`` build, built once and cached."""
    # --assert: the block's stream checks run at full size too.
    return cpp_harness.sized_build(
        HARNESS_CORE, TOP_CORE, "bayer_demosaic", width, height, "bayer-", flags=["--assert"]
    )


def run(exe: Path, stim: Stimulus, work: Path, max_cycles: int) -> Result:
    """Run the harness on ``stim`` (at most ``max_cycles``: the watchdog); results parsed."""
    return parse_result(cpp_harness.run(exe, stim, work, max_cycles, "demosaic harness"))


def parse_result(data: bytes) -> Result:
    """Decode a result file."""
    rec = cpp_harness.Records(data, b"SQBRS001", "demosaic harness")
    w, h = rec.unpack("II")
    res = Result(w, h, np.zeros(0, np.int64), np.zeros((0, 8), np.int64), [], 0, False)
    for tag in rec.tags():
        if tag == b"I":
            res.in_periods = rec.counted()
        elif tag == b"E":
            res.err_periods = rec.counted().tolist()
        elif tag == b"O":
            out = rec.array(_OUT, rec.u32())
            flags = out["flags"].astype(np.int64)
            res.records = np.column_stack(
                [out["p"], out["rgby"], flags & 1, (flags >> 1) & 1, (flags >> 2) & 1]
            ).astype(np.int64)
        else:
            raise rec.corrupt()
    res.total_cycles, res.timed_out = rec.total_cycles, rec.timed_out
    return res


def check(frames: list[bayer_dv.Frame], res: Result) -> list[int]:
    """Every frame complete, bit-exact and on the cycle model's periods; no err_sof_o."""
    W, H = res.width, res.height
    n = W * H
    assert not res.timed_out, f"harness hit its cycle limit at {res.total_cycles}"
    assert len(res.in_periods) == n * len(frames), f"{len(res.in_periods)} input pixels"
    inp = [
        res.in_periods[f * n : (f + 1) * n].reshape(H, W).astype(float) for f in range(len(frames))
    ]
    counts = bayer_dv.check_frames(frames, inp, [np.inf] * len(frames), res.records, W, H)
    assert res.err_periods == [], f"err_sof_o in periods {res.err_periods[:8]}"
    return counts
