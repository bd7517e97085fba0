"""SEU campaigns on the pyramid (``--block dog``): plan, run, resume, summarise (REQ-FI-9).

The front end's campaign (campaign.py) on ``dog_pyramid``: the sites of the
netlist (sites.enumerate_dog_sites), a workload of grey photographs
(dog_workload.py), one harness build (dog_sim.py), the golden run cached
beside it by the bytes of its stimulus, the fault list drawn or replayed and
its database (store.py) with the same identity rules, so ``--resume``,
``-j`` and ``--dask`` behave as for the other blocks.  What differs is the
judgement: each result is judged at layer and keypoint level
(dog_classify.py) where it is read, in the harness's thread or Dask task,
since the keypoint level needs the faulty run's DoG values, which the
harness leaves in a file beside the database.  The effects go to a
``dog_effects`` table, committed before the injection's ``results`` row, so
a campaign killed between the two re-runs that injection and replaces its
effect.
"""

from __future__ import annotations

import queue
import threading
import time
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import asdict, astuple, dataclass, field
from pathlib import Path
from typing import Any

from siftqual.fault_injection import dog_sim
from siftqual.fault_injection import faults as faultlib
from siftqual.fault_injection.campaign import (
    CampaignSpec,
    Prepared,
    _check_db,
    _chunks,
    _file_key,
    _lines,
    _plan,
    summarise,
)
from siftqual.fault_injection.classify import hang_bound
from siftqual.fault_injection.dog_classify import (
    EFFECTS,
    KP_EFFECTS,
    classify,
    effect,
    golden_layers,
    keypoint_effect,
)
from siftqual.fault_injection.dog_workload import DogWorkload, stimulus_file
from siftqual.fault_injection.faults import Fault
from siftqual.fault_injection.simulator import Binary, FaultLine
from siftqual.fault_injection.sites import BLOCKS, SiteTable, design_hash, enumerate_dog_sites
from siftqual.fault_injection.store import ResultRow, Store
from siftqual.ground.errors import SiftqualError

_EFFECTS_TABLE = """
CREATE TABLE IF NOT EXISTS dog_effects (
  id INTEGER PRIMARY KEY REFERENCES faults(id), effect TEXT NOT NULL, first_layer TEXT NOT NULL,
  layers INTEGER NOT NULL, octaves INTEGER NOT NULL, frames INTEGER NOT NULL,
  layer_frames INTEGER NOT NULL, n_values INTEGER NOT NULL, marks INTEGER NOT NULL,
  kp_effect TEXT NOT NULL, kp_golden INTEGER NOT NULL, kp_lost INTEGER NOT NULL,
  kp_extra INTEGER NOT NULL, kp_changed INTEGER NOT NULL, kp_unusable INTEGER NOT NULL,
  kp_judged INTEGER NOT NULL);
"""
#: Layer-level effects whose layers differ (the keypoint level is counted over them).
CORRUPTING = ("flagged", "stream", "layers")


@dataclass
class DogCampaignSpec(CampaignSpec):
    """A pyramid campaign: the matching core's options that apply, and its workload."""

    block: str = "dog"
    dog: DogWorkload = field(default_factory=DogWorkload)

    def identity(self) -> dict[str, Any]:
        return {
            "block": self.block,
            "variant": self.variant,
            "classes": sorted(self.classes),
            "protections": sorted(self.protections),
            "seed": self.seed,
            "model": self.model,
            "mbu_width": self.mbu_width,
            "faults_csv": str(self.faults_csv) if self.faults_csv else None,
            "workload": asdict(self.dog),
            "hang_factor": self.hang_factor,
            "converge": self.converge,
        }


@dataclass(frozen=True)
class DogEffectRow:
    """The layer- and keypoint-level effect of one injection, as stored."""

    fault_id: int
    effect: str
    first_layer: str
    layers: int
    octaves: int
    frames: int
    layer_frames: int
    n_values: int
    marks: int
    kp_effect: str
    kp_golden: int
    kp_lost: int
    kp_extra: int
    kp_changed: int
    kp_unusable: int
    kp_judged: int


def dog_table(w: DogWorkload) -> SiteTable:
    """The pyramid's site table at the workload's shape (REQ-FI-1)."""
    return enumerate_dog_sites(w.width, w.height)


def _golden(b: Binary, stim: Path, spec: DogCampaignSpec) -> tuple[Path, dog_sim.DogGolden]:
    # Keyed by the stimulus's bytes (REQ-FI-8's rule); the frames file is
    # moved in first, so a golden file present always has its frames.
    path = b.exe.parent / f"golden-{_file_key(stim)}.bin"
    frames = path.with_suffix(".frames")
    if path.is_file() and frames.is_file():
        return path, dog_sim.DogGolden.read(path, frames)
    tmp = path.with_suffix(f".{id(spec)}.tmp")
    dog_sim.run_golden(b, stim, tmp)
    tmp.with_suffix(".frames").replace(frames)
    tmp.replace(path)
    return path, dog_sim.DogGolden.read(path, frames)


