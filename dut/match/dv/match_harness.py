"""Build and run the plain Verilator C++ harness of ``match_top``.

`siftqual sim` and `make bench` use it for full-size workloads: no Python in
the simulation loop, stimulus and results exchanged as files
(dut/match/dv/harness/match_top_tb.cpp documents both formats).  Builds are
cached under ``build/harness/`` by a hash of the RTL, the harness (with its
header sq_stimulus.h), the parameters and the Verilator version.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from siftqual.dut.dv import cpp_harness

# The one Verilator command of every C++ harness is the DV library's; fault_injection
# and the benches find it here too.
from siftqual.dut.dv.cpp_harness import verilate as verilate
from siftqual.dut.dv.cpp_harness import verilator_command as verilator_command
from siftqual.ground.errors import SiftqualError
from siftqual.ground.regmap import COUNTER_REGS, HARDENED_REGS, REG, config_writes
from siftqual.ground.sources import MATCH_TOP, cpp_sources, include_dirs, sources
from siftqual.ground.variants import parameters
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Beat, beat_data

HARNESS_CORE = "siftqual:match:harness"
#: The harness .cpp and the stimulus replay both C++ harnesses include (this
#: one and fault_injection/harness/fi_tb.cpp), from the core file.
(HARNESS,) = cpp_sources(HARNESS_CORE)
(STIMULUS_DIR,) = include_dirs(HARNESS_CORE)
STIMULUS_HEADER = STIMULUS_DIR / "sq_stimulus.h"
BUILD_ROOT = cpp_harness.BUILD_ROOT


def rtl_sources() -> list[Path]:
    """Every synthesizable file behind ``match_top``, in compile order (its core file)."""
    return sources(MATCH_TOP)


@dataclass
class Stimulus(cpp_harness.OpFile):
    """Ops of one harness run, in order."""

    MAGIC: ClassVar[bytes] = b"SQSTIM02"
    seed: int = 1
    stall_percent: int = 0
    ops: list[bytes] = field(default_factory=list)

    def header(self) -> bytes:
        return struct.pack("<II", self.seed, self.stall_percent)

    def reg_write(self, addr: int, value: int) -> None:
        # Values wider than the field are the core's to saturate: clip to 32 bits only.
        self.op(1, "BI", addr, value & 0xFFFFFFFF)

    def beat(self, beat: Beat) -> None:
        self.op(2, "BH", int(beat.kind), beat.score, payload=beat_data(beat).to_bytes(225, "big"))

    def idle(self, cycles: int) -> None:
        self.op(3, "I", cycles)

    def reset(self, cycles: int = 4) -> None:
        self.op(4, "I", cycles)


@dataclass
class HarnessResult:
    """What the harness saw."""

    packets: list[bytes]
    sof_cycles: list[int]
    frame_end_cycles: list[int]
    registers: dict[int, int]
    total_cycles: int
    timed_out: bool

    def counters(self) -> dict[str, int]:
        """Status registers under the model's counter names."""
        return {k: self.registers[REG[r]] for k, r in COUNTER_REGS.items()}

    def hardened(self) -> dict[str, int]:
        """The REQ-HARD-7 counters under the model's names (MatchCore.hardened)."""
        return {k: self.registers[REG[r]] for k, r in HARDENED_REGS.items()}


def hw_variant(variant: str) -> int:
    """The HW_VARIANT register value of ``variant`` (bit 0 Tmr, bit 1 Ecc)."""
    p = parameters(variant)
    return int(p.get("Tmr", 0)) | (int(p.get("Ecc", 0)) << 1)


def build(limit_max: int = 4096, ways: int = 1, variant: str = "base") -> Path:
    """The harness binary for these parameters and variant, built once and cached."""
    extra = parameters(variant)
    if not any(p.name == "match_top.sv" for p in rtl_sources()):
        raise SiftqualError("dut/match/rtl/match_top.sv is missing: the RTL is not built yet")
    return cpp_harness.cached_build(
        HARNESS_CORE,
        MATCH_TOP,
        "match_top",
        f"{limit_max}/{ways}",
        [("LimitMax", limit_max), ("P", ways), *extra.items()],
        # The base variant keeps its old cache key.
        extra=repr(sorted(extra.items())) if extra else "",
    )


def run(exe: Path, stim: Stimulus, work: Path, max_cycles: int = 4_000_000_000) -> HarnessResult:
    """Run the harness on ``stim``; results parsed."""
    return parse_result(cpp_harness.run(exe, stim, work, max_cycles, lifeline=False))


def parse_result(data: bytes) -> HarnessResult:
    """Decode a result file."""
    rec = cpp_harness.Records(data, b"SQRES001")
    res = HarnessResult([], [], [], {}, 0, False)
    for tag in rec.tags():
        if tag == b"P":
            res.packets.append(rec.raw(rec.u32()))
        elif tag == b"S":
            res.sof_cycles.append(rec.u64())
        elif tag == b"E":
            res.frame_end_cycles.append(rec.u64())
        elif tag == b"R":
            addr, v = rec.unpack("BI")
            res.registers[addr] = v
        else:
            raise rec.corrupt()
    res.total_cycles, res.timed_out = rec.total_cycles, rec.timed_out
    return res


def stimulus_for(
    beats: Iterable[Beat], cfg: PipelineConfig, stall_percent: int = 0, seed: int = 1
) -> Stimulus:
    """Program ``cfg``, then stream ``beats``."""
    st = Stimulus(seed=seed, stall_percent=stall_percent)
    for addr, value in config_writes(cfg):
        st.reg_write(addr, value)
    for b in beats:
        st.beat(b)
    return st
