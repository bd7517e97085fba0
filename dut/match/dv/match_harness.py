"""Build and run the plain Verilator C++ harness of ``match_top``.

`siftqual sim` and `make bench` use it for full-size workloads: no Python in
the simulation loop, stimulus and results exchanged as files
(dut/match/dv/harness/match_top_tb.cpp documents both formats).  Builds are
cached under ``build/harness/`` by a hash of the RTL, the harness (with its
header sq_stimulus.h), the parameters and the Verilator version.
"""

from __future__ import annotations

import hashlib
import os
import struct
import subprocess
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from siftqual.ground.cocotb_build import build_lock
from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT
from siftqual.ground.regmap import COUNTER_REGS, HARDENED_REGS, REG, config_writes
from siftqual.ground.sources import MATCH_TOP, cpp_sources, digest, include_dirs, sources
from siftqual.ground.toolchain import (
    PARAM_CHECK_ARGS,
    verilator_env,
    verilator_executable,
    verilator_version,
)
from siftqual.ground.variants import parameters
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Beat, beat_data

HARNESS_CORE = "siftqual:match:harness"
#: The harness .cpp and the stimulus replay both C++ harnesses include (this
#: one and fault_injection/harness/fi_tb.cpp), from the core file.
(HARNESS,) = cpp_sources(HARNESS_CORE)
(STIMULUS_DIR,) = include_dirs(HARNESS_CORE)
STIMULUS_HEADER = STIMULUS_DIR / "sq_stimulus.h"
BUILD_ROOT = REPO_ROOT / "build" / "harness"


def rtl_sources() -> list[Path]:
    """Every synthesizable file behind ``match_top``, in compile order (its core file)."""
    return sources(MATCH_TOP)


@dataclass
class Stimulus:
    """Ops of one harness run, in order."""

    seed: int = 1
    stall_percent: int = 0
    ops: list[bytes] = field(default_factory=list)

    def reg_write(self, addr: int, value: int) -> None:
        # Values wider than the field are the core's to saturate: clip to 32 bits only.
        self.ops.append(struct.pack("<BBI", 1, addr, value & 0xFFFFFFFF))

    def beat(self, beat: Beat) -> None:
        self.ops.append(
            struct.pack("<BBH", 2, int(beat.kind), beat.score)
            + beat_data(beat).to_bytes(225, "big")
        )

    def idle(self, cycles: int) -> None:
        self.ops.append(struct.pack("<BI", 3, cycles))

    def reset(self, cycles: int = 4) -> None:
        self.ops.append(struct.pack("<BI", 4, cycles))

    def write(self, path: Path) -> None:
        with open(path, "wb") as f:
            f.write(b"SQSTIM02" + struct.pack("<II", self.seed, self.stall_percent))
            f.writelines(self.ops)
            f.write(b"\x00")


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
    sources = rtl_sources()
    if not any(p.name == "match_top.sv" for p in sources):
        raise SiftqualError("dut/match/rtl/match_top.sv is missing: the RTL is not built yet")
    h = hashlib.sha256()
    h.update(digest(HARNESS_CORE).encode())
    h.update(f"{limit_max}/{ways}/{verilator_version()}".encode())
    if extra:  # the base variant keeps its old cache key
        h.update(repr(sorted(extra.items())).encode())
    out = BUILD_ROOT / h.hexdigest()[:16]
    exe = out / "Vmatch_top_tb"
    with build_lock(out):  # another process may be building the same harness
        if not exe.is_file():
            _verilate(out, sources, limit_max, ways, extra)
    return exe


def _verilate(
    out: Path, sources: list[Path], limit_max: int, ways: int, extra: dict[str, int] | None = None
) -> None:
    out.mkdir(parents=True, exist_ok=True)
    verilate(
        out,
        "Vmatch_top_tb",
        [*sources, HARNESS],
        parameters=[("LimitMax", limit_max), ("P", ways), *(extra or {}).items()],
        what="match_top",
    )


