"""The regression runner: testlist to jobs, builds, parallel runs, reports.

Flow: select entries (profile, ``--test``), expand testcases x parameter
sets x seeds into jobs, build each distinct (toplevel, sources, params)
once under ``build/regress/<top>-<hash>``, run the jobs on a local pool or
a ``dask.distributed`` cluster, then write ``junit.xml``, ``summary.json``
and one log per job into the output folder.  A failing job is re-run at its
seed on a waves build (FST) and its one-line reproduce command is printed.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import sys
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from junitparser import Error, Failure, JUnitXml, Skipped, TestCase, TestSuite

from siftqual.ground import dask_cluster
from siftqual.ground import sources as manifest
from siftqual.ground.errors import SiftqualError
from siftqual.uvm_env.regress import jobs
from siftqual.uvm_env.regress.testlist import REPO, Entry, params_text

BUILD_ROOT = REPO / "build" / "regress"
#: Job statuses that are not a failure: a pass, and a testcase's own skip.
OK = ("pass", "skip")
DEFAULT_RTL_ROOT = REPO / "dut"
#: SVA cover properties bound into the coverage builds (coverage/sva/).
(COVER_BINDS,) = manifest.sources("siftqual:cov:match_sva")
#: Modules the bind file binds a cover module into: a coverage build whose
#: toplevel instantiates one of them (or is one) compiles the bind file with
#: that module's define.
BOUND_MODULES = ("match_kp_filter", "match_engine", "match_tx", "match_top")


@dataclass
class Job:
    """One testcase at one seed on one parameter set."""

    entry: Entry
    testcase: str
    params: dict[str, int]
    seed: int

    @property
    def id(self) -> str:
        """File-safe unique name: entry.testcase.params.sSEED."""
        p = params_text(self.params).replace(",", "_").replace("=", "")
        return f"{self.entry.name}.{self.testcase}.{p}.s{self.seed}"


@dataclass
class Result:
    """Outcome of one job (also one JUnit testcase and one summary row)."""

    id: str
    test: str
    testcase: str
    params: dict[str, int]
    seed: int
    status: str  #: pass, skip (the testcase skipped itself, with its reason), fail, error, timeout
    duration: float
    sim_time_ns: float | None
    message: str
    log: str
    reproduce: str | None = None
    waves: str | None = None
    waves_status: str | None = None
    coverage: str | None = None  #: the job's coverage.dat under <out>/coverage/ (--coverage)


@dataclass
class Options:
    """What to run and where (the parsed ``siftqual regress`` options)."""

    profile: str = "smoke"
    seeds: int | None = None
    jobs: int = field(default_factory=lambda: os.cpu_count() or 1)
    dask: str | None = None
    test: str | tuple[str, ...] | None = None  #: one entry name, or several
    testcase: str | None = None
    seed: int | None = None
    params: dict[str, int] | None = None
    waves: bool = False
    out: Path | None = None
    rtl_root: Path = DEFAULT_RTL_ROOT
    rerun_failures: bool = True
    variant: str = "base"  #: siftqual.ground.variants name, merged into every build that takes it
    coverage: bool = False  #: coverage builds; each job's coverage.dat to <out>/coverage/
    #: The testcases of one entry, shape and seed in one simulator (a result each):
    #: no simulator start-up per testcase, but a testcase that ends the simulator
    #: leaves the rest of its batch unrun (errors).  make qualify batches.
    batch: bool = False


def _chosen(entries: list[Entry], opt: Options) -> list[Entry]:
    """The entries ``opt`` selects (profile or ``--test``, ``--testcase``), on any variant."""
    if opt.test is not None:
        names = test_names(opt)
        known = {e.name for e in entries}
        for n in names:
            if n not in known:
                raise SiftqualError(
                    f"--test {n}: no such testlist entry (known: {', '.join(sorted(known))})"
                )
        chosen = [e for e in entries if e.name in names]
    else:
        chosen = [e for e in entries if opt.profile in e.profiles]
    if opt.testcase is not None:
        chosen = [e for e in chosen if opt.testcase in e.testcases]
        if not chosen:
            raise SiftqualError(f"--testcase {opt.testcase}: not in the selected entries")
    return chosen


def test_names(opt: Options) -> tuple[str, ...]:
    """The ``--test`` entry names (none: the profile chooses)."""
    if opt.test is None:
        return ()
    return (opt.test,) if isinstance(opt.test, str) else tuple(opt.test)


def _selection(opt: Options) -> str:
    """What was run, for titles and the JUnit suite: the entries, else the profile."""
    return "+".join(test_names(opt)) or opt.profile


def runs_on(entry: Entry, variant: str) -> bool:
    """Whether ``entry`` runs on ``variant`` (an entry without ``variants`` runs on all)."""
    return not entry.variants or variant in entry.variants


def not_scheduled(entries: list[Entry], opt: Options) -> list[Entry]:
    """The selected entries that ``opt.variant`` leaves out (their testlist ``variants``)."""
    return [e for e in _chosen(entries, opt) if not runs_on(e, opt.variant)]


def select(entries: list[Entry], opt: Options) -> tuple[list[Job], list[Entry]]:
    """The jobs to run, and the selected entries that cannot run (their ``error`` set).

    An entry whose ``variants`` leave out ``opt.variant`` is neither: it is not
    scheduled at all (:func:`not_scheduled` names them).
    """
    out: list[Job] = []
    broken: list[Entry] = []
    for e in _chosen(entries, opt):
        if not runs_on(e, opt.variant):
            continue
        if e.error is not None:
            broken.append(e)
            continue
        seeds: tuple[int, ...] = e.seeds
        if opt.seeds is not None:
            # The entry's own seeds first, so --seeds 1 is the usual smoke seed.
            seeds = tuple(dict.fromkeys([*e.seeds, *range(1, opt.seeds + 1)]))[: opt.seeds]
        if opt.seed is not None:
            seeds = (opt.seed,)
        psets = (opt.params,) if opt.params is not None else e.params
        tcs = (opt.testcase,) if opt.testcase is not None else e.testcases
        extra = _variant_params(e, opt)
        out += [Job(e, tc, {**p, **extra}, s) for p in psets for tc in tcs for s in seeds]
    return out, broken


def _variant_params(entry: Entry, opt: Options) -> dict[str, int]:
    """The variant's parameters that ``entry``'s top module declares.

    A block without a ``Tmr``/``Ecc`` parameter (match_bank_ram) is the same
    RTL in every variant and runs unchanged.
    """
    from siftqual.ground.variants import parameters

    wanted = parameters(opt.variant)
    if not wanted:
        return {}
    top = next((s for s in entry.sources if Path(s).stem == entry.toplevel), None)
    if top is None:
        return {}
    text = (opt.rtl_root / top).read_text()
    return {k: v for k, v in wanted.items() if re.search(rf"parameter\s+\w+\s+{k}\b", text)}


def _bound(entry: Entry) -> list[str]:
    """The modules under ``entry``'s toplevel that the cover bind file binds into.

    A source set is a whole core, so the toplevel's hierarchy is what counts:
    the modules named in its file, and in theirs, transitively.
    """
    by_stem = {Path(s).stem: DEFAULT_RTL_ROOT / s for s in entry.sources}
    seen, todo = set(), [entry.toplevel]
    while todo:
        m = todo.pop()
        if m in seen or m not in by_stem:
            continue
        seen.add(m)
        text = re.sub(r"//[^\n]*|/\*.*?\*/", "", by_stem[m].read_text(), flags=re.DOTALL)
        todo += [s for s in by_stem if s not in seen and re.search(rf"\b{s}\b", text)]
    return [m for m in BOUND_MODULES if m in seen]


def _sources(entry: Entry, rtl_root: Path, coverage: bool = False) -> list[Path]:
    srcs = [(rtl_root / s).resolve() for s in entry.sources]
    if coverage and _bound(entry):
        srcs.append(COVER_BINDS)
    return srcs


def coverage_args(entry: Entry) -> list[str]:
    """Verilator options of ``entry``'s coverage build: the flags and the bind defines."""
    defines = [f"+define+SIFTQUAL_COVER_{m.upper()}" for m in _bound(entry)]
    return [*jobs.COVERAGE_ARGS, *defines]


