"""Code coverage: ``siftqual regress --coverage`` and ``siftqual coverage code``.

Two real coverage regressions of a small block (match_kp_filter, two
testcases at seed 1 on one coverage build) feed every test; about a
minute on 2 cores when the build is fresh, 20 s when it is cached.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from siftqual.coverage import code
from siftqual.uvm_env.regress import jobs, runner, testlist

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

# Shares the regress tests' build root; one pytest worker builds it.

TOOL = code.tool_path()


#: Two testcases of one build: different streams, so the counts differ.
TESTCASES = ("suppression_and_limit", "malformed_streams")


@pytest.fixture(scope="module")
def kp_runs(tmp_path_factory: pytest.TempPathFactory) -> list[tuple[int, list, Path]]:
    """Two kp_filter testcases at seed 1 on one coverage build, one regression each."""
    if "kp_runs" not in _ONCE:
        _ONCE["kp_runs"] = _kp_runs(tmp_path_factory)
    return _ONCE["kp_runs"]


# Cached per process: an xdist worker tears module and session fixtures down
# whenever its queue runs dry (nextitem None) and sets them up again for its
# next batch; the cache keeps the expensive run to one per worker.
_ONCE: dict[str, list[tuple[int, list, Path]]] = {}


def _kp_runs(tmp_path_factory: pytest.TempPathFactory) -> list[tuple[int, list, Path]]:
    done = []
    for tc in TESTCASES:
        opt = runner.Options(
            test="kp_filter",
            testcase=tc,
            seed=1,
            coverage=True,
            jobs=1,
            out=tmp_path_factory.mktemp(f"cov-{tc}"),
            rerun_failures=False,
        )
        done.append(runner.run(testlist.load(), opt))
    return done


@pytest.fixture(scope="module")
def merged(kp_runs: list[tuple[int, list, Path]], tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("cov-merged")
    dirs = [str(o / "coverage") for _, _, o in kp_runs]
    assert code.main([*dirs, "-o", str(out)]) == 0
    return out


def test_coverage_build_is_its_own_folder() -> None:
    """The coverage flags are in the build key: a normal build is never reused."""
    entries = testlist.load()
    [job, *_] = runner.select(entries, runner.Options(test="kp_filter"))[0]
    normal = runner._build_dir(job, runner.DEFAULT_RTL_ROOT, False)
    cov = runner._build_dir(job, runner.DEFAULT_RTL_ROOT, False, coverage=True)
    assert normal != cov and cov.name.endswith("-cov") and not normal.name.endswith("-cov")
    args = runner.coverage_args(job.entry)
    assert set(jobs.COVERAGE_ARGS) <= set(args)
    assert "+define+SIFTQUAL_COVER_MATCH_KP_FILTER" in args
    assert runner.COVER_BINDS in runner._sources(job.entry, runner.DEFAULT_RTL_ROOT, True)
    assert runner.COVER_BINDS not in runner._sources(job.entry, runner.DEFAULT_RTL_ROOT)
    # a block the bind file does not touch compiles no bind file
    [bank, *_] = runner.select(entries, runner.Options(test="bank_ram"))[0]
    assert runner.COVER_BINDS not in runner._sources(bank.entry, runner.DEFAULT_RTL_ROOT, True)


def test_coverage_run_writes_one_dat_per_job(kp_runs: list[tuple[int, list, Path]]) -> None:
    """Each job's coverage.dat lands in OUT/coverage/<job-id>.dat (REQ-MATCH-2, REQ-MATCH-3).

    The SVA covers of match_kp_filter are user points, and the testcase
    that drives suppression and the feature limit hits theirs.
    """
    for status, results, out in kp_runs:
        assert status == 0
        dats = sorted((out / "coverage").glob("*.dat"))
        assert [d.stem for d in dats] == sorted(r.id for r in results)
        assert all(r.coverage == str(out / "coverage" / f"{r.id}.dat") for r in results)
        summary = json.loads((out / "summary.json").read_text())
        assert summary["coverage"] == str(out / "coverage")
        assert all(Path(b).name.endswith("-cov") for b in summary["builds"])
    points = code.read_dat(next((kp_runs[0][2] / "coverage").glob("*.dat")))
    types = {p.get("t") for p in points}
    assert {"line", "branch", "toggle", "user"} <= types
    covers = {p.get("o"): c for p, c in points.items() if p.get("t") == "user"}
    assert set(covers) == {
        "cov_bank_swap",
        "cov_suppressed",
        "cov_over_limit",
        "cov_limit_reached",
        "cov_sof_without_eof",
    }
    assert covers["cov_suppressed"] > 0 and covers["cov_over_limit"] > 0
    assert covers["cov_limit_reached"] > 0


def test_merge_holds_every_point_and_adds_the_counts(
    kp_runs: list[tuple[int, list, Path]], merged: Path
) -> None:
    """The merge of the two runs has each run's points, every count the sum."""
    runs = [code.read_dat(d) for _, _, o in kp_runs for d in (o / "coverage").glob("*.dat")]
    assert len(runs) == 2
    total = code.read_dat(merged / "merged.dat")
    for run in runs:
        assert set(run) <= set(total)
    assert all(total[p] == sum(r.get(p, 0) for r in runs) for p in total)
    # different streams: the sum is not just twice one run, and it covers more
    assert any(runs[0].get(p, 0) != runs[1].get(p, 0) for p in total)
    hit = [{p for p, c in r.items() if c} for r in runs]
    merged_hit = {p for p, c in total.items() if c}
    assert merged_hit == hit[0] | hit[1] and len(merged_hit) > max(map(len, hit))


