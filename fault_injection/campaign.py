"""SEU fault-injection campaigns on any block: plan, run (locally or on Dask), resume, summarise.

A campaign is a ``--block`` choice (a block with a campaign plugin, or a part
of one: its sites under a path prefix, the same build and workload), a
variant, a workload (the plugin's), a fault list (drawn from a seed or
replayed from a CSV file) and its database (store.py).  The golden run is
made once per build and stimulus and cached beside the build, keyed by the
stimulus's bytes; its cycle count and state hash are part of the campaign's
identity, so a resume against changed RTL or workload is refused rather than
mixed (REQ-FI-7).

Execution: the pending faults are cut into chunks, per binary and in cycle
order, each one harness process run and judged by runner.py, on ``jobs``
threads or as tasks of a ``dask.distributed`` cluster; the main thread writes
each judged result to SQLite as it arrives, its effect in the same
transaction.
"""

from __future__ import annotations

import hashlib
import json
import threading
import time
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from siftqual.fault_injection import faults as faultlib
from siftqual.fault_injection import simulator, stats
from siftqual.fault_injection.classify import HANG_FACTOR, hang_bound
from siftqual.fault_injection.faults import Fault
from siftqual.fault_injection.orbits import orbit
from siftqual.fault_injection.plugin import DEFAULT_BLOCK, CampaignPlugin, Golden, choice
from siftqual.fault_injection.runner import Chunk, run_dask, run_threads
from siftqual.fault_injection.simulator import Binary, FaultLine
from siftqual.fault_injection.sites import Site, SiteTable, design_hash, enumerate_sites
from siftqual.fault_injection.store import Store
from siftqual.ground.errors import SiftqualError


@dataclass
class CampaignSpec:
    """Everything that defines a campaign's fault list and its outcomes."""

    block: str = DEFAULT_BLOCK  #: a ``--block`` choice
    variant: str = "base"
    classes: tuple[str, ...] = ()  #: site classes; empty = all
    protections: tuple[str, ...] = ()  #: tmr, ecc, none; empty = all
    n: int | None = None  #: injections; None = from margin and confidence
    margin: float = 0.01
    confidence: float = 0.95
    seed: int = 1
    model: str = "sbu"
    mbu_width: int = 2
    faults_csv: Path | None = None
    workload: Any = None  #: the plugin's workload; None = its default
    options: dict[str, Any] = field(default_factory=dict)  #: the plugin's OPTIONS given
    hang_factor: float = HANG_FACTOR
    converge: bool = True
    orbit: str = "leo"

    def __post_init__(self) -> None:
        p = self.plugin
        if self.workload is None:
            self.workload = p.default_workload()
        self.options = p.options(self.options)

    @property
    def plugin(self) -> CampaignPlugin:
        return choice(self.block)[0]

    @property
    def under(self) -> str:
        """Site-path prefix of the selected part ("" for a whole block)."""
        return choice(self.block)[1]

    def check(self) -> None:
        """Refuse a variant the block has not, and options that contradict each other."""
        b = self.plugin.block
        if self.variant not in b.variants:
            has = "one variant, base" if b.variants == ("base",) else f"variants {b.variants}"
            raise SiftqualError(f"--block {self.block}: the block has {has} (not {self.variant!r})")
        self.plugin.check(self.workload, self.options)

    def parameters(self) -> dict[str, int]:
        """The build parameters of the block's top."""
        return self.plugin.parameters(self.variant, self.workload, self.options)

    def identity(self) -> dict[str, Any]:
        """What a resumed campaign must share with the one it resumes.  A campaign of
        :data:`DEFAULT_BLOCK` names no block (its databases predate ``--block``)."""
        named = {} if self.block == DEFAULT_BLOCK else {"block": self.block}
        return {
            **named,
            "variant": self.variant,
            "classes": sorted(self.classes),
            "protections": sorted(self.protections),
            "seed": self.seed,
            "model": self.model,
            "mbu_width": self.mbu_width,
            "faults_csv": str(self.faults_csv) if self.faults_csv else None,
            "workload": asdict(self.workload),
            **self.options,
            "hang_factor": self.hang_factor,
            "converge": self.converge,
        }


def site_table(spec: CampaignSpec) -> SiteTable:
    """The campaign's site table: its block's top at its parameters (REQ-FI-1)."""
    return enumerate_sites(spec.plugin.block, spec.parameters(), spec.variant)


