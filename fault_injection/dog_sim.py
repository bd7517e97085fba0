"""Build and drive the pyramid's fault-injection harness (harness/fi_dog_tb.cpp).

The front end's scheme (frontend_sim.py, REQ-FI-3) on ``dog_pyramid``: one
Verilator build per shape (W, H) with exactly the enumerated sites public
(:meth:`SiteTable.vlt`, plus the ring's write-slot port, which the access
trace needs), cached under build/fault_injection/sim-dog/ by a hash of the
RTL, the harness, the site table and the Verilator version; after the build a
check finds the sites a flip cannot reach, served by a second build with them
writable.  ``golden`` once per campaign, ``inject`` once per batch of faults,
each batch one process that forks a child per fault.

The build leaves out every assertion of the RTL (``--no-assert``) and defines
``SIFTQUAL_FI``, which leaves out dog_vpass's own checks: an upset of a tail
counter may well break ReadOverlap_A, and REQ-FI-4 makes only a bound
illegal-FSM-encoding checker a crash (the pyramid has no FSM), so a crash is
the child dying on a signal or exiting.
"""

from __future__ import annotations

import hashlib
import os
import struct
import subprocess
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from siftqual.dut.match.dv.match_harness import verilate
from siftqual.fault_injection.frontend_sim import _sites_file
from siftqual.fault_injection.simulator import Binary, FaultLine
from siftqual.fault_injection.sites import SiteTable
from siftqual.ground import sources as manifest
from siftqual.ground.cocotb_build import build_lock
from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT
from siftqual.ground.toolchain import verilator_version

#: The harness's core file (fault_injection/harness/fi_dog.core).
CORE = "siftqual:fi:dog"
(HARNESS,) = manifest.cpp_sources(CORE)
BUILD_ROOT = REPO_ROOT / "build" / "fault_injection" / "sim-dog"
#: Golden checkpoint interval in cycles (REQ-FI-5 (a)).
CHECKPOINT_INTERVAL = 2048
#: Verilator flags of the build (part of its cache key).
FLAGS = ("--no-assert", "-DSIFTQUAL_FI")
#: Layer streams: stream s = 6k + i carries G[k][i] and, for i >= 1, D[k][i-1].
N_OCTAVES, N_GAUSS = 4, 6
N_STREAMS = N_OCTAVES * N_GAUSS


def build(table: SiteTable, writable: frozenset[str] = frozenset()) -> Binary:
    """The pyramid's fault-injection harness for ``table``'s shape (REQ-FI-3)."""
    if table.top != "dog_pyramid":
        raise SiftqualError(f"the pyramid harness needs dog_pyramid's sites, not {table.top}'s")
    h = hashlib.sha256()
    h.update(manifest.digest(CORE).encode())
    h.update(table.to_json().encode() + repr(verilator_version()).encode())
    h.update(repr(sorted(writable)).encode() + repr(FLAGS).encode())
    w, hh = table.parameters["W"], table.parameters["H"]
    out = BUILD_ROOT / f"{w}x{hh}-{h.hexdigest()[:16]}"
    exe = out / "fi_dog_tb"
    sites_file = out / "sites.txt"
    lost_file = out / "unreachable.txt"
    with build_lock(out):
        if not exe.is_file() or not lost_file.is_file():
            out.mkdir(parents=True, exist_ok=True)
            sites_file.write_text(_sites_file(table))
            # The access trace reads which slot a ring writes (dog_ring's
            # wslot_i), a port the generic RAM rule does not name.
            vlt = table.vlt(writable) + 'public_flat_rd -module "dog_ring" -var "wslot_i"\n'
            (out / "sites.vlt").write_text(vlt)
            verilate(
                out,
                exe.name,
                [out / "sites.vlt", *manifest.sources(CORE), HARNESS],
                parameters=table.parameters.items(),
                flags=list(FLAGS),
                what="the pyramid's fault-injection harness",
                cflags=[f"-DSQ_W={w}", f"-DSQ_H={hh}"],
                top="dog_pyramid",
            )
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


