"""SEU fault-injection campaigns: plan, run (locally or on Dask), resume, summarise.

A campaign is a variant of match_top, a workload (fault_injection/workload.py),
a fault list (drawn from a seed or replayed from a CSV file) and its
database (fault_injection/store.py).  The golden run is made once per build
and workload and cached beside the build; its cycle count and state hash are
part of the campaign's identity, so a resume against changed RTL is refused
rather than mixed.

Execution: the pending faults are cut into chunks; each chunk is one
harness process (fault_injection/harness/fi_tb.cpp) that replays the
workload once and forks a child per fault.  Locally ``jobs`` chunks run at
once, each read by a thread, every result written to SQLite by the main
thread as its line arrives.  With ``dask`` each chunk is a task on a
``dask.distributed`` cluster (workers must see this checkout's files: a
LocalCluster or workers on a shared file system); a chunk's results are
written when the task returns.
"""

from __future__ import annotations

import json
import queue
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from siftqual.fault_injection import faults as faultlib
from siftqual.fault_injection import simulator, stats
from siftqual.fault_injection.classify import HANG_FACTOR, classify, hang_bound
from siftqual.fault_injection.faults import Fault
from siftqual.fault_injection.orbits import orbit
from siftqual.fault_injection.sites import SiteTable, design_hash, enumerate_sites
from siftqual.fault_injection.store import ResultRow, Store
from siftqual.fault_injection.workload import WorkloadSpec, stimulus_file
from siftqual.ground.errors import SiftqualError


@dataclass
class CampaignSpec:
    """Everything that defines a campaign's fault list and its outcomes."""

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
    workload: WorkloadSpec = field(default_factory=WorkloadSpec)
    limit_max: int = 512
    ways: int = 1
    hang_factor: float = HANG_FACTOR
    converge: bool = True
    orbit: str = "leo"

    def identity(self) -> dict[str, Any]:
        """What a resumed campaign must share with the one it resumes."""
        return {
            "variant": self.variant,
            "classes": sorted(self.classes),
            "protections": sorted(self.protections),
            "seed": self.seed,
            "model": self.model,
            "mbu_width": self.mbu_width,
            "faults_csv": str(self.faults_csv) if self.faults_csv else None,
            "workload": asdict(self.workload),
            "limit_max": self.limit_max,
            "ways": self.ways,
            "hang_factor": self.hang_factor,
            "converge": self.converge,
        }


@dataclass
class Prepared:
    """A campaign ready to run."""

    spec: CampaignSpec
    table: SiteTable
    stimulus: Path
    binaries: dict[str, simulator.Binary]  #: site path -> binary that reaches it
    goldens: dict[Path, Path]  #: binary exe -> its golden file
    golden: simulator.Golden
    store: Store
    faults: list[Fault]
    counter_site: dict[int, bool] = field(default_factory=dict)  #: fault id -> struck a counter

    def __post_init__(self) -> None:
        by_path = self.table.by_path()
        self.counter_site = {
            f.fault_id: by_path[f.site].correction_counter for f in self.faults if f.site in by_path
        }


def _golden_for(
    binary: simulator.Binary, stim: Path, spec: CampaignSpec
) -> tuple[Path, simulator.Golden]:
    path = binary.exe.parent / f"golden-{spec.workload.key()}.bin"
    if path.is_file():
        return path, simulator.Golden.read(path)
    tmp = path.with_suffix(f".{id(spec)}.tmp")
    g = simulator.run_golden(binary, stim, tmp)
    tmp.replace(path)
    return path, g


