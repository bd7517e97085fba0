"""Build and drive a block's fault-injection harness (fault_injection/harness/, REQ-FI-3).

Every block's harness is one Verilator build per site table (the block's top,
variant and parameters) with exactly the enumerated fault sites public
(:meth:`SiteTable.vlt`, read-only: a flip writes the storage through the
symbol table and runs the settle region), cached under
build/fault_injection/sim/ by a hash of the harness core's sources, the site
table, the Verilator version and the build's flags.  After a build the
harness's ``check`` finds the sites whose storage Verilator hides in a
temporary, which a second build makes writable; it serves only the faults at
those sites, because a writable wide register puts the logic behind it into
Verilator's per-eval region (about three times slower).

Every harness has the same three command lines: ``check STIM SITES``,
``golden STIM SITES GOLDEN INTERVAL [...]`` once per campaign and ``inject
STIM SITES GOLDEN FAULTS MAX_CYCLES CONVERGE [...]`` once per batch of faults,
one process that replays the workload and forks a child per fault, each
result a line ``R <id> <status> <cycles> ...``.  What a block's lines add and
what its files hold is its plugin's (fault_injection/blocks/).
"""

from __future__ import annotations

import hashlib
import os
import subprocess
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from siftqual.dut.match.dv.match_harness import verilate
from siftqual.fault_injection.plugin import CampaignPlugin, Golden, Raw
from siftqual.fault_injection.sites import SiteTable
from siftqual.ground import sources as manifest
from siftqual.ground.cocotb_build import build_lock
from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT
from siftqual.ground.toolchain import verilator_version

BUILD_ROOT = REPO_ROOT / "build" / "fault_injection" / "sim"
#: Golden checkpoint interval in cycles: the granularity of the convergence test
#: (REQ-FI-5 (a)).
CHECKPOINT_INTERVAL = 2048
#: One RAM access of a golden run's trace: key = posedge << 1 | is_write.
ACCESS = np.dtype([("key", "<u8"), ("site", "<u4"), ("word", "<u4")])


@dataclass(frozen=True)
class Binary:
    """A built harness and the site table it was built for."""

    exe: Path
    sites_file: Path
    table: SiteTable
    #: Sites whose storage this build cannot reach (see :func:`build`).
    unreachable: frozenset[str] = frozenset()
    writable: frozenset[str] = frozenset()


@dataclass(frozen=True)
class FaultLine:
    """One fault in the harness's terms: site index, word, bits, cycle."""

    fault_id: int
    site: int
    word: int
    bits: tuple[int, ...]
    cycle: int


def _sites_file(plugin: CampaignPlugin, table: SiteTable) -> str:
    """The harness's sites file: path, width, depth, the plugin's flag, aliases."""
    return "".join(
        " ".join(
            [s.path, str(s.width), str(s.depth), plugin.site_flag(s), *(a for a, _ in s.aliases)]
        )
        + "\n"
        for s in table.sites
    )


def build(
    plugin: CampaignPlugin, table: SiteTable, writable: frozenset[str] = frozenset()
) -> Binary:
    """The block's harness for ``table``: every site ``public_flat_rd`` except
    ``writable`` (``public_flat_rw``).  The sites a flip cannot reach in this
    build come back as ``unreachable`` (the harness's ``check``)."""
    block = plugin.block
    if table.top != block.top:
        raise SiftqualError(f"{block.name}'s harness needs {block.top}'s sites, not {table.top}'s")
    core = plugin.HARNESS_CORE
    cflags = plugin.cflags(table.parameters)
    vlt = table.vlt(writable) + plugin.EXTRA_VLT
    h = hashlib.sha256()
    h.update(manifest.digest(core).encode())
    h.update(table.to_json().encode() + repr(verilator_version()).encode())
    h.update(repr((sorted(writable), plugin.VERILATOR_FLAGS, cflags, vlt)).encode())
    out = BUILD_ROOT / f"{block.name}-{table.variant}-{h.hexdigest()[:16]}"
    exe, sites_file, lost_file = out / "fi_tb", out / "sites.txt", out / "unreachable.txt"
    with build_lock(out):
        if not exe.is_file() or not lost_file.is_file():
            out.mkdir(parents=True, exist_ok=True)
            sites_file.write_text(_sites_file(plugin, table))
            (out / "sites.vlt").write_text(vlt)
            verilate(
                out,
                exe.name,
                [out / "sites.vlt", *manifest.sources(core), *manifest.cpp_sources(core)],
                parameters=table.parameters.items(),
                flags=list(plugin.VERILATOR_FLAGS),
                what=f"{block.name}'s fault-injection harness",
                cflags=cflags,
                top=block.top,
            )
            lost = _unreachable(plugin, exe, sites_file)
            lost_file.write_text("".join(f"{p}\n" for p in sorted(lost)))
    return Binary(exe, sites_file, table, frozenset(lost_file.read_text().split()), writable)


