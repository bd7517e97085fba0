"""Build and run the plain Verilator C++ harness of ``frontend_top``.

`siftqual sim CAPTURE.pcap` and `make bench` use it for whole captures: no
Python in the simulation loop, stimulus and results exchanged as files
(dut/frontend/dv/harness/frontend_tb.cpp documents both formats).  Builds
are cached under ``build/harness/`` by a hash of the RTL, the harness, the
frame size and the Verilator version; the binary runs as a child that dies
with its parent.
"""

from __future__ import annotations

import hashlib
import struct
import subprocess
from collections.abc import Iterable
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
from siftqual.model.types import RxCounters

HARNESS_CORE = "siftqual:frontend:harness"
TOP_CORE = "siftqual:frontend:top"
BUILD_ROOT = REPO_ROOT / "build" / "harness"
#: The REQ-RX counters in the order of the harness's 'C' record (RxCounters').
COUNTER_NAMES = tuple(RxCounters.__dataclass_fields__)


@dataclass
class Stimulus:
    """Ops of one harness run, in order (the configuration registers first)."""

    udp_port: int = 20202
    max_payload: int = 8964
    ops: list[bytes] = field(default_factory=list)

    def frame(self, eth: bytes, mac_error: bool = False) -> None:
        """One Ethernet frame, at one byte per clock while the receiver is ready."""
        self.ops.append(struct.pack("<BBI", 1, int(mac_error), len(eth)) + bytes(eth))

    def idle(self, cycles: int) -> None:
        self.ops.append(struct.pack("<BI", 2, cycles))

    def eos(self) -> None:
        """The end-of-stream strobe (REQ-RX-17)."""
        self.ops.append(b"\x03")

    def reset(self, cycles: int = 4) -> None:
        self.ops.append(struct.pack("<BI", 4, cycles))

    def write(self, path: Path) -> None:
        with open(path, "wb") as f:
            f.write(b"SQETH001" + struct.pack("<II", self.udp_port, self.max_payload))
            f.writelines(self.ops)
            f.write(b"\x00")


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
    srcs = sources(TOP_CORE)
    (cpp,) = cpp_sources(HARNESS_CORE)
    h = hashlib.sha256()
    h.update(digest(HARNESS_CORE).encode())
    h.update(f"{width}x{height}/{num_bufs}/{verilator_version()}".encode())
    out = BUILD_ROOT / f"frontend-{h.hexdigest()[:16]}"
    exe = out / "Vfrontend_top_tb"
    with build_lock(out):
        if not exe.is_file():
            out.mkdir(parents=True, exist_ok=True)
            verilate(
                out,
                exe.name,
                [*srcs, cpp],
                parameters=[("W", width), ("H", height), ("NumBufs", num_bufs)],
                what="frontend_top",
                cflags=[f"-DSQ_W={width}", f"-DSQ_H={height}"],
                top="frontend_top",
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
        raise SiftqualError(f"front-end harness failed ({r.returncode}): {r.stderr.strip()[-500:]}")
    return parse_result(rp.read_bytes())


def _frame(data: bytes, i: int, bytes_per_px: int) -> tuple[Frame, int]:
    fc, bid, flags, sof, eof, n = struct.unpack_from("<HHHQQI", data, i)
    i += struct.calcsize("<HHHQQI")
    px = np.frombuffer(data, np.uint8, n * bytes_per_px, i)
    if bytes_per_px > 1:
        px = px.reshape(n, bytes_per_px)
    return Frame(fc, bid, flags, sof, eof, px), i + n * bytes_per_px


def parse_result(data: bytes) -> Result:
    """Decode a result file."""
    if data[:8] != b"SQFRE001":
        raise SiftqualError("not a front-end harness result file")
    w, h = struct.unpack_from("<II", data, 8)
    res = Result(w, h, [], [], {}, 0, 0, False)
    i = 16
    while i < len(data):
        tag, i = data[i : i + 1], i + 1
        if tag in (b"B", b"F"):
            fr, i = _frame(data, i, 1 if tag == b"B" else 4)
            (res.bayer if tag == b"B" else res.rgb).append(fr)
        elif tag == b"C":
            vals = struct.unpack_from(f"<{len(COUNTER_NAMES)}I", data, i)
            res.counters = dict(zip(COUNTER_NAMES, vals, strict=True))
            i += 4 * len(COUNTER_NAMES)
        elif tag in (b"Q", b"T", b"X"):
            (v,) = struct.unpack_from("<Q", data, i)
            i += 8
            if tag == b"Q":
                res.tready_low_cycles = v
            elif tag == b"T":
                res.total_cycles = v
            else:
                res.timed_out = v != 0
        else:
            raise SiftqualError(f"corrupt front-end harness result at byte {i - 1}")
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