def _unreachable(exe: Path, sites_file: Path) -> frozenset[str]:
    from siftqual.dut.dog.dv.dog_harness import Stimulus

    stim = sites_file.parent / "check-stimulus.bin"
    Stimulus().write(stim)
    r = subprocess.run(
        [str(exe), "check", str(stim), str(sites_file)], capture_output=True, text=True, check=False
    )
    if r.returncode != 0:
        raise SiftqualError(f"fault-site check failed: {r.stderr.strip()[-400:]}")
    return frozenset(line.split()[1] for line in r.stdout.splitlines() if line.startswith("U "))


_ACCESS = np.dtype([("key", "<u8"), ("site", "<u4"), ("word", "<u4")])
_HEADER = 12
#: u64 fields of a checkpoint: cycle, hash, hash without the RAMs, err_sof_o
#: pulses so far, then the beats of each of the 24 streams so far.
CHECKPOINT_FIELDS = 4 + N_STREAMS


@dataclass
class DogGolden:
    """The fault-free run of a pyramid workload (what Python needs of it)."""

    cycles: int
    final_hash: int
    interval: int
    #: every RAM access: key = posedge << 1 | is_write; site = the slot's site
    #: index for a write, the site index of the ring's first slot for a read
    #: (the slots of a ring share the read port)
    accesses: np.ndarray
    checkpoints: np.ndarray  #: (n, CHECKPOINT_FIELDS) u64
    errs: list[int]  #: cycles err_sof_o was high
    sofs: list[int]  #: cycle of every input frame's first pixel
    lasts: list[int]  #: and of its last
    frames_file: Path | None = None  #: the layer frames, dog_tb.cpp's format

    @classmethod
    def read(cls, path: Path, frames_file: Path | None = None) -> DogGolden:
        data = path.read_bytes()
        if data[:8] != b"SQFIDG01":
            raise SiftqualError(f"{path}: not a pyramid golden file")
        hdr = struct.unpack_from(f"<{_HEADER}Q", data, 8)
        cycles, fhash, interval, _, n_acc, n_cp, n_err, n_sof = hdr[:8]
        i = 8 + 8 * _HEADER
        acc = np.frombuffer(data, _ACCESS, n_acc, i)
        i += 16 * n_acc
        cps = np.frombuffer(data, "<u8", CHECKPOINT_FIELDS * n_cp, i).reshape(-1, CHECKPOINT_FIELDS)
        i += 8 * CHECKPOINT_FIELDS * n_cp
        errs = np.frombuffer(data, "<u8", n_err, i).tolist()
        i += 8 * n_err
        sofs = np.frombuffer(data, "<u8", n_sof, i).tolist()
        i += 8 * n_sof
        lasts = np.frombuffer(data, "<u8", n_sof, i).tolist()
        return cls(cycles, fhash, interval, acc, cps, errs, sofs, lasts, frames_file)


def run_golden(
    binary: Binary, stimulus: Path, out: Path, interval: int = CHECKPOINT_INTERVAL
) -> DogGolden:
    """Run the workload fault-free; the golden file goes to ``out``, its layer
    frames (dog_harness.parse_result reads them) beside it as ``.frames``."""
    frames = out.with_suffix(".frames")
    cmd = [str(binary.exe), "golden", str(stimulus), str(binary.sites_file), str(out)]
    cmd += [str(interval), str(frames)]
    r = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if r.returncode != 0:
        raise SiftqualError(f"pyramid golden run failed: {r.stderr.strip()[-400:]}")
    return DogGolden.read(out, frames)


