"""Functional coverage (sampled in dut/dv/fcov.py, merged by siftqual.coverage.functional):
covergroups hit the bins the SPEC corners name, the merge adds the hits of runs, and a
real pyuvm run writes its database.

REQ-MATCH-1, REQ-MATCH-2, REQ-MATCH-3, REQ-MATCH-5, REQ-MATCH-6, REQ-TX-1, REQ-REG-1,
REQ-SYS-3, REQ-HARD-7, REQ-FI-4."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from siftqual.cli import main
from siftqual.coverage import functional as fc
from siftqual.dut.dv import fcov
from siftqual.fault_injection.faults import Fault
from siftqual.fault_injection.store import ResultRow, Store
from siftqual.ground.cocotb_build import PARAMS_ENV
from siftqual.ground.paths import REPO_ROOT

CFG = {
    "replaced": 0,
    "dropped": 0,
    "feature_limit": 8,
    "match_threshold": 100,
    "suppress_radius": 3,
    "ratio_enable": False,
    "limit_max": 64,
}


def frame(cov: fcov.FunctionalCoverage, i: int, kp: int, sup: int = 0, d1=(), d2=(), **cfg):
    cov.sample_frame(i, kp, sup, list(d1), list(d2), **{**CFG, **cfg})


def test_features_per_frame_bins_around_the_limit() -> None:
    """REQ-MATCH-3: 0, 1, limit-1, limit and over the limit each land in their own bin."""
    cov = fcov.FunctionalCoverage()
    for i, n in enumerate([0, 1, 4, 7, 8, 9, 30]):
        frame(cov, i, n)
    assert cov.hits()["features"] == {
        "count.zero": 1,
        "count.one": 1,
        "count.between": 1,
        "count.limit_minus_1": 1,
        "count.limit": 1,
        "count.over_limit": 2,
    }


def test_budget_decisions_per_frame() -> None:
    """REQ-MATCH-3: room for all, a victim replaced, a candidate dropped; one frame may hit
    both of the last two."""
    cov = fcov.FunctionalCoverage()
    frame(cov, 0, 5)
    frame(cov, 1, 30, replaced=4)
    frame(cov, 2, 30, replaced=2, dropped=7)
    frame(cov, 3, 30, dropped=1)
    assert cov.hits()["budget"] == {
        "decision.room": 1,
        "decision.replaced": 2,
        "decision.dropped": 2,
    }


def test_search_distance_against_the_threshold_and_ties() -> None:
    """REQ-MATCH-6: below, at-1, at, at+1, above; REQ-MATCH-5: d2 == d1 is a tie."""
    cov = fcov.FunctionalCoverage()
    d1 = [3, 99, 100, 101, 500, 100]
    d2 = [9, 99, 120, 101, 600, 100]
    frame(cov, 0, 6, d1=d1, d2=d2)
    h = cov.hits()
    assert h["threshold"] == {
        "d1.below": 1,
        "d1.at_minus_1": 1,
        "d1.at": 2,
        "d1.at_plus_1": 1,
        "d1.above": 1,
    }
    assert h["ties"] == {"d2.tie": 3, "d2.no_tie": 3}


def test_suppression_banks_and_configuration() -> None:
    """REQ-MATCH-2 suppressed per frame, REQ-MATCH-1 bank n mod 2 after the first frame,
    REQ-REG-1/REQ-SYS-3 the registers a frame ran with, crossed threshold x ratio."""
    cov = fcov.FunctionalCoverage()
    frame(cov, 0, 3, sup=0)
    frame(cov, 1, 3, sup=1, match_threshold=fcov.DEFAULT_MATCH_THRESHOLD, ratio_enable=True)
    frame(cov, 2, 3, sup=5, match_threshold=(1 << 18) - 1, suppress_radius=15)
    frame(cov, 3, 3, sup=2, match_threshold=0, suppress_radius=0, feature_limit=64)
    h = cov.hits()
    assert h["suppression"] == {"frame.none": 1, "frame.one": 1, "frame.several": 2}
    assert h["banks"] == {"write.first_frame": 1, "write.bank_0": 1, "write.bank_1": 2}
    c = h["config"]
    assert (c["match_threshold.low"], c["match_threshold.default"]) == (1, 1)
    assert (c["match_threshold.max"], c["match_threshold.zero"]) == (1, 1)
    assert c["match_threshold.high"] == 0
    assert (c["suppress_radius.default"], c["suppress_radius.max"]) == (2, 1)
    assert c["suppress_radius.zero"] == 1
    assert (c["feature_limit.small"], c["feature_limit.limit_max"]) == (3, 1)
    assert (c["ratio.on"], c["ratio.off"]) == (1, 3)
    assert c["threshold_x_ratio.default/on"] == 1
    assert c["threshold_x_ratio.default/off"] == 0
    assert c["threshold_x_ratio.low/off"] == 1


def test_transport_and_hardened() -> None:
    """REQ-TX-1: stalls and waits seen or not; REQ-HARD-7 sampled only if HW_VARIANT != 0."""
    cov = fcov.FunctionalCoverage()
    cov.sample_transport(12, 0)
    assert cov.sample_hardened(0, 5, 5, 5) is False
    assert cov.sample_hardened(3, 1, 0, 7) is True
    h = cov.hits()
    assert h["transport"] == {
        "eth_stall.none": 0,
        "eth_stall.some": 1,
        "kp_wait.none": 1,
        "kp_wait.some": 0,
    }
    assert h["hardened"]["variant.tmr_ecc"] == 1
    assert sum(h["hardened"].values()) == 4  # one sample of four coverpoints
    assert h["hardened"]["ecc_corrected.nonzero"] == h["hardened"]["tmr_mismatch.zero"] == 1
    # Counters never read: only the variant is sampled.
    assert cov.sample_hardened(1, None, None, None) is True
    h = cov.hits()["hardened"]
    assert h["variant.tmr"] == 1 and sum(h.values()) == 5


def test_unknown_label_is_an_error_not_a_silent_miss() -> None:
    """REQ-FI-4: an outcome outside the bins raises instead of being dropped."""
    cov = fcov.FunctionalCoverage()
    with pytest.raises(ValueError, match="no bin"):
        cov.sample_campaign([{"site_class": "memory", "outcome": "exploded"}])


def _campaign(path: Path, rows: list[tuple[str, str]]) -> Path:
    store = Store(path)
    sites = {f"s{i}": (cls, "struct") for i, (cls, _) in enumerate(rows)}
    store.add_faults([Fault(i, f"s{i}", 0, (1,), 10) for i in range(len(rows))], sites)
    for i, (_, outcome) in enumerate(rows):
        store.add_result(ResultRow(i, outcome, "done", 10, True, True, True, False, (), 0.1))
    store.close()
    return path


def test_merge_adds_hits_of_runs_and_campaigns(tmp_path: Path) -> None:
    """REQ-MATCH-3, REQ-FI-4: two runs' hits add up; campaigns cross site_class x outcome."""
    a = fcov.FunctionalCoverage()
    frame(a, 0, 0)
    frame(a, 1, 8)
    a.export(tmp_path / "runs" / "a.xml")
    b = fcov.FunctionalCoverage()
    frame(b, 0, 8)
    b.export(tmp_path / "runs" / "sub" / "b.xml")
    db = _campaign(
        tmp_path / "c.sqlite",
        [("memory", "masked"), ("memory", "sdc"), ("control", "masked"), ("memory", "sdc")],
    )
    doc = fc.merge([tmp_path / "runs"], tmp_path / "out", [db])
    assert doc["runs"] == 2
    assert doc["tool"].startswith("cocotb-coverage ")
    groups = {g["name"]: g for g in doc["covergroups"]}
    assert list(groups) == list(fcov.GROUPS)
    feat = {b["name"]: b for b in groups["features"]["bins"]}
    assert feat["count.limit"]["hits"] == 2 and feat["count.limit"]["covered"]
    assert feat["count.zero"]["hits"] == 1
    assert not feat["count.one"]["covered"] and "count.one" in groups["features"]["holes"]
    assert groups["features"]["requirements"] == ["REQ-MATCH-3"]
    assert groups["features"]["coverage"] == pytest.approx(2 / 6, abs=1e-3)
    camp = {b["name"]: b["hits"] for b in groups["campaign"]["bins"]}
    assert camp["class_x_outcome.memory/sdc"] == 2
    assert camp["class_x_outcome.control/masked"] == 1
    assert camp["class_x_outcome.control/sdc"] == 0
    assert groups["campaign"]["requirements"] == ["REQ-FI-4"]
    # The document on disk is the returned one, and its totals add up.
    on_disk = json.loads((tmp_path / "out" / "functional.json").read_text())
    assert on_disk == doc
    bins = [b for g in doc["covergroups"] for b in g["bins"]]
    assert doc["total"]["bins"] == len(bins)
    assert doc["total"]["covered"] == sum(b["covered"] for b in bins)
    for b in bins:
        assert set(b) == {"name", "hits", "at_least", "covered"}
        assert b["covered"] == (b["hits"] >= b["at_least"])
    # The merged database is cocotb-coverage's own XML: it reads back the same.
    assert fc.read_xml(tmp_path / "out" / "functional.xml") == doc["covergroups"]