def verilator_command(
    out: Path,
    exe_name: str,
    files: Iterable[Path],
    parameters: Iterable[tuple[str, object]] = (),
    flags: Sequence[str] = (),
    top: str = "match_top",
    cflags: Sequence[str] = (),
) -> list[str]:
    """The Verilator command line of a C++ harness of ``top`` (``match_top``).

    One for both harnesses (this module's and fault_injection/simulator.py's),
    so they are built with the same optimisation and X handling: ``flags``
    (e.g. ``--assert``) go after ``-O3``, ``parameters`` become ``-G``
    overrides in their order, ``files`` (control files, RTL, the harness
    .cpp) come last, the executable is ``out / exe_name``, and the folder of
    :data:`STIMULUS_HEADER` is on the C++ include path, with ``cflags``
    (e.g. ``-DSQ_W=128``) after it.  frontend_top's harness
    (dut/frontend/dv/frontend_harness.py) is built by the same command.
    """
    return [
        str(verilator_executable()),
        "--cc",
        "--exe",
        "--build",
        "-O3",
        *flags,
        "--x-assign",
        "fast",
        "--x-initial",
        "fast",
        *PARAM_CHECK_ARGS,
        "--top-module",
        top,
        *(f"-G{k}={v}" for k, v in parameters),
        "-Mdir",
        str(out),
        "-o",
        exe_name,
        "-j",
        str(os.cpu_count() or 2),
        "-CFLAGS",
        "-O2",
        "-CFLAGS",
        f"-I{STIMULUS_DIR}",
        *(a for c in cflags for a in ("-CFLAGS", c)),
        *map(str, files),
    ]


def verilate(
    out: Path,
    exe_name: str,
    files: Iterable[Path],
    parameters: Iterable[tuple[str, object]] = (),
    flags: Sequence[str] = (),
    what: str = "match_top",
    cflags: Sequence[str] = (),
    top: str = "match_top",
) -> None:
    """Build :func:`verilator_command`'s harness; a failed build raises with its last lines.

    ``what`` names the build in the message ("Verilator build of WHAT failed").
    """
    cmd = verilator_command(out, exe_name, files, parameters, flags, top, cflags)
    r = subprocess.run(cmd, env=verilator_env(), capture_output=True, text=True, check=False)
    if r.returncode != 0 or not (out / exe_name).is_file():
        tail = (r.stderr or r.stdout).strip().splitlines()[-20:]
        raise SiftqualError(f"Verilator build of {what} failed:\n" + "\n".join(tail))


def run(exe: Path, stim: Stimulus, work: Path, max_cycles: int = 4_000_000_000) -> HarnessResult:
    """Run the harness on ``stim``; results parsed."""
    work.mkdir(parents=True, exist_ok=True)
    sp, rp = work / "stimulus.bin", work / "result.bin"
    stim.write(sp)
    r = subprocess.run(
        [str(exe), str(sp), str(rp), str(max_cycles)], capture_output=True, text=True, check=False
    )
    if r.returncode not in (0, 3):
        raise SiftqualError(f"harness failed ({r.returncode}): {r.stderr.strip()[-500:]}")
    return parse_result(rp.read_bytes())


def parse_result(data: bytes) -> HarnessResult:
    """Decode a result file."""
    if data[:8] != b"SQRES001":
        raise SiftqualError("not a harness result file")
    packets: list[bytes] = []
    sofs: list[int] = []
    ends: list[int] = []
    regs: dict[int, int] = {}
    total, timed_out = 0, False
    i = 8
    while i < len(data):
        tag = data[i : i + 1]
        i += 1
        if tag == b"P":
            (n,) = struct.unpack_from("<I", data, i)
            packets.append(data[i + 4 : i + 4 + n])
            i += 4 + n
        elif tag in (b"S", b"E", b"T", b"X"):
            (v,) = struct.unpack_from("<Q", data, i)
            i += 8
            {b"S": sofs, b"E": ends}.get(tag, []).append(v)
            if tag == b"T":
                total = v
            elif tag == b"X":
                timed_out = v != 0
        elif tag == b"R":
            addr, v = struct.unpack_from("<BI", data, i)
            regs[addr] = v
            i += 5
        else:
            raise SiftqualError(f"corrupt harness result at byte {i - 1}")
    return HarnessResult(packets, sofs, ends, regs, total, timed_out)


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
