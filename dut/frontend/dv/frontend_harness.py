"""Build and run the plain Verilator C++ harness of ``frontend_top``.

`siftqual sim CAPTURE.pcap` and `make bench` use it for whole captures: no
Python in the simulation loop, stimulus and results exchanged as files
(dut/frontend/dv/harness/frontend_tb.cpp documents both formats).  Builds
are cached under ``build/harness/`` by a hash of the RTL, the harness, the
frame size and the Verilator version; the binary runs as a child that dies
with its parent.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from siftqual.dut.dv import cpp_harness
from siftqual.model.types import RxCounters

HARNESS_CORE = "siftqual:frontend:harness"
TOP_CORE = "siftqual:frontend:top"
BUILD_ROOT = cpp_harness.BUILD_ROOT
#: The REQ-RX counters in the order of the harness's 'C' record (RxCounters').
COUNTER_NAMES = tuple(RxCounters.__dataclass_fields__)


@dataclass
class Stimulus(cpp_harness.EthOps):
    """Ops of one harness run, in order (the configuration registers first)."""

    MAGIC: ClassVar[bytes] = b"SQETH001"
    udp_port: int = 20202
    max_payload: int = 8964
    ops: list[bytes] = field(default_factory=list)

    def header(self) -> bytes:
        return struct.pack("<II", self.udp_port, self.max_payload)


@dataclass
class Frame:
    """One frame as the harness saw it leave a stage."""

    frame_count: int
    block_id: int
    flags: int
    sof_cycle: int
    eof_cycle: int
    pixels: np.ndarray  #: (n,) mosaic bytes, or (n, 4) R G B grey


@dataclass
class Result:
    """Everything one harness run wrote."""

    width: int
    height: int
    bayer: list[Frame]
    rgb: list[Frame]
    counters: dict[str, int]
    tready_low_cycles: int
    total_cycles: int
    timed_out: bool


def build(width: int, height: int, num_bufs: int = 2) -> Path:
    """The harness binary for a ``width`` x ``height`` build, built once and cached."""
    return cpp_harness.sized_build(
        HARNESS_CORE,
        TOP_CORE,
        "frontend_top",
        width,
        height,
        "frontend-",
        parameters=[("NumBufs", num_bufs)],
    )


def run(exe: Path, stim: Stimulus, work: Path, max_cycles: int) -> Result:
    """Run the harness on ``stim`` (at most ``max_cycles``: the watchdog); results parsed."""
    return parse_result(cpp_harness.run(exe, stim, work, max_cycles, "front-end harness"))


def _frame(rec: cpp_harness.Records, bytes_per_px: int) -> Frame:
    fc, bid, flags, sof, eof, n = rec.unpack("HHHQQI")
    px = rec.array(np.uint8, n * bytes_per_px)
    if bytes_per_px > 1:
        px = px.reshape(n, bytes_per_px)
    return Frame(fc, bid, flags, sof, eof, px)


def parse_result(data: bytes) -> Result:
    """Decode a result file."""
    rec = cpp_harness.Records(data, b"SQFRE001", "front-end harness")
    w, h = rec.unpack("II")
    res = Result(w, h, [], [], {}, 0, 0, False)
    for tag in rec.tags():
        if tag in (b"B", b"F"):
            (res.bayer if tag == b"B" else res.rgb).append(_frame(rec, 1 if tag == b"B" else 4))
        elif tag == b"C":
            vals = rec.unpack(f"{len(COUNTER_NAMES)}I")
            res.counters = dict(zip(COUNTER_NAMES, vals, strict=True))
        elif tag == b"Q":
            res.tready_low_cycles = rec.u64()
        else:
            raise rec.corrupt()
    res.total_cycles, res.timed_out = rec.total_cycles, rec.timed_out
    return res


def stimulus_for(
    frames: Iterable[bytes], udp_port: int, max_payload: int, gap: int = 0
) -> Stimulus:
    """Every frame of a capture back to back (``gap`` idle cycles between), then
    the end-of-stream strobe, as the model's end of capture (REQ-RX-17)."""
    st = Stimulus(udp_port=udp_port, max_payload=max_payload)
    for eth in frames:
        st.frame(eth)
        if gap:
            st.idle(gap)
    st.eos()
    return st


def cycle_bound(input_bytes: int, frames_out: int, width: int, height: int) -> int:
    """The watchdog of a run: twice what the work can take, plus a fixed margin.

    The input takes a cycle per byte and per frame boundary, and every frame
    delivered (``frames_out``, the model's count) at most W*H cycles of
    pixels plus the demosaic's tail of a few rows, all in sequence at worst.
    """
    work = input_bytes + frames_out * (width * height + 8 * width)
    return 2 * work + 100_000