@dataclass
class Prepared:
    """A campaign ready to run."""

    spec: CampaignSpec
    table: SiteTable
    stimulus: Path
    binaries: dict[str, Binary]  #: site path -> the binary that reaches it
    goldens: dict[Path, Path]  #: binary exe -> its golden file
    golden: Golden  #: the golden run (every build's is the same)
    store: Store
    faults: list[Fault]

    @property
    def plugin(self) -> CampaignPlugin:
        return self.spec.plugin

    def selected(self) -> list[Site]:
        """The sites the campaign draws its faults from."""
        return self.table.select(self.spec.classes, self.spec.protections, self.spec.under)


def golden_for(p: CampaignPlugin, binary: Binary, stim: Path) -> tuple[Path, Golden]:
    # Keyed by the stimulus itself: the workload's spec alone names the same
    # file after a model change that moved its keypoints (a stale golden run
    # would make every injection an SDC).  The companions move in first, so a
    # golden file present always has them.
    path = binary.exe.parent / f"golden-{hashlib.sha1(stim.read_bytes()).hexdigest()[:12]}.bin"
    if not (path.is_file() and all(path.with_suffix(s).is_file() for s in p.GOLDEN_FILES)):
        tmp = path.with_suffix(f".{threading.get_native_id()}.tmp")
        simulator.run_golden(p, binary, stim, tmp)
        for s in p.GOLDEN_FILES:
            tmp.with_suffix(s).replace(path.with_suffix(s))
        tmp.replace(path)
    return path, p.read_golden(path)


def _check_db(db: Path, resume: bool) -> None:
    if db.exists() and not resume and db.stat().st_size > 0:
        probe = Store(db)
        has = probe.fault_count()
        probe.close()
        if has:
            raise SiftqualError(
                f"{db} holds a campaign already: --resume it or choose another --db"
            )
    if resume and not db.exists():
        raise SiftqualError(f"{db}: no campaign to resume")


def prepare(spec: CampaignSpec, db: Path, resume: bool) -> Prepared:
    """Build, run the golden workload, open the database and plan the faults.

    The sites of the selected block or part (REQ-FI-1), one build (REQ-FI-3;
    the writable one only if a planned fault needs it), the golden run cached
    by the stimulus's bytes (REQ-FI-4), the identity a resume must match
    (REQ-FI-7).
    """
    plug = spec.plugin
    _check_db(db, resume)
    spec.check()
    table = site_table(spec)
    selected = table.select(spec.classes, spec.protections, spec.under)
    if not selected:
        raise SiftqualError("no fault site of the selected block, classes and protections")
    stim = plug.stimulus_file(spec.workload)
    planned = None
    if spec.faults_csv is not None:
        planned = faultlib.read_csv(spec.faults_csv, table.by_path())
        outside = sorted({f.site for f in planned if not f.site.startswith(spec.under)})
        if outside:
            raise SiftqualError(f"{outside[0]}: not a site of block {spec.block}")
    _, golden = golden_for(plug, simulator.build(plug, table), stim)
    identity = {
        **spec.identity(),
        "design_hash": design_hash(plug.block, table.parameters),
        "golden_cycles": golden.cycles,
        "golden_hash": f"{golden.final_hash:016x}",
    }
    store = Store(db)
    if plug.EffectRow is not None:
        store.enable_effects(plug.EffectRow)
    fault_list = _plan(spec, db, store, identity, table, selected, planned, golden.cycles)
    binaries = simulator.build_for(plug, table, {f.site for f in fault_list})
    goldens: dict[Path, Path] = {}
    for b in {b.exe: b for b in binaries.values()}.values():
        goldens[b.exe], g = golden_for(plug, b, stim)
        if (g.cycles, g.final_hash) != (golden.cycles, golden.final_hash):
            raise SiftqualError("the two builds of the harness disagree on the golden run")
    return Prepared(spec, table, stim, binaries, goldens, golden, store, fault_list)