def prepare(spec: CampaignSpec, db: Path, resume: bool) -> Prepared:
    """Build, run the golden workload, open the database and plan the faults."""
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
    table = enumerate_sites(spec.variant, spec.limit_max, spec.ways)
    selected = table.select(spec.classes, spec.protections)
    if not selected:
        raise SiftqualError("no fault site of the selected classes and protections")
    stim = stimulus_file(spec.workload)
    by_path = table.by_path()
    planned = faultlib.read_csv(spec.faults_csv, by_path) if spec.faults_csv is not None else None
    binaries = simulator.build_for(
        table, {f.site for f in planned} if planned is not None else {s.path for s in selected}
    )
    goldens: dict[Path, Path] = {}
    golden: simulator.Golden | None = None
    for b in {b.exe: b for b in binaries.values()}.values():
        gpath, g = _golden_for(b, stim, spec)
        goldens[b.exe] = gpath
        if golden is None:
            golden = g
        elif (g.cycles, g.final_hash) != (golden.cycles, golden.final_hash):
            raise SiftqualError("the two builds of the harness disagree on the golden run")
    assert golden is not None
    identity = {
        **spec.identity(),
        "design_hash": design_hash(table.parameters),
        "golden_cycles": golden.cycles,
        "golden_hash": f"{golden.final_hash:016x}",
    }
    store = Store(db)
    if store.fault_count():
        old = store.meta()
        diff = [k for k, v in identity.items() if old.get(k) != json.loads(json.dumps(v))]
        if diff:
            store.close()
            raise SiftqualError(f"{db}: cannot resume, the campaign differs in {', '.join(diff)}")
        fault_list = store.faults()
    else:
        if planned is None:
            n = spec.n
            if n is None:
                population = sum(s.bits for s in selected) * golden.cycles
                n = stats.sample_size(population, spec.margin, spec.confidence)
            planned = faultlib.generate(
                selected, n, golden.cycles, spec.seed, spec.model, spec.mbu_width
            )
        classes = {s.path: (s.site_class, s.structure) for s in table.sites}
        store.set_meta({**identity, "n": len(planned), "created": time.time()})
        store.add_faults(planned, classes)
        fault_list = planned
    return Prepared(spec, table, stim, binaries, goldens, golden, store, fault_list)


def _chunks(items: Sequence[Fault], size: int) -> list[list[Fault]]:
    return [list(items[i : i + size]) for i in range(0, len(items), size)]


def _lines(p: Prepared, chunk: list[Fault]) -> tuple[simulator.Binary, list[simulator.FaultLine]]:
    binary = p.binaries[chunk[0].site]
    index = {s.path: i for i, s in enumerate(binary.table.sites)}
    return binary, [
        simulator.FaultLine(f.fault_id, index[f.site], f.word, f.bits, f.cycle) for f in chunk
    ]


def run_chunk(
    exe: str,
    sites_file: str,
    table_json: str,
    stimulus: str,
    golden_file: str,
    lines: list[tuple[int, int, int, tuple[int, ...], int]],
    max_cycles: int,
    converge: bool,
    work: str,
) -> list[tuple[simulator.RawResult, float]]:
    """One chunk in one harness process (a Dask task; plain data in and out)."""
    binary = simulator.Binary(Path(exe), Path(sites_file), SiteTable.from_json(table_json))
    out = []
    t = time.perf_counter()
    for raw in simulator.inject(
        binary,
        Path(stimulus),
        Path(golden_file),
        [simulator.FaultLine(*x) for x in lines],
        Path(work),
        max_cycles,
        converge,
    ):
        now = time.perf_counter()
        out.append((raw, now - t))
        t = now
    return out