def _shape(job: Job) -> tuple[str, tuple[str, ...], str]:
    """What makes two jobs' builds the same but for the internals control file."""
    return job.entry.toplevel, job.entry.sources, json.dumps(job.params, sort_keys=True)


def open_internals(selected: list[Job]) -> Callable[[Job], bool]:
    """Whether each job's build opens the internals: its entry asks, or another's does.

    A shape whose upset tests need the internals build gets that one build for
    all its jobs (the control file only makes the TMR copies and RAM arrays
    visible, the behaviour is the same), instead of a second build of the same
    RTL: on the hardened variant that saves match_top's largest compile.
    """
    shapes = {_shape(j) for j in selected if j.entry.internals}
    return lambda job: job.entry.internals or _shape(job) in shapes


def _build_dir(
    job: Job,
    rtl_root: Path,
    waves: bool,
    coverage: bool = False,
    internals: bool | None = None,
) -> Path:
    srcs = _sources(job.entry, rtl_root, coverage)
    cov = coverage_args(job.entry) if coverage else None
    internals = job.entry.internals if internals is None else internals
    key = jobs.build_key(job.entry.toplevel, srcs, job.params, waves, cov, internals)
    tag = ("-int" if internals else "") + ("-cov" if coverage else "") + ("-waves" if waves else "")
    return BUILD_ROOT / f"{job.entry.toplevel}-{key}{tag}"