def _plan(
    spec: CampaignSpec,
    db: Path,
    store: Store,
    identity: dict[str, Any],
    table: SiteTable,
    selected: list[Site],
    planned: list[Fault] | None,
    cycles: int,
) -> list[Fault]:
    """The campaign's fault list: the stored one (a resume, identity checked) or a new one."""
    if store.fault_count():
        old = store.meta()
        diff = [k for k, v in identity.items() if old.get(k) != json.loads(json.dumps(v))]
        if diff:
            store.close()
            raise SiftqualError(f"{db}: cannot resume, the campaign differs in {', '.join(diff)}")
        return store.faults()
    if planned is None:
        n = spec.n
        if n is None:
            population = sum(s.bits for s in selected) * cycles
            n = stats.sample_size(population, spec.margin, spec.confidence)
        planned = faultlib.generate(selected, n, cycles, spec.seed, spec.model, spec.mbu_width)
    classes = {s.path: (s.site_class, s.structure) for s in table.sites}
    store.set_meta({**identity, "n": len(planned), "created": time.time()})
    store.add_faults(planned, classes)
    return planned


def _chunks(p: Prepared, pending: list[Fault], jobs: int, size: int | None) -> list[Chunk]:
    """Chunks per binary (each replays its workload once), cycle order inside."""
    size = size or max(8, min(64, len(pending) // (4 * jobs) or 1))
    groups: dict[Path, list[Fault]] = {}
    for f in pending:
        groups.setdefault(p.binaries[f.site].exe, []).append(f)
    max_cycles = hang_bound(p.golden.cycles, p.spec.hang_factor)
    work = p.store.path.parent / f".{p.store.path.name}.work"
    out = []
    for g in groups.values():
        binary = p.binaries[g[0].site]
        index = {s.path: i for i, s in enumerate(binary.table.sites)}
        for i in range(0, len(g), size):
            lines = tuple(
                FaultLine(f.fault_id, index[f.site], f.word, f.bits, f.cycle)
                for f in g[i : i + size]
            )
            golden = p.goldens[binary.exe]
            name = p.plugin.block.name
            out.append(
                Chunk(name, binary, p.stimulus, golden, lines, max_cycles, p.spec.converge, work)
            )
    return out


Progress = Callable[[int], None]


def execute(
    p: Prepared,
    jobs: int = 1,
    dask: str | None = None,
    chunk: int | None = None,
    on_result: Progress | None = None,
    limit: int | None = None,
) -> int:
    """Run every pending fault; returns how many ran.  ``limit`` stops early."""
    done = p.store.done_ids()
    pending = [f for f in p.faults if f.fault_id not in done]
    if limit is not None:
        pending = pending[:limit]
    if not pending:
        return 0
    jobs = max(1, jobs)
    chunks = _chunks(p, pending, jobs, chunk)
    ran = 0
    for row, effect in run_dask(chunks, dask, jobs) if dask else run_threads(chunks, jobs):
        p.store.add_result(row, effect)
        ran += 1
        if on_result:
            on_result(1)
    return ran


def summarise(p: Prepared, elapsed: float | None = None, ran: int = 0) -> dict[str, Any]:
    """The campaign summary (JSON-serialisable) for the report; a block with effects
    adds their counts under its name (``frontend``, ``dog``)."""
    rows = p.store.rows()
    selected = p.selected()
    structures = {r["structure"] for r in rows}
    sites = [s for s in p.table.sites if s in selected or s.structure in structures]
    orb = orbit(p.spec.orbit)
    out: dict[str, Any] = {
        "campaign": {
            **p.store.meta(),
            "database": str(p.store.path),
            "injections_planned": len(p.faults),
            "injections_done": len(rows),
        },
        "orbit": orb.name,
        "upset_rate_per_bit_day": orb.upset_rate_per_bit_day,
        "site_table": {
            "sites": len(p.table.sites),
            "bits": p.table.total_bits,
            "selected_bits": sum(s.bits for s in selected),
        },
    }
    if rows:
        out["statistics"] = stats.summary(
            rows,
            sites,
            orb.upset_rate_per_bit_day,
            confidence=p.spec.confidence,
            margin=p.spec.margin,
            population=sum(s.bits for s in selected) * p.golden.cycles,
            uninjected_avf=1.0,
        )
    if p.plugin.EffectRow is not None:
        out[p.plugin.block.name] = p.plugin.summarise_effects(p.store.effects())
    if elapsed:
        out["throughput"] = {
            "injections": ran,
            "seconds": elapsed,
            "per_hour": 3600.0 * ran / elapsed if elapsed > 0 else None,
        }
    return out


def selected_sites(spec: CampaignSpec) -> Iterable[Site]:
    """The sites of the campaign's block or part (``--list-sites``)."""
    return [s for s in site_table(spec).sites if s.path.startswith(spec.under)]
