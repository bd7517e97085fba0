"""Builds and jobs of a regression: what runs on a worker.

Everything a job needs travels in a JSON-able dict (a *spec*), and
:func:`run_job` is a plain module-level function, so the same code runs in
a local thread pool and on a ``dask.distributed`` worker (which imports it
by name).  The simulation itself runs in a child process
(``python -m siftqual.uvm_env.regress._sim``): a crash or a hang of the
simulator then costs one job, never the worker, and a timeout can kill the
child's whole process group.  A spec may carry a *batch*: several testcases
of one entry, shape and seed (``ids``/``testcases``) run in one simulator,
one result each (``siftqual regress --batch``).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from siftqual.ground.cocotb_build import BUILD_ARGS as COCOTB_BUILD_ARGS
from siftqual.ground.cocotb_build import PARAMS_ENV, build_lock, ports_vlt
from siftqual.ground.lifeline import PARENT_ENV
from siftqual.ground.toolchain import verilator_env

#: The cocotb tests' build options (ports-only VPI access, the RTL's assertions, parameter
#: checks that fail the build): a regression job simulates exactly what a block test does.
BUILD_ARGS = list(COCOTB_BUILD_ARGS)
#: A waves build adds FST tracing; cocotb's verilator.cpp opens dump.fst when VM_TRACE_FST.
WAVES_ARGS = ["--trace-fst", "--trace-structs"]
#: A coverage build: line (with branch points), toggle and user (SVA ``cover
#: property``) coverage, the types siftqual.coverage.code reports.  Expression
#: coverage is left out: no figure uses it, and at match_top hardened it adds
#: 70 % more counters and 12 % more C++ to compile.  The model writes
#: coverage.dat into its working directory (the job's work folder) when the
#: simulation ends.
COVERAGE_ARGS = ["--coverage-line", "--coverage-toggle", "--coverage-user"]
#: Name of the file a coverage build's simulator writes in its working directory.
COVERAGE_FILE = "coverage.dat"
#: The control file of an internals build (testlist ``internals: true``): the TMR
#: copies and the RAM arrays open to VPI for upset injection, as
#: dut/match/dv/match_dv.py ``internals_vlt`` writes it for the pytest builds.
INTERNALS_VLT = (
    "`verilator_config\n"
    'public_flat_rw -module "prim_tmr_reg" -var "q*_q"\n'
    'public_flat_rw -module "match_bank_ram" -var "mem"\n'
)


def internals_vlt(build_dir: Path) -> Path:
    """Write :data:`INTERNALS_VLT` into ``build_dir`` (unchanged files are not rewritten)."""
    path = build_dir / "internals.vlt"
    build_dir.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != INTERNALS_VLT:  # rewriting would rebuild
        path.write_text(INTERNALS_VLT)
    return path


def build_key(
    toplevel: str,
    sources: list[Path],
    params: dict[str, int],
    waves: bool,
    coverage: list[str] | None = None,
    internals: bool = False,
) -> str:
    """Short hash naming the build directory of one (toplevel, sources, params, waves).

    ``coverage`` is None for a normal build (whose key is unchanged), else
    the coverage build's extra Verilator options (flags and defines).
    ``internals``: the build adds :data:`INTERNALS_VLT` (a key of its own;
    a normal build's key is unchanged).
    """
    args = BUILD_ARGS + (WAVES_ARGS if waves else [])
    if coverage is not None:
        args = args + coverage
    shape: dict[str, Any] = {
        "top": toplevel,
        "src": [str(s) for s in sources],
        "params": dict(sorted(params.items())),
        "args": args,
    }
    if internals:
        shape["internals"] = INTERNALS_VLT
    text = json.dumps(shape, sort_keys=True)
    return hashlib.sha1(text.encode()).hexdigest()[:12]


#: Where an lz4.h may be found when liblz4-dev is not installed (Debian's
#: Verilator package ships one for its own FST writer).
_LZ4_HEADERS = [Path("/usr/include/lz4.h"), Path("/usr/share/verilator/include/gtkwave/lz4.h")]
_LIB_DIRS = [Path("/usr/lib/x86_64-linux-gnu"), Path("/usr/lib64"), Path("/usr/lib")]


def _lz4_args(build_dir: Path) -> list[str]:
    """Verilator options that let the FST writer find lz4 without liblz4-dev.

    Verilator 5.049's FST writer includes <lz4.h> and links -llz4; many
    hosts carry only the runtime liblz4.so.1.  A shim folder in the build
    directory holds a header and a liblz4.so link to the runtime library.
    """
    if Path("/usr/include/lz4.h").is_file() and any((d / "liblz4.so").exists() for d in _LIB_DIRS):
        return []
    header = next((h for h in _LZ4_HEADERS if h.is_file()), None)
    lib = next((d / "liblz4.so.1" for d in _LIB_DIRS if (d / "liblz4.so.1").exists()), None)
    if header is None or lib is None:
        return []  # the build then fails and its log names lz4.h; install liblz4-dev
    shim = build_dir / "lz4shim"
    shim.mkdir(parents=True, exist_ok=True)
    if not (shim / "lz4.h").exists():
        (shim / "lz4.h").write_bytes(header.read_bytes())
    link = shim / "liblz4.so"
    if not link.is_symlink():
        link.symlink_to(lib)
    return ["-CFLAGS", f"-I{shim}", "-LDFLAGS", f"-L{shim} -Wl,-rpath,{lib.parent}"]


def build(
    toplevel: str,
    sources: list[Path],
    params: dict[str, int],
    build_dir: Path,
    log: Path,
    waves: bool = False,
    coverage: list[str] | None = None,
    internals: bool = False,
) -> str | None:
    """Verilate and compile one shape into ``build_dir``; None, or why it failed.

    ``coverage``: extra Verilator options of a coverage build (None: none).
    ``internals``: add :data:`INTERNALS_VLT` to the sources (upset injection).

    The cocotb runner's make step is incremental, so an unchanged build is
    a few seconds' check, not a rebuild.
    """
    from cocotb_tools.runner import get_runner

    os.environ.update(verilator_env())
    log.parent.mkdir(parents=True, exist_ok=True)
    missing = [str(s) for s in sources if not s.is_file()]
    if missing:
        log.write_text(f"missing sources: {missing}\n")
        return f"missing source {missing[0]}"
    runner = get_runner("verilator")
    vlts = [ports_vlt(build_dir, toplevel)]
    if internals:
        vlts.append(internals_vlt(build_dir))
    try:
        with build_lock(build_dir):
            runner.build(
                sources=[*vlts, *sources],
                hdl_toplevel=toplevel,
                build_dir=build_dir,
                parameters=params,
                build_args=BUILD_ARGS
                + (WAVES_ARGS + _lz4_args(build_dir) if waves else [])
                + list(coverage or []),
                waves=waves,
                log_file=log,
            )
    except (SystemExit, Exception) as exc:  # the runner exits on a failed command
        return f"build of {toplevel} {params} failed ({exc}); see {log}"
    return None


def _sim_time_ns(case: ET.Element) -> float | None:
    """Simulated time of one cocotb result testcase, from its attributes or properties."""
    if "sim_time_ns" in case.attrib:
        return float(case.attrib["sim_time_ns"])
    props = {p.get("name"): p.get("value") for p in case.iter("property")}
    if props.get("sim_time_ns") is not None:
        return float(props["sim_time_ns"])
    start, stop = props.get("sim_time_start"), props.get("sim_time_stop")
    if start is not None and stop is not None:
        return float(stop) - float(start)
    return None


def _parse_results(path: Path, testcase: str) -> tuple[str, float | None, str, float | None]:
    """(status, sim time, message, wall seconds) of ``testcase`` in a cocotb results file."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError):
        return "error", None, "no cocotb results (the simulator did not finish)", None
    cases = [c for c in root.iter("testcase") if c.get("name") == testcase]
    if not cases:
        return "error", None, f"testcase {testcase} did not run", None
    case = cases[0]
    sim = _sim_time_ns(case)
    seconds = float(case.attrib["time"]) if "time" in case.attrib else None
    for tag, status in (("failure", "fail"), ("error", "error")):
        el = case.find(tag)
        if el is not None:
            msg = (el.get("message") or el.text or tag).strip().splitlines()
            return status, sim, msg[0][:300] if msg else tag, seconds
    el = case.find("skipped")
    if el is not None:
        # Only a test's own run-time skip (pytest.skip(reason), which cocotb 2.1
        # scores as skipped) gets here: a testcase named in the filter ignores
        # a decorator's skip=True.  Reported with its reason, never as a pass.
        msg = (el.get("message") or el.text or "").strip().splitlines()
        return "skip", sim, msg[0][:300] if msg else "testcase skipped", seconds
    return "pass", sim, "", seconds


def _skip_reason(log: Path, testcase: str) -> str | None:
    """The reason a skipped testcase gave, from cocotb's "skipping <test>: <reason>" line.

    cocotb's results file holds only "Test was skipped"; the log has the reason.
    """
    try:
        text = log.read_text(errors="replace")
    except OSError:
        return None
    ansi = re.compile(r"\x1b\[[0-9;]*m")
    m = re.search(rf"skipping\s+\S*\b{re.escape(testcase)}: (.+)", ansi.sub("", text))
    return m.group(1).strip()[:300] if m else None


def _kill_group(proc: subprocess.Popen[bytes]) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)