def reproduce_command(job: Job, opt: Options) -> str:
    """The one command that re-runs ``job`` alone, with waves."""
    cmd = [
        "siftqual",
        "regress",
        "--test",
        job.entry.name,
        "--testcase",
        job.testcase,
        "--seed",
        str(job.seed),
        "--params",
        params_text(job.params),
    ]
    if opt.variant != "base":
        cmd += ["--variant", opt.variant]
    if opt.coverage:
        cmd.append("--coverage")
    if opt.rtl_root.resolve() != DEFAULT_RTL_ROOT.resolve():
        cmd += ["--rtl-root", str(opt.rtl_root.resolve())]
    return shlex.join([*cmd, "--waves"])


class _Progress:
    """A rich progress bar on a terminal, one plain line per finished job otherwise."""

    def __init__(self, total: int, title: str) -> None:
        self.total, self.done = total, 0
        self.tty = sys.stdout.isatty()
        self._bar: Any = None
        if self.tty:
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
            )

            self._bar = Progress(
                TextColumn("{task.description}", style="bold"),
                BarColumn(),
                MofNCompleteColumn(),
                TimeElapsedColumn(),
                transient=False,
            )
            self._bar.start()
            self._task = self._bar.add_task(title, total=total)
        else:
            print(f"{title}: {total} job(s)", flush=True)

    def line(self, text: str) -> None:
        """A message that does not disturb the bar."""
        if self._bar is not None:
            self._bar.console.print(text, markup=False, highlight=False)
        else:
            print(text, flush=True)

    def advance(self, r: Result) -> None:
        """One job finished."""
        self.done += 1
        text = f"[{self.done}/{self.total}] {r.status.upper():7} {r.id} ({r.duration:.1f} s)"
        if r.status != "pass":
            text += f": {r.message}"
        if self._bar is not None:
            self._bar.advance(self._task)
            if r.status != "pass":
                self.line(text)
        else:
            print(text, flush=True)

    def close(self) -> None:
        """Stop the bar (leaves the final state on screen)."""
        if self._bar is not None:
            self._bar.stop()


def _spec(
    job: Job, build_dir: Path, out: Path, waves: bool, coverage: bool = False
) -> dict[str, Any]:
    tag = f"{job.id}.waves" if waves else job.id
    cov = {"coverage": str(out / "coverage" / f"{tag}.dat")} if coverage else {}
    return {
        **cov,
        "id": job.id,
        "module": job.entry.module,
        "test_dir": str(job.entry.test_dir),
        "testcase": job.testcase,
        "toplevel": job.entry.toplevel,
        "build_dir": str(build_dir),
        "params": job.params,
        "seed": job.seed,
        "timeout": job.entry.timeout * (3 if waves else 1),  # tracing slows the simulator
        "log": str(out / "logs" / f"{tag}.log"),
        "work_dir": str(out / "work" / tag),
        "waves": waves,
    }