def prepare(spec: DogCampaignSpec, db: Path, resume: bool) -> Prepared:
    """Build, run the golden workload, open the database and plan the faults.

    The sites (REQ-FI-1), one build (REQ-FI-3), the golden run cached by the
    stimulus's bytes (REQ-FI-4), the identity a resume must match (REQ-FI-7).
    """
    _check_db(db, resume)
    if spec.variant != "base":
        raise SiftqualError(f"the pyramid has one variant, base (not {spec.variant!r})")
    table = dog_table(spec.dog)
    selected = table.select(spec.classes, spec.protections)
    if not selected:
        raise SiftqualError("no fault site of the selected classes and protections")
    stim = stimulus_file(spec.dog)
    by_path = table.by_path()
    planned = faultlib.read_csv(spec.faults_csv, by_path) if spec.faults_csv is not None else None
    binaries = dog_sim.build_for(
        table, {f.site for f in planned} if planned is not None else {s.path for s in selected}
    )
    goldens: dict[Path, Path] = {}
    golden: dog_sim.DogGolden | None = None
    for b in {b.exe: b for b in binaries.values()}.values():
        path, g = _golden(b, stim, spec)
        goldens[b.exe] = path
        if golden is None:
            golden = g
        elif (g.cycles, g.final_hash) != (golden.cycles, golden.final_hash):
            raise SiftqualError("the two builds of the harness disagree on the golden run")
    assert golden is not None
    identity = {
        **spec.identity(),
        "design_hash": design_hash({**table.parameters, "top": 2}, BLOCKS["dog"].core),
        "golden_cycles": golden.cycles,
        "golden_hash": f"{golden.final_hash:016x}",
    }
    store = Store(db)
    with store.db:
        store.db.executescript(_EFFECTS_TABLE)
    fault_list = _plan(spec, db, store, identity, table, selected, planned, golden.cycles)
    return Prepared(spec, table, stim, binaries, goldens, golden, store, fault_list, block="dog")


def judge(raw: dog_sim.DogRaw, frames_file: Path, seconds: float) -> tuple[ResultRow, DogEffectRow]:
    """One injection's stored rows: its outcome and its layer and keypoint effects."""
    e = effect(raw)
    kp = keypoint_effect(raw, golden_layers(str(frames_file), frames_file.stat().st_mtime))
    row = ResultRow(
        raw.fault_id,
        str(classify(raw)),
        raw.status,
        raw.cycles,
        raw.out_eq,
        raw.regs_eq,
        raw.state_eq,
        raw.early,
        raw.registers,
        seconds,
    )
    eff = DogEffectRow(
        raw.fault_id,
        e.name,
        e.first_layer,
        e.layers,
        e.octaves,
        e.frames,
        e.layer_frames,
        e.values,
        raw.marks,
        kp.name,
        kp.golden,
        kp.lost,
        kp.extra,
        kp.changed,
        kp.unusable,
        kp.judged,
    )
    return row, eff


def record(store: Store, row: ResultRow, eff: DogEffectRow) -> None:
    """Commit the effect, then the result (module docstring: why in that order)."""
    with store.db:
        store.db.execute(
            f"INSERT OR REPLACE INTO dog_effects VALUES ({', '.join('?' * 16)})", astuple(eff)
        )
    store.add_result(row)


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
) -> list[tuple[ResultRow, DogEffectRow]]:
    """One chunk in one harness process, judged (a Dask task; plain data in and out)."""
    binary = Binary(Path(exe), Path(sites_file), SiteTable.from_json(table_json))
    frames = Path(golden_file).with_suffix(".frames")
    out = []
    t = time.perf_counter()
    for raw in dog_sim.inject(
        binary,
        Path(stimulus),
        Path(golden_file),
        [FaultLine(*x) for x in lines],
        Path(work),
        max_cycles,
        converge,
    ):
        now = time.perf_counter()
        out.append(judge(raw, frames, now - t))
        t = now
    return out