def failed_results(
    spec: dict[str, Any], status: str, message: str, duration: float = 0.0
) -> list[dict[str, Any]]:
    """The same non-result for every testcase of ``spec`` (a timeout, a lost runner)."""
    return [
        {
            "id": i,
            "status": status,
            "duration": duration,
            "sim_time_ns": None,
            "message": message,
            "waves": None,
            "coverage": None,
            "log": spec["log"],
        }
        for i in batch_ids(spec)
    ]


def batch_ids(spec: dict[str, Any]) -> list[str]:
    """The job ids a spec runs: its batch, or its one job."""
    return list(spec.get("ids") or [spec["id"]])


def batch_testcases(spec: dict[str, Any]) -> list[str]:
    """The testcases a spec runs, in the order of :func:`batch_ids`."""
    return list(spec.get("testcases") or [spec["testcase"]])


def run_job(spec: dict[str, Any]) -> list[dict[str, Any]]:
    """Run the spec's testcases at its seed on a finished build; one result dict each.

    ``spec`` keys: id, module, test_dir, testcase, toplevel, build_dir,
    params, seed, timeout, log, work_dir, waves, and optionally coverage
    (where to copy the coverage build's coverage.dat) and a batch (``ids``
    and ``testcases``, run in one simulator; ``timeout`` is then the
    batch's).  A result holds id, status (pass/skip/fail/error/timeout),
    duration (s), sim_time_ns, message, waves (the FST path when recorded),
    coverage (the copied .dat, or None; a batch's one file for each of its
    testcases) and log.  A testcase that a batch's simulator did not reach
    (an earlier one ended it) is an error.
    """
    work = Path(spec["work_dir"])
    work.mkdir(parents=True, exist_ok=True)
    results = work / "results.xml"
    results.unlink(missing_ok=True)
    (work / COVERAGE_FILE).unlink(missing_ok=True)  # never collect a previous run's points
    log = Path(spec["log"])
    log.parent.mkdir(parents=True, exist_ok=True)
    env = verilator_env()
    env["COCOTB_RANDOM_SEED"] = str(spec["seed"])
    env["RANDOM_SEED"] = str(spec["seed"])
    env[PARAMS_ENV] = json.dumps(spec["params"])
    # Under pytest the cocotb runner changes behaviour (relative paths refused,
    # pytest-style reporting); a job must run the same wherever it is started.
    env.pop("PYTEST_CURRENT_TEST", None)
    # The child must resolve the same siftqual as this process, even where
    # the worker's current directory differs.
    env["PYTHONPATH"] = os.pathsep.join([p for p in sys.path if p])
    # Functional coverage databases (siftqual.coverage.functional): the variable
    # passes through with the environment; made absolute, since the child runs
    # in the job's own work_dir.
    if env.get("SIFTQUAL_COVERAGE_DIR"):
        env["SIFTQUAL_COVERAGE_DIR"] = str(Path(env["SIFTQUAL_COVERAGE_DIR"]).resolve())
    env[PARENT_ENV] = str(os.getpid())  # the child ends when this process dies
    cmd = [sys.executable, "-m", "siftqual.uvm_env.regress._sim", json.dumps(spec)]
    t0 = time.monotonic()
    with log.open("w") as out:
        out.write(f"# job {spec['id']}\n# {' '.join(cmd[:3])} '<spec>'\n")
        out.flush()
        proc = subprocess.Popen(
            cmd, stdout=out, stderr=subprocess.STDOUT, env=env, start_new_session=True
        )
        try:
            proc.wait(timeout=spec["timeout"])
        except subprocess.TimeoutExpired:
            _kill_group(proc)
            proc.wait()
            msg = f"timed out after {spec['timeout']:g} s"
            return failed_results(spec, "timeout", msg, time.monotonic() - t0)
    wall = time.monotonic() - t0
    fst = work / "dump.fst"
    cov = _collect_coverage(spec, work)
    cases = batch_testcases(spec)
    out_rows = []
    for job_id, testcase in zip(batch_ids(spec), cases, strict=True):
        status, sim, msg, seconds = _parse_results(results, testcase)
        if status == "pass" and proc.returncode != 0:
            status, msg = "error", f"simulator exited with status {proc.returncode}"
        if status == "skip":
            msg = _skip_reason(log, testcase) or msg
        out_rows.append(
            {
                "coverage": cov,
                "id": job_id,
                "status": status,
                # One testcase: the job's wall time; in a batch, cocotb's own per test.
                "duration": wall if len(cases) == 1 or seconds is None else seconds,
                "sim_time_ns": sim,
                "message": msg,
                "waves": str(fst) if spec.get("waves") and fst.exists() else None,
                "log": str(log),
            }
        )
    return out_rows


def _collect_coverage(spec: dict[str, Any], work: Path) -> str | None:
    """Copy the job's coverage.dat to ``spec["coverage"]``; its path, or None."""
    dest = spec.get("coverage")
    dat = work / COVERAGE_FILE
    if not dest or not dat.is_file():
        return None
    Path(dest).parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(dat, dest)
    return str(dest)
