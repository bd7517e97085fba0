"""The Python side of every block's plain Verilator C++ harness: build, run, read.

A block with a C++ harness (``dut/<block>/dv/harness/``, its core
``siftqual:<block>:harness``) replays a stimulus file and writes a result
file, both in formats its ``*_tb.cpp`` documents, so long runs have no Python
in the simulation loop.  What differs between the blocks is only those two
formats; the rest is here, once:

* :func:`verilator_command` / :func:`verilate`: the one Verilator command line
  of every harness (the blocks' and fault_injection's), so they are all
  built with the same optimisation and X handling;
* :func:`cached_build`: the binary built once per key under ``build/harness/``
  (a hash of the harness core's files, the caller's key and the Verilator
  version), under a lock, since pytest workers may build one shape at once;
  :func:`sized_build` for the frame harnesses, sized by the frame;
* :func:`run`: the binary as a child that dies with its parent, with a
  cycle limit (the watchdog: exit 3 is a run that hit it, not a failure);
* :class:`OpFile` and :class:`Records`: a stimulus file (magic, header, op
  records, a 0 byte) and a cursor over a result file's tagged records;
  :class:`PixelStimulus`: the stimulus of the pixel-stream blocks' harnesses
  (bayer_demosaic, dog_pyramid), the same ops in both.
"""

from __future__ import annotations

import functools
import hashlib
import os
import struct
import subprocess
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from siftqual.ground.cocotb_build import build_lock
from siftqual.ground.errors import SiftqualError
from siftqual.ground.lifeline import die_with_parent
from siftqual.ground.paths import REPO_ROOT
from siftqual.ground.sources import cpp_sources, digest, include_dirs, sources
from siftqual.ground.toolchain import (
    PARAM_CHECK_ARGS,
    verilator_env,
    verilator_executable,
    verilator_version,
)

BUILD_ROOT = REPO_ROOT / "build" / "harness"
#: The core whose include files (sq_stimulus.h, the stimulus replay of match_top's
#: harness and fault_injection/harness/fi_tb.cpp) every harness build has on its
#: C++ include path; found through the core's dependencies, wherever the header lives.
STIMULUS_CORE = "siftqual:match:harness"
#: Exit status of a harness that stopped at its cycle limit (a result is still written).
TIMED_OUT = 3


@functools.cache
def stimulus_dir() -> Path:
    """The folder of sq_stimulus.h (the include folder of :data:`STIMULUS_CORE`)."""
    (folder,) = include_dirs(STIMULUS_CORE)
    return folder