def _batch_spec(group: list[Job], build_dir: Path, out: Path, coverage: bool) -> dict[str, Any]:
    """One spec for the testcases of one entry, shape and seed (``--batch``)."""
    j0 = group[0]
    if len(group) == 1:
        return _spec(j0, build_dir, out, False, coverage)
    p = params_text(j0.params).replace(",", "_").replace("=", "")
    name = f"{j0.entry.name}.batch.{p}.s{j0.seed}"
    spec = _spec(j0, build_dir, out, False, coverage)
    spec.update(
        id=name,
        ids=[j.id for j in group],
        testcases=[j.testcase for j in group],
        timeout=sum(j.entry.timeout for j in group),
        log=str(out / "logs" / f"{name}.log"),
        work_dir=str(out / "work" / name),
    )
    if coverage:
        spec["coverage"] = str(out / "coverage" / f"{name}.dat")
    return spec


def _specs(runnable: list[tuple[Job, Path]], out: Path, opt: Options) -> list[dict[str, Any]]:
    """A spec per job, or per batch of one entry, shape and seed with ``opt.batch``."""
    if not opt.batch or opt.waves:
        return [_spec(j, b, out, opt.waves, opt.coverage) for j, b in runnable]
    groups: dict[tuple[str, Path, str, int], list[Job]] = {}
    for j, b in runnable:
        groups.setdefault((j.entry.name, b, params_text(j.params), j.seed), []).append(j)
    return [_batch_spec(g, key[1], out, opt.coverage) for key, g in groups.items()]


def _crashed(spec: dict[str, Any], exc: BaseException) -> list[dict[str, Any]]:
    """The results of a spec whose runner itself raised (a worker lost, a full disk)."""
    return jobs.failed_results(spec, "error", f"job runner failed: {type(exc).__name__}: {exc}")


def _run_local(specs: list[dict[str, Any]], n: int) -> Iterator[dict[str, Any]]:
    # Threads suffice: each job is its own simulator process, the thread only waits.
    with ThreadPoolExecutor(max_workers=max(1, n)) as pool:
        futures = {pool.submit(jobs.run_job, s): s for s in specs}
        for f in as_completed(futures):
            try:
                yield from f.result()
            except Exception as exc:
                yield from _crashed(futures[f], exc)


def _run_dask(specs: list[dict[str, Any]], client: Any) -> Iterator[dict[str, Any]]:
    from distributed import as_completed as dask_completed

    # pure=False and a unique key: a re-run is a new task, never a cached result.
    stamp = time.time_ns()
    futures = {
        client.submit(jobs.run_job, s, key=f"regress-{s['id']}-{stamp}", pure=False): s
        for s in specs
    }
    for f in dask_completed(list(futures)):
        try:
            yield from f.result()
        except Exception as exc:  # a killed worker, or run_job raising on it
            yield from _crashed(futures[f], exc)


def run_specs(
    specs: list[dict[str, Any]], opt: Options, client: Any = None
) -> Iterator[dict[str, Any]]:
    """Results of ``specs`` in completion order, on ``client``'s cluster or locally."""
    if not specs:
        return iter(())
    if client is not None:
        return _run_dask(specs, client)
    return _run_local(specs, opt.jobs)


def _junit(results: list[Result], path: Path, profile: str) -> None:
    xml = JUnitXml(name=f"siftqual regress {profile}")
    suites: dict[str, TestSuite] = {}
    for r in results:
        suite = suites.setdefault(r.test, TestSuite(r.test))
        label = f"{r.testcase}[{params_text(r.params)},seed={r.seed}]"
        case = TestCase(
            name="testlist" if r.testcase == "testlist" else label,
            classname=f"regress.{r.test}",
            time=round(r.duration, 3),
        )
        if r.status == "fail":
            case.result = [Failure(r.message or "failed")]
        elif r.status == "skip":
            case.result = [Skipped(r.message or "skipped")]
        elif r.status in ("error", "timeout"):
            case.result = [Error(r.message or r.status, type_=r.status)]
        out = f"log: {r.log}"
        if r.reproduce:
            out += f"\nreproduce: {r.reproduce}"
        if r.waves:
            out += f"\nwaves: {r.waves}"
        case.system_out = out
        suite.add_testcase(case)
    for s in suites.values():
        s.update_statistics()
        xml.add_testsuite(s)
    xml.update_statistics()
    xml.write(str(path), pretty=True)