@dataclass(frozen=True)
class LayerDiff:
    """One layer stream's frame of a faulty run against the golden run's."""

    frame: int  #: the golden frame's index (its time slot)
    stream: int  #: 6k + i: G[k][i], with D[k][i-1] for i >= 1
    lost: int = 0  #: the golden frame has no partner
    extra: int = 0  #: frames beyond the first in its slot
    cut: int = 0  #: its partner is shorter than W_k*H_k
    order: int = 0  #: values out of raster order in the slot (dropped)
    gauss: int = 0  #: differing G values (a missing one counts)
    dog: int = 0  #: differing D values

    @property
    def octave(self) -> int:
        return self.stream // N_GAUSS

    @property
    def layer(self) -> int:
        return self.stream % N_GAUSS

    @property
    def structural(self) -> bool:
        """The frame is not a complete frame in raster order."""
        return bool(self.lost or self.extra or self.cut or self.order)

    @classmethod
    def parse(cls, text: str) -> LayerDiff:
        return cls(*(int(x) for x in text.split(".")))


@dataclass(frozen=True)
class DogRaw:
    """What the pyramid harness reports of one injection (dog_classify.py judges)."""

    fault_id: int
    status: str  #: done | hang | crash:SIG | exit:CODE
    cycles: int
    out_eq: bool = False  #: every layer frame and err_sof_o pulse equals the golden run's
    state_eq: bool = False
    early: bool = False  #: decided before the end (REQ-FI-5)
    marks: int = 0  #: input frames err_sof_o marked abandoned (bit j), beyond the golden's
    err_missing: int = 0  #: golden err_sof_o pulses the run lacks
    diffs: tuple[LayerDiff, ...] = ()
    #: DoG values of the complete frames whose D differs: (frame, k, i) -> D[k][i-1]
    dog: dict[tuple[int, int, int], np.ndarray] = field(default_factory=dict, compare=False)

    @property
    def registers(self) -> tuple[int, ...]:
        """The store's register field: the pyramid has no status register."""
        return ()

    @property
    def regs_eq(self) -> bool:
        return True

    @classmethod
    def parse(cls, line: str) -> DogRaw:
        f = line.split()
        if len(f) < 4 or f[0] != "R":
            raise SiftqualError(f"unexpected pyramid harness output: {line[:80]!r}")
        fid, status, cycles = int(f[1]), f[2], int(f[3])
        if status != "done":
            return cls(fid, status, cycles)
        if len(f) != 11:
            raise SiftqualError(f"malformed pyramid harness result: {line[:80]!r}")
        v = [int(x) for x in f[4:10]]
        diffs = () if f[10] == "-" else tuple(LayerDiff.parse(x) for x in f[10].split(","))
        return cls(fid, status, cycles, v[0] == 1, v[1] == 1, v[2] == 1, v[3], v[4], diffs)


def read_dog_file(path: Path) -> dict[tuple[int, int, int], np.ndarray]:
    """The harness's DoG difference file: (frame, k, i) -> D[k][i-1] values."""
    data = path.read_bytes()
    out: dict[tuple[int, int, int], np.ndarray] = {}
    i = 0
    while i < len(data):
        j, k, layer, _, n = struct.unpack_from("<BBBBI", data, i)
        i += 8
        out[(j, k, layer)] = np.frombuffer(data, "<i2", n, i).astype(np.int16)
        i += 2 * n
    return out


def inject(
    binary: Binary,
    stimulus: Path,
    golden_file: Path,
    faults: Sequence[FaultLine],
    work: Path,
    max_cycles: int,
    converge: bool = True,
) -> Iterator[DogRaw]:
    """Run ``faults`` in one harness process; results as each completes."""
    work.mkdir(parents=True, exist_ok=True)
    ordered = sorted(faults, key=lambda f: (f.cycle, f.fault_id))
    ff = work / f"dog-faults-{os.getpid()}-{ordered[0].fault_id if ordered else 0}.txt"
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
            str(work),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        for line in proc.stdout:
            if not line.startswith("R "):
                continue
            raw = DogRaw.parse(line)
            if line.split()[9:10] == ["1"]:
                df = work / f"dd-{raw.fault_id}.bin"
                raw.dog.update(read_dog_file(df))
                df.unlink()
            yield raw
        proc.wait()
        if proc.returncode != 0:
            err = proc.stderr.read() if proc.stderr else ""
            raise SiftqualError(
                f"pyramid injection harness failed ({proc.returncode}): {err.strip()[-400:]}"
            )
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        ff.unlink(missing_ok=True)
