"""The regression runner end to end: smoke green, dask equal, broken RTL red.

One block's smoke jobs and shared builds keep this near 3 minutes on 2 cores;
the whole smoke profile is the nightly set's (and ``make qualify``'s).
"""

from __future__ import annotations

import json
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from junitparser import Error, Failure, JUnitXml

from siftqual.uvm_env.regress import cli, runner, testlist

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

# The tests share one smoke run and its builds: keep them on one pytest worker.

REPO = Path(__file__).resolve().parents[3]
PY = [sys.executable, "-m", "siftqual.uvm_env.regress"]


def _regress(*args: str, cwd: Path = REPO) -> subprocess.CompletedProcess[str]:
    """``siftqual regress ARGS`` as a separate process (its exit status and output)."""
    return subprocess.run(
        [*PY, *args], cwd=cwd, capture_output=True, text=True, timeout=600, check=False
    )


def _statuses(out: Path) -> dict[str, str]:
    summary = json.loads((out / "summary.json").read_text())
    return {r["id"]: r["status"] for r in summary["results"]}


#: The part of the smoke profile these tests run: one small block's testcases
#: and seeds (the whole profile runs in ``make qualify`` and the nightly set).
MINI = ["--profile", "smoke", "--test", "kp_filter"]


@pytest.fixture(scope="module")
def smoke(tmp_path_factory: pytest.TempPathFactory) -> tuple[int, Path]:
    if "smoke" not in _ONCE:
        out = tmp_path_factory.mktemp("smoke")
        _ONCE["smoke"] = (cli.main([*MINI, "-j", "2", "--out", str(out)]), out)
    return _ONCE["smoke"]


# Cached per process: an xdist worker tears module and session fixtures down
# whenever its queue runs dry (nextitem None) and sets them up again for its
# next batch; the cache keeps the expensive run to one per worker.
_ONCE: dict[str, tuple[int, Path]] = {}


def test_testlist_loads_and_expands() -> None:
    entries = testlist.load()
    names = [e.name for e in entries]
    assert len(names) == len(set(names))
    jobs, broken = runner.select(entries, runner.Options(profile="smoke"))
    assert jobs and not broken
    kp = [j for j in jobs if j.entry.name == "kp_filter"]
    # testcases x seeds, one parameter set
    assert len(kp) == len(kp[0].entry.testcases) * len(kp[0].entry.seeds)
    more, _ = runner.select(entries, runner.Options(profile="smoke", seeds=3))
    assert len(more) > len(jobs)
    one, _ = runner.select(
        entries,
        runner.Options(test="top", testcase="corners", seed=7, params={"LimitMax": 64, "P": 1}),
    )
    assert [(j.testcase, j.seed, j.params) for j in one] == [
        ("corners", 7, {"LimitMax": 64, "P": 1})
    ]


def _green(status: int, out: Path) -> None:
    assert status == 0
    st = _statuses(out)
    assert st and set(st.values()) == {"pass"}
    xml = JUnitXml.fromfile(str(out / "junit.xml"))
    assert xml.tests == len(st) and xml.failures == 0 and xml.errors == 0
    for row in json.loads((out / "summary.json").read_text())["results"]:
        assert Path(row["log"]).is_file()
        assert row["sim_time_ns"] and row["sim_time_ns"] > 0


def test_smoke_jobs_are_green(smoke: tuple[int, Path]) -> None:
    _green(*smoke)
    assert len(_statuses(smoke[1])) > 1


@pytest.mark.slow  # every block and the pyuvm smoke: minutes of builds
def test_the_whole_smoke_profile_is_green(tmp_path: Path) -> None:
    _green(cli.main(["--profile", "smoke", "-j", "2", "--out", str(tmp_path)]), tmp_path)


def test_dask_local_cluster_gives_the_same_results(smoke: tuple[int, Path], tmp_path: Path) -> None:
    from distributed import LocalCluster

    with LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        status = cli.main([*MINI, "--dask", cluster.scheduler_address, "--out", str(tmp_path)])
    assert status == smoke[0] == 0
    assert _statuses(tmp_path) == _statuses(smoke[1])
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["executor"].startswith("dask tcp://127.0.0.1:")