def _row(p: Prepared, raw: simulator.RawResult, seconds: float) -> ResultRow:
    return ResultRow(
        raw.fault_id,
        str(classify(raw, p.golden.registers, p.counter_site.get(raw.fault_id, False))),
        raw.status,
        raw.cycles,
        raw.out_eq,
        raw.regs_eq,
        raw.state_eq,
        raw.early,
        raw.registers,
        seconds,
    )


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
    size = chunk or max(8, min(64, len(pending) // (4 * jobs) or 1))
    # Chunks per binary (each replays its workload once), cycle order inside.
    groups: dict[Path, list[Fault]] = {}
    for f in pending:
        groups.setdefault(p.binaries[f.site].exe, []).append(f)
    chunks = [c for g in groups.values() for c in _chunks(g, size)]
    max_cycles = hang_bound(p.golden.cycles, p.spec.hang_factor)
    work = p.store.path.parent / f".{p.store.path.name}.work"
    ran = 0

    def record(raw: simulator.RawResult, seconds: float) -> None:
        nonlocal ran
        p.store.add_result(_row(p, raw, seconds))
        ran += 1
        if on_result:
            on_result(1)

    if dask:
        for raw, seconds in _run_dask(p, chunks, dask, jobs, max_cycles, work):
            record(raw, seconds)
        return ran
    q: queue.Queue[tuple[simulator.RawResult, float] | Exception | None] = queue.Queue()
    todo: queue.Queue[list[Fault]] = queue.Queue()
    for c in chunks:
        todo.put(c)

    def worker() -> None:
        try:
            while True:
                try:
                    c = todo.get_nowait()
                except queue.Empty:
                    return
                binary, lines = _lines(p, c)
                t = time.perf_counter()
                for raw in simulator.inject(
                    binary,
                    p.stimulus,
                    p.goldens[binary.exe],
                    lines,
                    work,
                    max_cycles,
                    p.spec.converge,
                ):
                    now = time.perf_counter()
                    q.put((raw, now - t))
                    t = now
        except Exception as exc:  # handed to the main thread, which raises it
            q.put(exc)
        finally:
            q.put(None)

    threads = [threading.Thread(target=worker, daemon=True) for _ in range(min(jobs, len(chunks)))]
    for t in threads:
        t.start()
    live = len(threads)
    while live:
        item = q.get()
        if item is None:
            live -= 1
        elif isinstance(item, Exception):
            raise item
        else:
            record(*item)
    return ran


def _run_dask(
    p: Prepared,
    chunks: list[list[Fault]],
    address: str,
    jobs: int,
    max_cycles: int,
    work: Path,
) -> Iterator[tuple[simulator.RawResult, float]]:
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if address == "local":
        cluster = LocalCluster(
            n_workers=jobs, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
    else:
        try:
            client = Client(address, timeout="10s")
        except OSError as exc:
            raise SiftqualError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
    try:
        futures = []
        for c in chunks:
            binary, lines = _lines(p, c)
            futures.append(
                client.submit(
                    run_chunk,
                    str(binary.exe),
                    str(binary.sites_file),
                    binary.table.to_json(),
                    str(p.stimulus),
                    str(p.goldens[binary.exe]),
                    [(x.fault_id, x.site, x.word, x.bits, x.cycle) for x in lines],
                    max_cycles,
                    p.spec.converge,
                    str(work),
                    pure=False,
                )
            )
        for fut in as_completed(futures):
            yield from fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def summarise(p: Prepared, elapsed: float | None = None, ran: int = 0) -> dict[str, Any]:
    """The campaign summary (JSON-serialisable) for the report."""
    rows = p.store.rows()
    selected = p.table.select(p.spec.classes, p.spec.protections)
    structures = {r["structure"] for r in rows}
    sites = [s for s in p.table.sites if s in selected or s.structure in structures]
    orb = orbit(p.spec.orbit)
    population = sum(s.bits for s in selected) * p.golden.cycles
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
            population=population,
            uninjected_avf=1.0,
        )
    if elapsed:
        out["throughput"] = {
            "injections": ran,
            "seconds": elapsed,
            "per_hour": 3600.0 * ran / elapsed if elapsed > 0 else None,
        }
    return out


def progress_bar(total: int, done: int) -> tuple[Progress, Callable[[], None]]:
    """A progress bar with ETA on stderr (rich), and its closer."""
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )
    from rich.progress import Progress as RichProgress

    bar = RichProgress(
        TextColumn("injections"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        TimeElapsedColumn(),
        console=Console(file=sys.stderr),
        transient=False,
    )
    task = bar.add_task("inject", total=total, completed=done)
    bar.start()
    return (lambda k: bar.advance(task, k)), bar.stop
