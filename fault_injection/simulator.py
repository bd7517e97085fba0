"""Build and drive the fault-injection harness (fault_injection/harness/fi_tb.cpp).

One Verilator build per variant and shape, with exactly the enumerated fault
sites writable (:meth:`SiteTable.vlt`) and the illegal-state checkers of
fault_injection/harness/fi_checks.sv bound in; cached under
build/fault_injection/sim/ by a hash of the RTL, the harness (with the
stimulus header it includes, dut/match/dv/harness/sq_stimulus.h), the site
table and the Verilator version.  The golden run and the injections are separate
calls of one binary: ``golden`` once per campaign, ``inject`` once per batch
of faults, each batch one process that forks a child per fault.
"""

from __future__ import annotations

import hashlib
import os
import struct
import subprocess
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from siftqual.dut.match.dv.match_harness import verilate
from siftqual.fault_injection.sites import SiteTable
from siftqual.ground import sources as manifest
from siftqual.ground.cocotb_build import build_lock
from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT
from siftqual.ground.regmap import REG
from siftqual.ground.toolchain import verilator_version

#: The harness's core file (fault_injection/harness/fi.core): match_top, the
#: checks beside it, fi_tb.cpp and the stimulus replay it includes.
CORE = "siftqual:fi:harness"
(HARNESS,) = manifest.cpp_sources(CORE)
BUILD_ROOT = REPO_ROOT / "build" / "fault_injection" / "sim"
#: Registers that count corrections (dut/SPEC.md REQ-REG-1); their flops are
#: the sites marked ``correction_counter``.
CORRECTION_REGS = ("ECC_CORRECTED", "TMR_MISMATCH")
#: Golden checkpoint interval in cycles: the granularity of the convergence test.
CHECKPOINT_INTERVAL = 2048


@dataclass(frozen=True)
class Binary:
    """A built harness and the site table it was built for."""

    exe: Path
    sites_file: Path
    table: SiteTable
    #: Sites whose storage this build cannot reach (see :func:`build`).
    unreachable: frozenset[str] = frozenset()
    writable: frozenset[str] = frozenset()


def build(table: SiteTable, writable: frozenset[str] = frozenset()) -> Binary:
    """The fault-injection harness for ``table``'s variant and parameters.

    Every site is ``public_flat_rd`` except ``writable`` (``public_flat_rw``).
    After the build the harness checks which sites a flip reaches
    (fi_tb.cpp ``run_check``): a read-only site whose every name is a copy
    of a hidden temporary loses its flip.  Those come back as
    ``unreachable``; :func:`build_for` makes a second binary with them
    writable, used only for faults at those sites, because a writable
    wide register puts the logic behind it into Verilator's per-eval region
    and costs about three times the simulation speed.
    """
    h = hashlib.sha256()
    h.update(manifest.digest(CORE).encode())
    h.update(table.to_json().encode() + repr(verilator_version()).encode())
    h.update(repr(sorted(writable)).encode())
    out = BUILD_ROOT / f"{table.variant}-{h.hexdigest()[:16]}"
    exe = out / "fi_tb"
    sites_file = out / "sites.txt"
    lost_file = out / "unreachable.txt"
    with build_lock(out):
        if not exe.is_file() or not lost_file.is_file():
            out.mkdir(parents=True, exist_ok=True)
            sites_file.write_text(
                "".join(
                    " ".join(
                        [
                            s.path,
                            str(s.width),
                            str(s.depth),
                            "c" if s.correction_counter else "-",
                            *(a for a, _ in s.aliases),
                        ]
                    )
                    + "\n"
                    for s in table.sites
                )
            )
            (out / "sites.vlt").write_text(table.vlt(writable))
            _verilate(out, table)
            lost_file.write_text("".join(f"{p}\n" for p in sorted(_unreachable(exe, sites_file))))
    lost = frozenset(lost_file.read_text().split())
    return Binary(exe, sites_file, table, lost, writable)


def build_for(table: SiteTable, paths: set[str]) -> dict[str, Binary]:
    """Binaries that reach every site in ``paths``: site path -> binary."""
    fast = build(table)
    need = paths & fast.unreachable
    out = {p: fast for p in paths - need}
    if need:
        slow = build(table, fast.unreachable)
        if slow.unreachable:
            raise SiftqualError(
                f"fault sites a flip cannot reach: {', '.join(sorted(slow.unreachable))}"
            )
        out.update({p: slow for p in need})
    return out


def _verilate(out: Path, table: SiteTable) -> None:
    verilate(
        out,
        "fi_tb",
        [out / "sites.vlt", *manifest.sources(CORE), HARNESS],
        parameters=table.parameters.items(),
        # SIFTQUAL_FI leaves out the RTL's own assertions: an upset may break
        # them, and only the bound FSM checkers make a crash (REQ-FI-4).
        flags=["--assert", "-DSIFTQUAL_FI"],
        what="the fault-injection harness",
    )