def verilator_command(
    out: Path,
    exe_name: str,
    files: Iterable[Path],
    parameters: Iterable[tuple[str, object]] = (),
    flags: Sequence[str] = (),
    top: str = "match_top",
    cflags: Sequence[str] = (),
) -> list[str]:
    """The Verilator command line of a C++ harness of ``top``.

    ``flags`` (e.g. ``--assert``) go after ``-O3``, ``parameters`` become
    ``-G`` overrides in their order, ``files`` (control files, RTL, the
    harness .cpp) come last, the executable is ``out / exe_name``, and
    :func:`stimulus_dir` is on the C++ include path, with ``cflags`` (e.g.
    ``-DSQ_W=128``) after it.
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
        # -O2 for the model's per-cycle code and the runtime, not for its cold code
        # (OPT_SLOW: the symbol table, the constructors, the settle region, run once):
        # GCC's optimiser needs minutes to an hour on a large model's one-function
        # symbol-table constructor, which -O0 compiles in seconds.
        "-MAKEFLAGS",
        "OPT_FAST=-O2",
        "-MAKEFLAGS",
        "OPT_GLOBAL=-O2",
        "-CFLAGS",
        f"-I{stimulus_dir()}",
        *(a for c in cflags for a in ("-CFLAGS", c)),
        *map(str, files),
    ]


def verilate(out: Path, exe_name: str, files: Iterable[Path], **command: Any) -> None:
    """Build :func:`verilator_command`'s harness (``command``: its keyword arguments, and
    ``what``, the build's name in the message "Verilator build of WHAT failed"); a
    failed build raises with its last lines."""
    what = command.pop("what", "match_top")
    cmd = verilator_command(out, exe_name, files, **command)
    r = subprocess.run(cmd, env=verilator_env(), capture_output=True, text=True, check=False)
    if r.returncode != 0 or not (out / exe_name).is_file():
        tail = (r.stderr or r.stdout).strip().splitlines()[-20:]
        raise SiftqualError(f"Verilator build of {what} failed:\n" + "\n".join(tail))


def cached_build(
    harness_core: str,
    top_core: str,
    top: str,
    key: str,
    parameters: Sequence[tuple[str, object]],
    prefix: str = "",
    flags: Sequence[str] = (),
    cflags: Sequence[str] = (),
    what: str | None = None,
    extra: str = "",
) -> Path:
    """The harness binary ``V<top>_tb`` of ``top_core``'s RTL and ``harness_core``'s C++,
    built once under ``build/harness/<prefix><hash>`` and returned.

    The hash covers every file of the harness core (its RTL dependencies too),
    ``key`` (what else shapes the build: the parameters' values), the
    Verilator version and ``extra`` (hashed last, so that a key without it
    keeps its old cache folder), so a change of any of them builds anew.
    """
    (cpp,) = cpp_sources(harness_core)
    h = hashlib.sha256()
    h.update(digest(harness_core).encode())
    h.update(f"{key}/{verilator_version()}{extra}".encode())
    out = BUILD_ROOT / f"{prefix}{h.hexdigest()[:16]}"
    exe = out / f"V{top}_tb"
    with build_lock(out):  # another process may be building the same harness
        if not exe.is_file():
            out.mkdir(parents=True, exist_ok=True)
            verilate(
                out,
                exe.name,
                [*sources(top_core), cpp],
                parameters=parameters,
                flags=flags,
                what=what or top,
                cflags=cflags,
                top=top,
            )
    return exe


def sized_build(
    harness_core: str,
    top_core: str,
    top: str,
    width: int,
    height: int,
    prefix: str,
    flags: Sequence[str] = (),
    parameters: Sequence[tuple[str, object]] = (),
) -> Path:
    """:func:`cached_build` of a frame harness for a ``width`` x ``height`` build: the top's
    ``W`` and ``H`` (then ``parameters``), the C++ sized by ``SQ_W`` and ``SQ_H``, the
    key ``WxH[/value...]``."""
    key = "/".join([f"{width}x{height}", *(str(v) for _, v in parameters)])
    return cached_build(
        harness_core,
        top_core,
        top,
        key,
        [("W", width), ("H", height), *parameters],
        prefix=prefix,
        flags=flags,
        cflags=[f"-DSQ_W={width}", f"-DSQ_H={height}"],
    )


class OpFile:
    """A harness stimulus: :attr:`MAGIC`, :meth:`header`, the op records in order, a 0 byte.

    A block's ``Stimulus`` dataclass holds ``ops`` (the packed op records) and
    its header fields, and adds one method per op code of its format.
    """

    #: The format's 8-byte magic (its version is in it).
    MAGIC: ClassVar[bytes] = b""
    ops: list[bytes]

    def header(self) -> bytes:
        """The fields after the magic (a seed, the configuration registers)."""
        return b""

    def op(self, code: int, fmt: str = "", *values: Any, payload: bytes = b"") -> None:
        """Append op ``code`` with ``values`` packed little-endian by ``fmt``, then ``payload``."""
        self.ops.append(struct.pack(f"<B{fmt}", code, *values) + payload)

    def write(self, path: Path) -> None:
        """The stimulus file the harness replays."""
        with open(path, "wb") as f:
            f.write(self.MAGIC + self.header())
            f.writelines(self.ops)
            f.write(b"\x00")


@dataclass
class PixelStimulus(OpFile):
    """Ops of a pixel-stream harness run, in order, after the idle draws' ``seed``
    (a block's ``Stimulus`` names its :attr:`~OpFile.MAGIC` and adds its own ops)."""

    seed: int = 1
    ops: list[bytes] = field(default_factory=list)

    def header(self) -> bytes:
        return struct.pack("<I", self.seed)

    def frame(self, pixels: np.ndarray, idle_percent: int = 0) -> None:
        """A frame's pixels in raster order (fewer than W*H cut it), idle cycles drawn
        with ``idle_percent`` before each after the first."""
        data = np.ascontiguousarray(pixels, np.uint8).tobytes()
        self.op(1, "BI", idle_percent, len(data), payload=data)

    def idle(self, cycles: int) -> None:
        """``cycles`` clock periods without a pixel."""
        self.op(2, "I", cycles)


class EthOps(OpFile):
    """The Ethernet-stream ops of sq_tb.h's ``EthOp`` (codes 1 to 4), which the front
    end's and the whole pipeline's harnesses replay alike (``EthReplay``)."""

    def frame(self, eth: bytes, mac_error: bool = False) -> None:
        """One Ethernet frame, at one byte per clock while the receiver is ready."""
        self.op(1, "BI", int(mac_error), len(eth), payload=bytes(eth))

    def idle(self, cycles: int) -> None:
        self.op(2, "I", cycles)

    def eos(self) -> None:
        """The end-of-stream strobe (REQ-RX-17)."""
        self.op(3)

    def reset(self, cycles: int = 4) -> None:
        self.op(4, "I", cycles)


def run(
    exe: Path,
    stim: OpFile,
    work: Path,
    max_cycles: int,
    what: str = "harness",
    lifeline: bool = True,
) -> bytes:
    """Run harness ``exe`` on ``stim`` in ``work`` for at most ``max_cycles``; its result file.

    ``lifeline``: the child dies with this process (a killed test leaves no
    simulator behind).  A failure raises naming ``what`` and the child's last
    words; a run that hit the cycle limit is not one (its result says so).
    """
    work.mkdir(parents=True, exist_ok=True)
    sp, rp = work / "stimulus.bin", work / "result.bin"
    stim.write(sp)
    r = subprocess.run(
        [str(exe), str(sp), str(rp), str(max_cycles)],
        capture_output=True,
        text=True,
        check=False,
        preexec_fn=die_with_parent if lifeline else None,
    )
    if r.returncode not in (0, TIMED_OUT):
        raise SiftqualError(f"{what} failed ({r.returncode}): {r.stderr.strip()[-500:]}")
    return rp.read_bytes()


class Records:
    """A cursor over a harness result file: an 8-byte magic, a header, tagged records.

    A block's ``parse_result`` reads its header with :meth:`unpack`, then loops
    over :meth:`tags` and reads each record's fields; an unknown tag is
    :meth:`corrupt`.  The records every harness writes, ``T`` (the cycles run)
    and ``X`` (the cycle limit hit), are read here: :attr:`total_cycles` and
    :attr:`timed_out`.  Errors name ``what`` ("not a WHAT result file").
    """

    def __init__(self, data: bytes, magic: bytes, what: str = "harness") -> None:
        if data[:8] != magic:
            raise SiftqualError(f"not a {what} result file")
        self.data, self.what, self.i = data, what, 8
        self.total_cycles = 0
        self.timed_out = False

    def unpack(self, fmt: str) -> tuple[Any, ...]:
        """The next fields, ``fmt`` little-endian."""
        values = struct.unpack_from(f"<{fmt}", self.data, self.i)
        self.i += struct.calcsize(f"<{fmt}")
        return values

    def u32(self) -> int:
        """The next u32."""
        return int(self.unpack("I")[0])

    def u64(self) -> int:
        """The next u64."""
        return int(self.unpack("Q")[0])

    def raw(self, n: int) -> bytes:
        """The next ``n`` bytes (fewer at the end of a cut file)."""
        out = self.data[self.i : self.i + n]
        self.i += n
        return out

    def array(self, dtype: Any, n: int) -> np.ndarray:
        """The next ``n`` items of ``dtype`` (a read-only view of the file's bytes)."""
        dt = np.dtype(dtype)
        out = np.frombuffer(self.data, dt, n, self.i)
        self.i += n * dt.itemsize
        return out

    def counted(self, dtype: Any = "<u4") -> np.ndarray:
        """A u32 count, then that many items of ``dtype``, as int64."""
        return self.array(dtype, self.u32()).astype(np.int64)

    def tags(self) -> Iterator[bytes]:
        """Each record's one-byte tag, until the end of the file (``T`` and ``X`` read
        here, not given)."""
        while self.i < len(self.data):
            self.i += 1
            tag = self.data[self.i - 1 : self.i]
            if tag == b"T":
                self.total_cycles = self.u64()
            elif tag == b"X":
                self.timed_out = self.u64() != 0
            else:
                yield tag

    def corrupt(self) -> SiftqualError:
        """The error of an unknown tag (raise it): where the record began."""
        return SiftqualError(f"corrupt {self.what} result at byte {self.i - 1}")