def test_summary_lists_modules_with_holes(merged: Path) -> None:
    """summary.json: the schema the report and the closure checker read."""
    s = json.loads((merged / "summary.json").read_text())
    assert s["runs"] == 2 and s["types"] == ["line", "toggle", "branch", "user"]
    if TOOL is not None:
        assert s["tool"].startswith("verilator_coverage ")
    assert Path(s["merged"]).is_file() and Path(s["lcov"]).is_file()
    mods = {m["module"]: m for m in s["modules"]}
    assert {"match_kp_filter", "prim_tmr_reg", "match_kp_filter_cover"} <= set(mods)
    assert not any("__" in name for name in mods)  # parameterized copies folded
    kp = mods["match_kp_filter"]
    assert kp["file"].endswith("match_kp_filter.sv")
    for t in s["types"]:
        assert s["total"][t]["total"] == sum(m[t]["total"] for m in s["modules"])
        for m in s["modules"]:
            assert 0 <= m[t]["covered"] <= m[t]["total"]
    assert kp["line"]["total"] > 0 and kp["toggle"]["total"] > 0 and kp["branch"]["total"] > 0
    assert kp["holes"]
    assert all({"type", "file", "line", "what", "points"} <= set(h) for h in kp["holes"])
    assert all(not Path(h["file"]).is_absolute() for h in kp["holes"])  # repository-relative
    # every uncovered point is in a hole (none cut off: the closure waives by them)
    uncovered = sum(kp[t]["total"] - kp[t]["covered"] for t in s["types"])
    assert sum(h["points"] for h in kp["holes"]) == uncovered
    toggles = [h for h in kp["holes"] if h["type"] == "toggle"]
    assert all(h["points"] == len(h["bits"]) and "[" not in h["what"] for h in toggles)
    assert len({(h["file"], h["line"], h["what"]) for h in toggles}) == len(toggles)
    # the bind file's own logic is not design code: only its covers count
    cover = mods["match_kp_filter_cover"]
    assert cover["user"]["total"] == 5 and cover["toggle"]["total"] == 0
    # the two testcases together hit every kp_filter cover (REQ-KPS-2: SOF closes a frame)
    assert cover["user"]["covered"] == 5 and cover["holes"] == []
    # holes in order: covers and code first, toggles last
    order = [code.HOLE_ORDER.index(h["type"]) for h in kp["holes"]]
    assert order == sorted(order)


def test_lcov_has_source_file_records(merged: Path) -> None:
    text = (merged / "lcov.info").read_text()
    sf = [ln[3:] for ln in text.splitlines() if ln.startswith("SF:")]
    assert any(f.endswith("match_kp_filter.sv") for f in sf)
    assert "DA:" in text and text.count("end_of_record") == len(sf)


def test_python_merger_gives_the_tools_points(
    kp_runs: list[tuple[int, list, Path]], merged: Path, tmp_path: Path
) -> None:
    """The fallback merger: the same points and counts, the same summary."""
    if TOOL is None:
        pytest.skip("no verilator_coverage to compare with")
    code.merge([o / "coverage" for _, _, o in kp_runs], tmp_path, python=True)
    assert code.read_dat(tmp_path / "merged.dat") == code.read_dat(merged / "merged.dat")
    a = json.loads((tmp_path / "summary.json").read_text())
    b = json.loads((merged / "summary.json").read_text())
    assert a["modules"] == b["modules"] and a["total"] == b["total"]
    assert "SF:" in (tmp_path / "lcov.info").read_text()


@pytest.mark.parametrize(
    ("setup", "message"),
    [
        ("missing", "no such directory"),
        ("empty", "no *.dat under"),
        ("garbage", "not a Verilator coverage.dat"),
    ],
)
def test_mistakes_are_one_line(
    setup: str, message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    d = tmp_path / "in"
    if setup != "missing":
        d.mkdir()
    if setup == "garbage":
        (d / "x.dat").write_text("hello\n")
    assert code.main([str(d), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("siftqual: error: ") and message in err and err.count("\n") == 1


def test_file_of_another_clone_is_named_relative_to_this_one() -> None:
    """REQ-TX-1: coverage built in another checkout names the same holes (its files are
    found by their tail); a file of no checkout keeps its recorded path."""
    other = "/somewhere/else/siftqual/dut/match/rtl/match_tx.sv"
    assert code._rel(other) == "dut/match/rtl/match_tx.sv"
    assert code._rel("/nowhere/at/all.sv") == "/nowhere/at/all.sv"
