"""Build and run the plain Verilator C++ harness of the whole pipeline.

`siftqual sim CAPTURE.pcap` and `make bench` use it for whole captures: no
Python in the simulation loop, stimulus and result exchanged as files
(``dut/top/dv/harness/siftqual_top_tb.cpp`` documents both formats).  Builds
are cached under ``build/harness/`` by a hash of the RTL, the harness, the
build parameters and the Verilator version; the binary runs as a child
that dies with its parent.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from siftqual.dut.dv import cpp_harness
from siftqual.ground import blocks

HARNESS_CORE = "siftqual:top:harness"
TOP_CORE = "siftqual:top:dv"
#: The build parameters the harness passes on, in this order (W and H first).
PARAMETERS = ("NumBufs", "NE0", "NE1", "NE2", "NE3", "NR", "LimitMax", "P", "Tmr", "Ecc")
#: Keypoint-stream beat kinds (REQ-KPS-1; match_pkg::kind_e).
KP, SOF, EOF = 0, 1, 2


@dataclass
class Stimulus(cpp_harness.EthOps):
    """Ops of one harness run, in order."""

    MAGIC: ClassVar[bytes] = b"SQTOP001"
    seed: int = 1
    stall_percent: int = 0  #: output cycles with m_tready_i low (seeded draws)
    pixels: bool = False  #: write each front-end frame's RGB and grey pixels
    ops: list[bytes] = field(default_factory=list)

    def header(self) -> bytes:
        return struct.pack("<III", self.seed, self.stall_percent, int(self.pixels))

    def write_reg(self, addr: int, value: int) -> None:
        """A write of ``value`` to the pipeline map's byte address ``addr``."""
        self.op(5, "HI", addr, value & 0xFFFFFFFF)


@dataclass
class Frame:
    """One frame as it left the front end."""

    frame_count: int
    block_id: int
    flags: int
    sof_cycle: int
    eof_cycle: int
    pixels: np.ndarray  #: (n, 4) R G B grey; n = 0 when the run kept no pixels


@dataclass
class Beat:
    """One keypoint-stream beat the matching core took."""

    kind: int
    score: int
    cycle: int
    data: bytes  #: 225 bytes, most significant first (REQ-REC-2)


@dataclass
class Result:
    """Everything one harness run wrote."""

    width: int
    height: int
    frames: list[Frame] = field(default_factory=list)
    beats: list[Beat] = field(default_factory=list)
    packets: list[bytes] = field(default_factory=list)
    packet_cycles: list[int] = field(default_factory=list)
    registers: dict[int, int] = field(default_factory=dict)  #: byte address -> value
    #: The cycles RESET ops ended; what the lists hold is from after the last one.
    resets: list[int] = field(default_factory=list)
    tready_low_cycles: int = 0
    total_cycles: int = 0
    timed_out: bool = False


def build_parameters(overrides: Mapping[str, int] | None = None) -> dict[str, int]:
    """The block's build (block.yaml) with ``overrides``."""
    return {**blocks.block("top").parameters, **(overrides or {})}


def build(params: Mapping[str, int]) -> Path:
    """The harness binary of the build ``params`` (W, H and :data:`PARAMETERS`), built
    once and cached."""
    rest = [(k, int(params[k])) for k in PARAMETERS if k in params]
    return cpp_harness.sized_build(
        HARNESS_CORE, TOP_CORE, "siftqual_top_dv", int(params["W"]), int(params["H"]),
        "top-", parameters=rest,
    )  # fmt: skip


def run(exe: Path, stim: Stimulus, work: Path, max_cycles: int) -> Result:
    """Run the harness on ``stim`` (at most ``max_cycles``: the watchdog); results parsed."""
    return parse_result(cpp_harness.run(exe, stim, work, max_cycles, "pipeline harness"))


def parse_result(data: bytes) -> Result:
    """Decode a result file."""
    rec = cpp_harness.Records(data, b"SQTOP001", "pipeline harness")
    w, h = rec.unpack("II")
    res = Result(w, h)
    for tag in rec.tags():
        if tag == b"F":
            fc, bid, flags, sof, eof, n = rec.unpack("HHHQQI")
            px = rec.array(np.uint8, n * 4).reshape(n, 4)
            res.frames.append(Frame(fc, bid, flags, sof, eof, px))
        elif tag == b"K":
            kind, score, cycle = rec.unpack("BHQ")
            res.beats.append(Beat(kind, score, cycle, rec.raw(225)))
        elif tag == b"P":
            cycle, n = rec.unpack("QI")
            res.packet_cycles.append(cycle)
            res.packets.append(rec.raw(n))
        elif tag == b"R":
            addr, value = rec.unpack("HI")
            res.registers[addr] = value
        elif tag == b"Z":  # the pipeline starts again: keep what it does after reset
            res.resets.append(rec.u64())
            res.frames, res.beats, res.packets, res.packet_cycles = [], [], [], []
        elif tag == b"Q":
            res.tready_low_cycles = rec.u64()
        else:
            raise rec.corrupt()
    res.total_cycles, res.timed_out = rec.total_cycles, rec.timed_out
    return res


#: The clock of the pipeline (REQ-SYS-2): one byte of a 1 Gb/s link a clock.
CLOCK_HZ = 125e6


def stimulus_for(
    frames: Iterable[bytes],
    writes: Iterable[tuple[int, int]] = (),
    gap: int = 0,
    times: Sequence[float] | None = None,
    **header: int | bool,
) -> Stimulus:
    """The register ``writes`` (address, value), every frame of a capture, then the
    end-of-stream strobe, as the model's end of capture (REQ-RX-17).  Frames go back
    to back (``gap`` idle cycles between) or, with their capture ``times`` (seconds),
    as the camera sent them: each frame no earlier than its time at 125 MHz (a
    capture's idle link is idle input; its frames never overlap)."""
    st = Stimulus(**header)  # type: ignore[arg-type]
    for addr, value in writes:
        st.write_reg(addr, value)
    t0 = times[0] if times else 0.0
    cycle = 0
    for n, eth in enumerate(frames):
        if times is not None:
            due = round((times[n] - t0) * CLOCK_HZ)
            if due > cycle:
                st.idle(due - cycle)
                cycle = due
        st.frame(eth)
        cycle += len(eth) + gap
        if gap:
            st.idle(gap)
    st.eos()
    return st