def run(entries: list[Entry], opt: Options) -> tuple[int, list[Result], Path]:
    """The whole regression; (exit status, results, output folder).

    Exit status 0 when every selected job passed, 1 otherwise (a failing,
    erroring or timed-out job, a failed build, or an entry that cannot run).
    """
    out = opt.out
    if out is None:
        stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
        name = _selection(opt)
        out = BUILD_ROOT / f"{name}-{stamp}"
    out = out.resolve()
    (out / "logs").mkdir(parents=True, exist_ok=True)
    if not opt.rtl_root.is_dir():
        raise SiftqualError(f"--rtl-root {opt.rtl_root}: no such directory")
    selected, broken = select(entries, opt)
    if not selected and not broken and not not_scheduled(entries, opt):
        raise SiftqualError(f"profile {opt.profile}: no test selected")
    # Connect before building: an unreachable scheduler should cost seconds, not builds.
    if not opt.dask:
        return _run(entries, opt, out, selected, broken, None)
    with dask_cluster.client(opt.dask, opt.jobs) as client:
        return _run(entries, opt, out, selected, broken, client)


def _run(
    entries: list[Entry],
    opt: Options,
    out: Path,
    selected: list[Job],
    broken: list[Entry],
    client: Any,
) -> tuple[int, list[Result], Path]:
    t_start = time.monotonic()
    title = f"regress {_selection(opt)}"
    results: list[Result] = []
    # Entries for other variants: one line each, no job, no result row.
    unscheduled = not_scheduled(entries, opt)
    for e in unscheduled:
        print(
            f"not scheduled on variant {opt.variant}: {e.name} (runs on {', '.join(e.variants)})",
            flush=True,
        )

    for e in broken:
        msg = f"testlist entry {e.name}: {e.error}"
        results.append(
            Result(f"{e.name}.testlist", e.name, "testlist", {}, 0, "error", 0.0, None, msg, "")
        )

    # One build per distinct shape; jobs of a failed build become errors.
    builds: dict[Path, list[Job]] = {}
    opened = open_internals(selected)
    for j in selected:
        bdir = _build_dir(j, opt.rtl_root, opt.waves, opt.coverage, opened(j))
        builds.setdefault(bdir, []).append(j)
    runnable: list[tuple[Job, Path]] = []
    progress = _Progress(len(selected), title)
    say = progress.line
    for bdir, bjobs in builds.items():
        j0 = bjobs[0]
        t0 = time.monotonic()
        err = jobs.build(
            j0.entry.toplevel,
            _sources(j0.entry, opt.rtl_root, opt.coverage),
            j0.params,
            bdir,
            out / "builds" / f"{bdir.name}.log",
            waves=opt.waves,
            coverage=coverage_args(j0.entry) if opt.coverage else None,
            internals=opened(j0),
        )
        say(
            f"build {j0.entry.toplevel} {params_text(j0.params)} -> {bdir.relative_to(REPO)}"
            f" ({time.monotonic() - t0:.1f} s){' FAILED' if err else ''}"
        )
        for j in bjobs:
            if err is None:
                runnable.append((j, bdir))
            else:
                blog = str(out / "builds" / f"{bdir.name}.log")
                r = Result(
                    j.id, j.entry.name, j.testcase, j.params, j.seed, "error", 0.0, None, err, blog
                )
                results.append(r)
                progress.advance(r)

    by_id = {j.id: j for j, _ in runnable}
    specs = _specs(runnable, out, opt)
    try:
        for raw in run_specs(specs, opt, client):
            j = by_id[raw["id"]]
            r = Result(
                id=j.id,
                test=j.entry.name,
                testcase=j.testcase,
                params=j.params,
                seed=j.seed,
                status=raw["status"],
                duration=raw["duration"],
                sim_time_ns=raw["sim_time_ns"],
                message=raw["message"],
                log=raw.get("log") or str(out / "logs" / f"{j.id}.log"),
                waves=raw.get("waves"),
                coverage=raw.get("coverage"),
            )
            results.append(r)
            progress.advance(r)
    finally:
        progress.close()

    failing = [r for r in results if r.status not in OK and r.testcase != "testlist"]
    if failing and opt.rerun_failures and not opt.waves:
        _rerun_with_waves(failing, by_id, opt, out, print)
    for r in failing:
        if r.reproduce is None and r.id in by_id:
            r.reproduce = reproduce_command(by_id[r.id], opt)

    results.sort(key=lambda r: r.id)
    _junit(results, out / "junit.xml", _selection(opt))
    counts = {
        s: sum(r.status == s for r in results) for s in ("pass", "skip", "fail", "error", "timeout")
    }
    summary = {
        "profile": opt.profile,
        "test": "+".join(test_names(opt)) or None,
        "rtl_root": str(opt.rtl_root.resolve()),
        "executor": f"dask {opt.dask}" if opt.dask else f"local -j {opt.jobs}",
        "duration_s": round(time.monotonic() - t_start, 2),
        "counts": counts,
        "variant": opt.variant,
        "not_scheduled": [{"test": e.name, "variants": list(e.variants)} for e in unscheduled],
        "builds": [str(b) for b in builds],
        "coverage": str(out / "coverage") if opt.coverage else None,
        "results": [asdict(r) for r in results],
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    bad = [r for r in results if r.status not in OK]
    skipped = f", {counts['skip']} skipped" if counts["skip"] else ""
    print(
        f"{title}: {counts['pass']} passed{skipped}, {counts['fail']} failed,"
        f" {counts['error']} error(s), {counts['timeout']} timed out"
        f" in {summary['duration_s']:.1f} s; results in {out}"
    )
    for r in results:
        if r.status == "skip":
            print(f"SKIP {r.id}: {r.message}")
    if opt.coverage:
        dats = len({r.coverage for r in results if r.coverage is not None})
        print(f"coverage: {dats} coverage.dat file(s) in {out / 'coverage'}")
    if opt.waves:
        for r in results:
            if r.waves:
                print(f"waves {r.id}: {r.waves}")
    for r in bad:
        print(f"{r.status.upper()} {r.id}: {r.message}")
        if r.reproduce:
            print(f"  reproduce: {r.reproduce}")
        if r.waves:
            again = f" (re-run at this seed: {r.waves_status})" if r.waves_status else ""
            print(f"  waves: {r.waves}{again}")
        elif r.waves_status:
            print(f"  waves: none ({r.waves_status})")
    return (1 if bad else 0), results, out


def _rerun_with_waves(
    failing: list[Result],
    by_id: dict[str, Job],
    opt: Options,
    out: Path,
    say: Callable[[str], None],
) -> None:
    """Re-run each failing job at its seed on an FST waves build, locally."""
    todo = [(r, by_id[r.id]) for r in failing if r.id in by_id]
    specs = []
    built: dict[Path, str | None] = {}  # one waves build per shape, however many failed
    for r, j in todo:
        bdir = _build_dir(j, opt.rtl_root, True)
        if bdir not in built:
            built[bdir] = jobs.build(
                j.entry.toplevel,
                _sources(j.entry, opt.rtl_root),
                j.params,
                bdir,
                out / "builds" / f"{bdir.name}.log",
                waves=True,
                internals=j.entry.internals,
            )
        err = built[bdir]
        if err is not None:
            r.waves_status = f"waves build failed: {err}"
            continue
        specs.append(_spec(j, bdir, out, True))
    if not specs:
        return
    say(f"re-running {len(specs)} failing job(s) with FST waves")
    rows = {r.id: r for r, _ in todo}
    # Locally even under --dask: the waves must land in this machine's output folder.
    for raw in _run_local(specs, opt.jobs):
        r = rows[raw["id"]]
        r.waves = raw.get("waves")
        r.waves_status = raw["status"]