def test_merge_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """REQ-MATCH-3: `siftqual coverage merge`; no database at all is one error line, exit 2."""
    a = fcov.FunctionalCoverage()
    frame(a, 0, 1)
    a.export(tmp_path / "runs" / "a.xml")
    assert main(["coverage", "merge", str(tmp_path / "runs"), "-o", str(tmp_path / "o")]) == 0
    doc = json.loads((tmp_path / "o" / "functional.json").read_text())
    assert doc["runs"] == 1
    # Merged again into a folder inside the runs' folder: its own output is not a run.
    for _ in range(2):
        out = tmp_path / "runs" / "merged"
        assert main(["coverage", "merge", str(tmp_path / "runs"), "-o", str(out)]) == 0
        again = json.loads((out / "functional.json").read_text())
        assert again["runs"] == 1 and again["total"] == doc["total"]
    (tmp_path / "empty").mkdir()
    capsys.readouterr()
    assert main(["coverage", "merge", str(tmp_path / "empty"), "-o", str(tmp_path / "o2")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("siftqual: error: ") and err.count("\n") == 1
    (tmp_path / "bad.xml").write_text("not xml")
    assert main(["coverage", "merge", str(tmp_path / "bad.xml"), "-o", str(tmp_path / "o3")]) == 2


def test_merge_counts_runs_in_a_folder_below_the_output(tmp_path: Path) -> None:
    """REQ-MATCH-3: make qualify's layout, runs in OUT/functional-runs/<variant>/ merged
    into OUT: every run counts (an earlier merge dropped them all), and merging twice
    gives the same document (the merge's own files are not runs)."""
    out = tmp_path / "coverage"
    for i, variant in enumerate(("base", "hardened")):
        c = fcov.FunctionalCoverage()
        frame(c, 0, i)
        c.export(out / "functional-runs" / variant / f"run{i}.xml")
    first = fc.merge([out / "functional-runs"], out)
    assert first["runs"] == 2
    assert fc.merge([out / "functional-runs"], out) == first
    assert fc.merge([out], out)["runs"] == 2


def test_run_file_names_are_unique_per_job() -> None:
    """REQ-MATCH-1: one file per testcase, shape and seed (and process)."""
    env = {
        "COCOTB_TEST_FILTER": r"\.SmokeRealImagesTest$",
        PARAMS_ENV: '{"LimitMax": 64, "P": 1}',
        "COCOTB_RANDOM_SEED": "3",
    }
    name = fcov.run_file_name(env)
    assert name.startswith("SmokeRealImagesTest.LimitMax64_P1.s3.") and name.endswith(".xml")


@pytest.mark.sim
@pytest.mark.slow  # a whole pyuvm regression job; make qualify writes the real database
def test_a_real_pyuvm_run_writes_its_database(tmp_path: Path) -> None:
    """REQ-MATCH-1, REQ-MATCH-3, REQ-TX-1: `siftqual regress` with SIFTQUAL_COVERAGE_DIR set
    (relative) leaves one database per job, and the merge of it has the run's frames."""
    env = {k: v for k, v in os.environ.items() if k != "PYTEST_CURRENT_TEST"}
    env[fcov.COVERAGE_DIR_ENV] = "cov"  # relative to the regression's directory
    cmd = [sys.executable, "-m", "siftqual.cli", "regress", "--test", "uvm_smoke"]
    cmd += ["--testcase", "SmokeRealImagesTest", "--out", str(tmp_path / "reg")]
    p = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=1200)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    files = list((tmp_path / "cov").glob("SmokeRealImagesTest.LimitMax64_P1.s1.*.xml"))
    assert len(files) == 1, list((tmp_path / "cov").iterdir())
    doc = fc.merge([tmp_path / "cov"], tmp_path / "merged")
    groups = {g["name"]: {b["name"]: b["hits"] for b in g["bins"]} for g in doc["covergroups"]}
    assert sum(groups["features"].values()) >= 2  # a frame per image
    assert groups["banks"]["write.first_frame"] == 1
    assert sum(groups["transport"].values()) == 2  # sampled once per run, two coverpoints
    assert sum(groups["hardened"].values()) == 0  # the base build
    assert (REPO_ROOT / "coverage" / "__init__.py").exists() is False


def test_campaign_site_classes_are_the_fault_injection_classes() -> None:
    """REQ-FI-4: the campaign covergroup's site-class bins are exactly the classes the
    fault-injection code gives its sites (the outcomes come from Outcome itself)."""
    from siftqual.fault_injection.sites import CLASSES

    assert fcov.SITE_CLASSES == CLASSES
