"""Build and run the plain Verilator C++ harness of ``dog_pyramid``.

A 2048x1088 frame gives 24 layer streams of about 3 M values; the harness
(dut/dog/dv/harness/dog_tb.cpp documents both file formats) replays whole
grey frames and assembles every stream into frames, so the Python side
only compares arrays (:mod:`dog_compare`).  Builds are cached under
``build/harness/`` by a hash of the RTL, the harness, the frame size and
the Verilator version.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from siftqual.dut.dv import cpp_harness

HARNESS_CORE = "siftqual:dog:harness"
TOP_CORE = "siftqual:dog:pyramid"
BUILD_ROOT = cpp_harness.BUILD_ROOT
N_OCTAVES, N_GAUSS = 4, 6


class Stimulus(cpp_harness.PixelStimulus):
    """Ops of one harness run, in order: grey frames (``frame``), idle periods, resets."""

    MAGIC = b"SQDOG001"

    def reset(self, cycles: int = 3) -> None:
        """``rst_ni`` low for ``cycles`` clock periods."""
        self.op(3, "I", cycles)


@dataclass
class LayerFrame:
    """One frame of one layer stream as the RTL delivered it."""

    octave: int
    layer: int
    first: int  #: period of its first value
    last: int  #: period of its last value
    gauss: np.ndarray  #: (n,) G[k][layer] in raster order (n < W_k*H_k: cut)
    dog: np.ndarray | None  #: (n,) D[k][layer-1], for layer >= 1


@dataclass
class OrderError:
    """A value at another position than the stream's next one."""

    octave: int
    layer: int
    period: int
    row: int
    col: int
    expected_row: int
    expected_col: int


@dataclass
class Result:
    """What one harness run recorded."""

    width: int
    height: int
    streams: dict[tuple[int, int], list[LayerFrame]]
    order_errors: list[OrderError]
    inputs: list[tuple[int, int]]  #: every input frame's first and last pixel period
    err_periods: list[int]
    total_cycles: int
    timed_out: bool


def build(width: int, height: int) -> Path:
    """The harness binary for a ``width`` x ``height`` build, built once and cached."""
    return cpp_harness.sized_build(
        HARNESS_CORE, TOP_CORE, "dog_pyramid", width, height, "dog-", flags=["--assert"]
    )


def run(exe: Path, stim: Stimulus, work: Path, max_cycles: int) -> Result:
    """Run the harness on ``stim`` (at most ``max_cycles``: the watchdog); results parsed."""
    return parse_result(cpp_harness.run(exe, stim, work, max_cycles, "pyramid harness"))


def max_cycles_for(width: int, height: int, frames: int, idle_percent: int = 0) -> int:
    """A watchdog: twice the cycles ``frames`` frames need, plus the drain."""
    per = width * height * 100 // max(1, 100 - idle_percent)
    return 2 * frames * per + 200 * width + 100_000


def parse_result(data: bytes) -> Result:
    """Decode a result file."""
    rec = cpp_harness.Records(data, b"SQDRS001", "pyramid harness")
    w, h = rec.unpack("II")
    res = Result(
        w, h, {(k, i): [] for k in range(N_OCTAVES) for i in range(N_GAUSS)}, [], [], [], 0, False
    )
    for tag in rec.tags():
        if tag == b"F":
            k, layer, n, first, last = rec.unpack("BBIII")
            g = rec.array("<u2", n).astype(np.int16)
            d = rec.array("<i2", n).copy() if layer > 0 else None
            res.streams[(k, layer)].append(LayerFrame(k, layer, first, last, g, d))
        elif tag == b"P":
            res.order_errors.append(OrderError(*rec.unpack("BBIHHHH")))
        elif tag == b"I":
            v = rec.array("<u4", 2 * rec.u32()).astype(np.int64)
            res.inputs = [(int(a), int(b)) for a, b in v.reshape(-1, 2)]
        elif tag == b"E":
            res.err_periods = rec.counted().tolist()
        else:
            raise rec.corrupt()
    res.total_cycles, res.timed_out = rec.total_cycles, rec.timed_out
    return res