@pytest.mark.slow  # a second cluster of the same jobs; the local cluster's test stays
def test_dask_jobqueue_cluster_spec_gives_the_same_results(
    smoke: tuple[int, Path], tmp_path: Path
) -> None:
    """--dask SPEC.yaml: a dask-jobqueue cluster (its local stand-in, which runs each
    batch job's script as a process) sized by the spec and torn down after."""
    spec = tmp_path / "cluster.yaml"
    spec.write_text(
        "scheduler: jobqueue-local\njobs: 2\nwait: 300\n"
        "cluster: {cores: 1, processes: 1, memory: 2GB}\n"
    )
    status = cli.main([*MINI, "--dask", str(spec), "--out", str(tmp_path / "o")])
    assert status == smoke[0] == 0
    assert _statuses(tmp_path / "o") == _statuses(smoke[1])


def test_bad_cluster_spec_is_one_line(tmp_path: Path) -> None:
    spec = tmp_path / "cluster.yaml"
    spec.write_text("scheduler: torque\n")
    res = _regress("--dask", str(spec), "--out", str(tmp_path / "o"))
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "scheduler must be one of" in lines[0], res.stderr


def test_batches_give_the_same_results(smoke: tuple[int, Path], tmp_path: Path) -> None:
    """--batch: one simulator per entry, shape and seed, still one result per testcase."""
    status = cli.main([*MINI, "--batch", "-j", "2", "--out", str(tmp_path)])
    _green(status, tmp_path)
    assert _statuses(tmp_path) == _statuses(smoke[1])
    rows = json.loads((tmp_path / "summary.json").read_text())["results"]
    entry = next(e for e in testlist.load() if e.name == "kp_filter")
    # One log (one simulator) per seed, naming every testcase of its batch.
    logs = {row["log"] for row in rows}
    assert len(logs) == len(entry.seeds) < len(rows)
    for log in logs:
        text = Path(log).read_text(errors="replace")
        assert all(t in text for t in entry.testcases), log