def execute(
    p: Prepared,
    jobs: int = 1,
    dask: str | None = None,
    chunk: int | None = None,
    on_result: Callable[[int], None] | None = None,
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
    groups: dict[Path, list[Fault]] = {}
    for f in pending:
        groups.setdefault(p.binaries[f.site].exe, []).append(f)
    chunks = [c for g in groups.values() for c in _chunks(g, size)]
    max_cycles = hang_bound(p.golden.cycles, p.spec.hang_factor)
    work = p.store.path.parent / f".{p.store.path.name}.work"
    ran = 0

    def args(c: list[Fault]) -> tuple[Any, ...]:
        binary, lines = _lines(p, c)
        return (
            str(binary.exe),
            str(binary.sites_file),
            binary.table.to_json(),
            str(p.stimulus),
            str(p.goldens[binary.exe]),
            [(x.fault_id, x.site, x.word, x.bits, x.cycle) for x in lines],
            max_cycles,
            p.spec.converge,
            str(work),
        )

    def put(rows: list[tuple[ResultRow, DogEffectRow]]) -> None:
        nonlocal ran
        for row, eff in rows:
            record(p.store, row, eff)
            ran += 1
            if on_result:
                on_result(1)

    if dask:
        for rows in _dask_chunks(chunks, args, dask, jobs):
            put(rows)
        return ran
    q: queue.Queue[list[tuple[ResultRow, DogEffectRow]] | Exception | None] = queue.Queue()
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
                gfile = p.goldens[binary.exe]
                frames = gfile.with_suffix(".frames")
                t = time.perf_counter()
                for raw in dog_sim.inject(
                    binary, p.stimulus, gfile, lines, work, max_cycles, p.spec.converge
                ):
                    now = time.perf_counter()
                    q.put([judge(raw, frames, now - t)])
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
            put(item)
    return ran


def _dask_chunks(
    chunks: list[list[Fault]],
    args: Callable[[list[Fault]], tuple[Any, ...]],
    address: str,
    jobs: int,
) -> Iterator[list[tuple[ResultRow, DogEffectRow]]]:
    """Every chunk as a Dask task of :func:`run_chunk` (campaign.py's cluster rules),
    each chunk's rows as its task returns."""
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
        futures = [client.submit(run_chunk, *args(c), pure=False) for c in chunks]
        for fut in as_completed(futures):
            yield fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def effects_rows(store: Store) -> list[dict[str, Any]]:
    """Every stored effect of a finished injection, with its fault's site, structure
    and outcome (an effect whose result never landed is left out)."""
    cur = store.db.execute(
        "SELECT e.*, f.site, f.site_class, f.structure, r.outcome"
        " FROM dog_effects e JOIN faults f ON f.id = e.id JOIN results r ON r.id = e.id"
        " ORDER BY e.id"
    )
    names = [d[0] for d in cur.description]
    return [dict(zip(names, row, strict=True)) for row in cur]


def dog_effects(effects: list[dict[str, Any]]) -> dict[str, Any]:
    """The layer- and keypoint-level effects of a pyramid campaign (summary key ``dog``).

    REQ-FI-9 (dog_classify.py), REQ-FI-6 (the summary).  ``effects``: layer-level
    effect -> injections; ``outcome_of``: effect -> the outcome classes it
    maps to; ``first_layer``: the first differing layer in cascade order ->
    injections; ``octaves``: octave -> injections that changed it;
    ``values``: median and largest count of differing values of a corrupting
    run; ``keypoints``: keypoint-level effect -> corrupting injections
    (``flagged``, ``stream``, ``layers``), with ``keypoint_totals`` (golden
    keypoints judged, lost, extra, changed); ``by_structure``: structure ->
    effect -> injections, and ``keypoints_by_structure`` likewise.
    """
    eff = Counter(e["effect"] for e in effects)
    bad = [e for e in effects if e["effect"] in CORRUPTING]
    kp = Counter(e["kp_effect"] for e in bad)
    first = Counter(e["first_layer"] for e in bad if e["first_layer"])
    octaves = Counter(k for e in bad for k in range(4) if e["octaves"] >> k & 1)
    vals = sorted(e["n_values"] for e in bad)
    by_structure: dict[str, dict[str, int]] = {}
    kp_structure: dict[str, dict[str, int]] = {}
    outcome_of: dict[str, set[str]] = {}
    for e in effects:
        d = by_structure.setdefault(e["structure"], {})
        d[e["effect"]] = d.get(e["effect"], 0) + 1
        outcome_of.setdefault(e["effect"], set()).add(e["outcome"])
    for e in bad:
        d = kp_structure.setdefault(e["structure"], {})
        d[e["kp_effect"]] = d.get(e["kp_effect"], 0) + 1
    return {
        "injections": len(effects),
        "effects": {name: eff.get(name, 0) for name in EFFECTS},
        "outcome_of": {k: sorted(v) for k, v in sorted(outcome_of.items())},
        "first_layer": dict(sorted(first.items(), key=lambda kv: (-kv[1], kv[0]))),
        "octaves": {str(k): octaves.get(k, 0) for k in range(4)},
        "values": {"median": vals[len(vals) // 2], "max": vals[-1]} if vals else None,
        "keypoints": {name: kp.get(name, 0) for name in KP_EFFECTS},
        "keypoint_totals": {
            f: sum(e[f"kp_{f}"] for e in bad)
            for f in ("golden", "judged", "lost", "extra", "changed", "unusable")
        },
        "by_structure": dict(sorted(by_structure.items())),
        "keypoints_by_structure": dict(sorted(kp_structure.items())),
    }


def summarise_dog(p: Prepared, elapsed: float | None = None, ran: int = 0) -> dict[str, Any]:
    """campaign.summarise's summary (statistics, AVF, FIT, throughput) and the
    pyramid's effects under ``dog``."""
    out = summarise(p, elapsed, ran)
    out["dog"] = dog_effects(effects_rows(p.store))
    return out