def _unreachable(exe: Path, sites_file: Path) -> frozenset[str]:
    """Sites whose flip the model loses (their storage is a hidden temporary)."""
    from siftqual.dut.match.dv.match_harness import Stimulus

    stim = sites_file.parent / "check-stimulus.bin"
    Stimulus().write(stim)
    r = subprocess.run(
        [str(exe), "check", str(stim), str(sites_file)], capture_output=True, text=True, check=False
    )
    if r.returncode != 0:
        raise SiftqualError(f"fault-site check failed: {r.stderr.strip()[-400:]}")
    return frozenset(line.split()[1] for line in r.stdout.splitlines() if line.startswith("U "))


@dataclass
class Golden:
    """The fault-free run of a workload."""

    cycles: int
    final_hash: int
    interval: int
    out: np.ndarray  #: uint16 per output byte, bit 8 = tlast
    registers: list[int]  #: register dump 0x00, 0x04, ... after completion
    #: (cycle, hash, hash without correction counters, the same two without the
    #: traced RAMs, output bytes) every ``interval`` cycles
    checkpoints: np.ndarray
    #: every RAM access: key = posedge << 1 | is_write, site index, word
    accesses: np.ndarray

    @classmethod
    def read(cls, path: Path) -> Golden:
        data = path.read_bytes()
        if data[:8] != b"SQGOLD03":
            raise SiftqualError(f"{path}: not a golden file")
        cycles, fhash, interval, n_out, n_regs, n_cp, n_acc, _, _ = struct.unpack_from(
            "<9Q", data, 8
        )
        i = 80
        out = np.frombuffer(data, "<u2", n_out, i)
        i += 2 * n_out
        regs = list(struct.unpack_from(f"<{n_regs}I", data, i))
        i += 4 * n_regs
        cps = np.frombuffer(data, "<u8", 6 * n_cp, i).reshape(-1, 6)
        i += 48 * n_cp
        acc = np.frombuffer(
            data, np.dtype([("key", "<u8"), ("site", "<u4"), ("word", "<u4")]), n_acc, i
        )
        return cls(cycles, fhash, interval, out, regs, cps, acc)


def run_golden(
    binary: Binary, stimulus: Path, out: Path, interval: int = CHECKPOINT_INTERVAL
) -> Golden:
    """Run the workload fault-free; the golden file is written to ``out``."""
    r = subprocess.run(
        [str(binary.exe), "golden", str(stimulus), str(binary.sites_file), str(out), str(interval)],
        capture_output=True,
        text=True,
        check=False,
    )
    if r.returncode != 0:
        raise SiftqualError(f"golden run failed: {r.stderr.strip()[-400:]}")
    return Golden.read(out)


@dataclass(frozen=True)
class RawResult:
    """What the harness reports of one injection (classified in classify.py)."""

    fault_id: int
    status: str  #: done | hang | crash:SIG | exit:CODE
    cycles: int
    out_eq: bool
    regs_eq: bool
    state_eq: bool
    early: bool  #: ended at a checkpoint where the state rejoined the golden run's
    registers: tuple[int, ...]

    @classmethod
    def parse(cls, line: str) -> RawResult:
        f = line.split()
        if len(f) < 8 or f[0] != "R":
            raise SiftqualError(f"unexpected harness output: {line[:80]!r}")
        return cls(
            int(f[1]),
            f[2],
            int(f[3]),
            f[4] == "1",
            f[5] == "1",
            f[6] == "1",
            f[7] == "1",
            tuple(int(x) for x in f[8:]),
        )


@dataclass(frozen=True)
class FaultLine:
    """One fault in the harness's terms: site index, word, bits, cycle."""

    fault_id: int
    site: int
    word: int
    bits: tuple[int, ...]
    cycle: int


def inject(
    binary: Binary,
    stimulus: Path,
    golden_file: Path,
    faults: Sequence[FaultLine],
    work: Path,
    max_cycles: int,
    converge: bool = True,
) -> Iterator[RawResult]:
    """Run ``faults`` in one harness process; results as each completes."""
    work.mkdir(parents=True, exist_ok=True)
    ordered = sorted(faults, key=lambda f: (f.cycle, f.fault_id))
    ff = work / f"faults-{os.getpid()}-{ordered[0].fault_id if ordered else 0}.txt"
    ff.write_text(
        "".join(
            f"{f.fault_id} {f.site} {f.word} {','.join(map(str, f.bits))} {f.cycle}\n"
            for f in ordered
        )
    )
    proc = subprocess.Popen(
        [
            str(binary.exe),
            "inject",
            str(stimulus),
            str(binary.sites_file),
            str(golden_file),
            str(ff),
            str(max_cycles),
            "1" if converge else "0",
            ",".join(str(REG[r] // 4) for r in CORRECTION_REGS) or "-",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        for line in proc.stdout:
            if line.startswith("R "):
                yield RawResult.parse(line)
        proc.wait()
        if proc.returncode != 0:
            err = proc.stderr.read() if proc.stderr else ""
            raise SiftqualError(
                f"injection harness failed ({proc.returncode}): {err.strip()[-400:]}"
            )
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        ff.unlink(missing_ok=True)