def test_broken_rtl_goes_red_and_the_reproduce_command_reproduces(tmp_path: Path) -> None:
    rtl = tmp_path / "dut"
    shutil.copytree(REPO / "dut", rtl, ignore=shutil.ignore_patterns("__pycache__"))
    filt = rtl / "match" / "rtl" / "match_kp_filter.sv"
    text = filt.read_text()
    # The suppression circle's boundary: a keypoint exactly at radius r is suppressed
    # (<= r^2, REQ-MATCH-2); '<' lets it through.
    good = "({1'b0, dx2} + {1'b0, dy2} <= {1'b0, r2})"
    assert text.count(good) == 1
    filt.write_text(text.replace(good, good.replace("<=", "<")))

    out = tmp_path / "red"
    # One testcase (the one that meets the boundary): one job, one re-run with waves.
    res = _regress(
        *("--test", "kp_filter", "--testcase", "suppression_and_limit", "--seed", "1"),
        *("--rtl-root", str(rtl), "--out", str(out)),
    )
    assert res.returncode == 1, res.stdout + res.stderr
    xml = JUnitXml.fromfile(str(out / "junit.xml"))
    assert xml.failures >= 1
    failed = [
        c.name for s in xml for c in s if any(isinstance(r, Failure | Error) for r in c.result)
    ]
    assert any(n.startswith("suppression_and_limit") for n in failed), failed

    commands = re.findall(r"^  reproduce: (.+)$", res.stdout, re.M)
    assert commands, res.stdout
    waves = re.findall(r"^  waves: (\S+\.fst)", res.stdout, re.M)
    assert waves and all(Path(w).is_file() for w in waves), res.stdout
    argv = shlex.split(commands[0])
    assert argv[:2] == ["siftqual", "regress"] and "--waves" in argv
    # The printed command as is, through the venv's siftqual when it has `regress`.
    exe = Path(sys.executable).with_name("siftqual")
    wired = (
        exe.is_file()
        and "regress"
        in subprocess.run([str(exe), "--help"], capture_output=True, text=True, check=False).stdout
    )
    argv = [str(exe), *argv[1:]] if wired else [*PY, *argv[2:]]
    again = tmp_path / "again"
    rep = subprocess.run(
        [*argv, "--out", str(again)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert rep.returncode == 1, rep.stdout + rep.stderr
    st = _statuses(again)
    assert len(st) == 1 and next(iter(st.values())) == "fail"
    assert list((again / "work").glob("*/dump.fst")), "the reproduction records no FST"


@pytest.mark.parametrize(
    "args, message",
    [
        (["--profile", "weekly"], "invalid choice"),
        (["--seeds", "0"], "positive integer"),
        (["--params", "LimitMax"], "expected K=V"),
        (["--test", "no_such_test"], "no such testlist entry"),
        (["--rtl-root", "/no/such/dir"], "no such directory"),
    ],
)
def test_bad_option_is_one_line(args: list[str], message: str, tmp_path: Path) -> None:
    res = _regress(*args, "--out", str(tmp_path / "o"))
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("siftqual: error: "), res.stderr
    assert message in lines[0]


_ENTRY = "{name: a, module: m, toplevel: t, sources: [x.sv], testcases: [c]"
BAD_TESTLISTS = {
    "unknown key": (f"tests:\n  - {_ENTRY}, colour: red}}\n", "tests[0] (a): unknown key"),
    "missing field": (
        "tests:\n  - {name: a, module: m, sources: [x.sv], testcases: [c]}\n",
        "tests[0] (a): missing 'toplevel'",
    ),
    "bad profile": (
        f"tests:\n  - {_ENTRY}, profiles: [weekly]}}\n",
        "tests[0] (a): unknown profile(s) weekly",
    ),
    "bad params": (
        f"tests:\n  - {_ENTRY}, params: [{{P: four}}]}}\n",
        "tests[0] (a): parameter P must be an integer",
    ),
    "duplicate": (f"tests:\n  - {_ENTRY}}}\n  - {_ENTRY}}}\n", "duplicate name 'a'"),
    "not yaml": ("tests: [\n", "not valid YAML"),
}


@pytest.mark.parametrize("case", list(BAD_TESTLISTS))
def test_bad_testlist_is_one_line(case: str, tmp_path: Path) -> None:
    text, message = BAD_TESTLISTS[case]
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    res = _regress("--testlist", str(path), "--out", str(tmp_path / "o"))
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("siftqual: error: "), res.stderr
    assert message in lines[0], lines[0]


def test_missing_module_fails_that_entry_only(tmp_path: Path) -> None:
    path = tmp_path / "tl.yaml"
    path.write_text(
        "tests:\n"
        "  - {name: later, module: not_written_yet, test_dir: uvm_env/env, toplevel: match_top,"
        " sources: [match/rtl/match_top.sv], testcases: [SmokeRealImagesTest],"
        " profiles: [smoke]}\n"
    )
    entries = testlist.load(path)
    assert entries[0].error and "not_written_yet" in entries[0].error
    out = tmp_path / "o"
    res = _regress("--testlist", str(path), "--out", str(out))
    assert res.returncode == 1
    assert "testlist entry later" in res.stdout
    assert _statuses(out) == {"later.testlist": "error"}
    assert JUnitXml.fromfile(str(out / "junit.xml")).errors == 1


def test_testcases_are_found_through_the_entry_modules_siblings(tmp_path: Path) -> None:
    """An entry module made by entry_points lists test classes of its siblings: their
    names are found there, and a misspelt one is still that entry's error."""
    path = tmp_path / "tl.yaml"
    entry = (
        "  - {{name: {n}, module: siftqual.uvm_env.env.dog_cocotb_tests, test_dir: uvm_env/env,"
        " toplevel: dog_pyramid, sources: [dog/rtl/dog_pyramid.sv], testcases: [{tc}]}}\n"
    )
    path.write_text(
        "tests:\n"
        + entry.format(n="good", tc="DogSmokeTest")
        + entry.format(n="bad", tc="DogSmokTest")
    )
    good, bad = testlist.load(path)
    assert good.error is None
    assert bad.error and "DogSmokTest" in bad.error


def test_timeout_kills_the_job(smoke: tuple[int, Path], tmp_path: Path) -> None:
    # Reuses the smoke profile's kp_filter build; half a second is far below its run time.
    path = tmp_path / "tl.yaml"
    path.write_text(
        "sources: {match: siftqual:match:top}\n"
        "tests:\n"
        "  - {name: slow, module: test_match_kp_filter, toplevel: match_kp_filter,"
        " sources: match,"
        " testcases: [suppression_and_limit], params: [{LimitMax: 64}], profiles: [smoke],"
        " timeout: 0.5}\n"
    )
    out = tmp_path / "o"
    res = _regress("--testlist", str(path), "--no-rerun", "--out", str(out))
    assert res.returncode == 1, res.stdout + res.stderr
    assert set(_statuses(out).values()) == {"timeout"}
    xml = JUnitXml.fromfile(str(out / "junit.xml"))
    assert xml.errors == 1


def test_unreachable_dask_scheduler_is_one_line(tmp_path: Path) -> None:
    res = _regress("--dask", "tcp://127.0.0.1:1", "--out", str(tmp_path / "o"))
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "cannot connect" in lines[0], res.stderr
