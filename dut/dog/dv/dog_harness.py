"""Build and run the plain Verilator C++ harness of ``dog_pyramid``.

A 2048x1088 frame gives 24 layer streams of about 3 M values; the harness
(dut/dog/dv/harness/dog_tb.cpp documents both file formats) replays whole
grey frames and assembles every stream into frames, so the Python side
only compares arrays (:mod:`dog_compare`).  Builds are cached under
``build/harness/`` by a hash of the RTL, the harness, the frame size and
the Verilator version.
"""

from __future__ import annotations

import hashlib
import struct
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from siftqual.dut.match.dv.match_harness import verilate
from siftqual.ground.cocotb_build import build_lock
from siftqual.ground.errors import SiftqualError
from siftqual.ground.lifeline import die_with_parent
from siftqual.ground.paths import REPO_ROOT
from siftqual.ground.sources import cpp_sources, digest, sources
from siftqual.ground.toolchain import verilator_version

HARNESS_CORE = "siftqual:dog:harness"
TOP_CORE = "siftqual:dog:pyramid"
BUILD_ROOT = REPO_ROOT / "build" / "harness"
N_OCTAVES, N_GAUSS = 4, 6


@dataclass
class Stimulus:
    """Ops of one harness run, in order."""

    seed: int = 1
    ops: list[bytes] = field(default_factory=list)

    def frame(self, grey: np.ndarray, idle_percent: int = 0) -> None:
        """A frame's pixels in raster order (fewer than W*H cut it), idle cycles drawn."""
        data = np.ascontiguousarray(grey, np.uint8).tobytes()
        self.ops.append(struct.pack("<BBI", 1, idle_percent, len(data)) + data)

    def idle(self, cycles: int) -> None:
        """``cycles`` clock periods without a pixel."""
        self.ops.append(struct.pack("<BI", 2, cycles))

    def reset(self, cycles: int = 3) -> None:
        """``rst_ni`` low for ``cycles`` clock periods."""
        self.ops.append(struct.pack("<BI", 3, cycles))

    def write(self, path: Path) -> None:
        with open(path, "wb") as f:
            f.write(b"SQDOG001" + struct.pack("<I", self.seed))
            f.writelines(self.ops)
            f.write(b"\x00")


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
    (cpp,) = cpp_sources(HARNESS_CORE)
    h = hashlib.sha256()
    h.update(digest(HARNESS_CORE).encode())
    h.update(f"{width}x{height}/{verilator_version()}".encode())
    out = BUILD_ROOT / f"dog-{h.hexdigest()[:16]}"
    exe = out / "Vdog_pyramid_tb"
    with build_lock(out):
        if not exe.is_file():
            out.mkdir(parents=True, exist_ok=True)
            verilate(
                out,
                exe.name,
                [*sources(TOP_CORE), cpp],
                parameters=[("W", width), ("H", height)],
                flags=["--assert"],
                what="dog_pyramid",
                cflags=[f"-DSQ_W={width}", f"-DSQ_H={height}"],
                top="dog_pyramid",
            )
    return exe


def run(exe: Path, stim: Stimulus, work: Path, max_cycles: int) -> Result:
    """Run the harness on ``stim`` (at most ``max_cycles``: the watchdog); results parsed."""
    work.mkdir(parents=True, exist_ok=True)
    sp, rp = work / "stimulus.bin", work / "result.bin"
    stim.write(sp)
    r = subprocess.run(
        [str(exe), str(sp), str(rp), str(max_cycles)],
        capture_output=True,
        text=True,
        check=False,
        preexec_fn=die_with_parent,
    )
    if r.returncode not in (0, 3):
        raise SiftqualError(f"pyramid harness failed ({r.returncode}): {r.stderr.strip()[-500:]}")
    return parse_result(rp.read_bytes())


def max_cycles_for(width: int, height: int, frames: int, idle_percent: int = 0) -> int:
    """A watchdog: twice the cycles ``frames`` frames need, plus the drain."""
    per = width * height * 100 // max(1, 100 - idle_percent)
    return 2 * frames * per + 200 * width + 100_000


def parse_result(data: bytes) -> Result:
    """Decode a result file."""
    if data[:8] != b"SQDRS001":
        raise SiftqualError("not a pyramid harness result file")
    w, h = struct.unpack_from("<II", data, 8)
    res = Result(
        w, h, {(k, i): [] for k in range(N_OCTAVES) for i in range(N_GAUSS)}, [], [], [], 0, False
    )
    i = 16
    while i < len(data):
        tag, i = data[i : i + 1], i + 1
        if tag == b"F":
            k, layer, n, first, last = struct.unpack_from("<BBIII", data, i)
            i += 14
            g = np.frombuffer(data, "<u2", n, i).astype(np.int16)
            i += 2 * n
            d = None
            if layer > 0:
                d = np.frombuffer(data, "<i2", n, i).copy()
                i += 2 * n
            res.streams[(k, layer)].append(LayerFrame(k, layer, first, last, g, d))
        elif tag == b"P":
            res.order_errors.append(OrderError(*struct.unpack_from("<BBIHHHH", data, i)))
            i += 14
        elif tag == b"I":
            (n,) = struct.unpack_from("<I", data, i)
            v = np.frombuffer(data, "<u4", 2 * n, i + 4).astype(np.int64)
            res.inputs = [(int(a), int(b)) for a, b in v.reshape(-1, 2)]
            i += 4 + 8 * n
        elif tag == b"E":
            (n,) = struct.unpack_from("<I", data, i)
            res.err_periods = np.frombuffer(data, "<u4", n, i + 4).astype(np.int64).tolist()
            i += 4 + 4 * n
        elif tag in (b"T", b"X"):
            (v,) = struct.unpack_from("<Q", data, i)
            i += 8
            if tag == b"T":
                res.total_cycles = v
            else:
                res.timed_out = v != 0
        else:
            raise SiftqualError(f"corrupt pyramid harness result at byte {i - 1}")
    return res