def build_for(plugin: CampaignPlugin, table: SiteTable, paths: set[str]) -> dict[str, Binary]:
    """Binaries that reach every site in ``paths``: site path -> binary.  The
    writable build is made only when a site of ``paths`` needs it."""
    fast = build(plugin, table)
    need = paths & fast.unreachable
    out = {p: fast for p in paths - need}
    if need:
        slow = build(plugin, table, fast.unreachable)
        if slow.unreachable:
            raise SiftqualError(
                f"fault sites a flip cannot reach: {', '.join(sorted(slow.unreachable))}"
            )
        out.update({p: slow for p in need})
    return out


def _unreachable(plugin: CampaignPlugin, exe: Path, sites_file: Path) -> frozenset[str]:
    """Sites whose flip the model loses (their storage is a hidden temporary)."""
    stim = sites_file.parent / "check-stimulus.bin"
    plugin.check_stimulus().write(stim)
    r = subprocess.run(
        [str(exe), "check", str(stim), str(sites_file)], capture_output=True, text=True, check=False
    )
    if r.returncode != 0:
        raise SiftqualError(f"fault-site check failed: {r.stderr.strip()[-400:]}")
    return frozenset(line.split()[1] for line in r.stdout.splitlines() if line.startswith("U "))


def run_golden(
    plugin: CampaignPlugin,
    binary: Binary,
    stimulus: Path,
    out: Path,
    interval: int = CHECKPOINT_INTERVAL,
    extra: Sequence[str] = (),
) -> Golden:
    """Run the workload fault-free; the golden file goes to ``out`` (with the files
    the plugin's ``golden_args`` name beside it, and ``extra`` arguments)."""
    cmd = [str(binary.exe), "golden", str(stimulus), str(binary.sites_file), str(out)]
    cmd += [str(interval), *plugin.golden_args(out), *extra]
    r = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if r.returncode != 0:
        raise SiftqualError(f"{plugin.block.name}'s golden run failed: {r.stderr.strip()[-400:]}")
    return plugin.read_golden(out)


def inject(
    plugin: CampaignPlugin,
    binary: Binary,
    stimulus: Path,
    golden_file: Path,
    faults: Sequence[FaultLine],
    work: Path,
    max_cycles: int,
    converge: bool = True,
) -> Iterator[Raw]:
    """Run ``faults`` in one harness process; results as each completes."""
    work.mkdir(parents=True, exist_ok=True)
    ordered = sorted(faults, key=lambda f: (f.cycle, f.fault_id))
    first = ordered[0].fault_id if ordered else 0
    ff = work / f"{plugin.block.name}-faults-{os.getpid()}-{first}.txt"
    ff.write_text(
        "".join(
            f"{f.fault_id} {f.site} {f.word} {','.join(map(str, f.bits))} {f.cycle}\n"
            for f in ordered
        )
    )
    cmd = [str(binary.exe), "inject", str(stimulus), str(binary.sites_file), str(golden_file)]
    cmd += [str(ff), str(max_cycles), "1" if converge else "0", *plugin.inject_args(work)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None
        for line in proc.stdout:
            if line.startswith("R "):
                yield plugin.parse(line, work)
        proc.wait()
        if proc.returncode != 0:
            err = proc.stderr.read() if proc.stderr else ""
            raise SiftqualError(
                f"{plugin.block.name}'s injection harness failed ({proc.returncode}):"
                f" {err.strip()[-400:]}"
            )
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        ff.unlink(missing_ok=True)
