"""`siftqual report` from small fixture inputs (no simulation, no synthesis).

The campaign section is the statistics of dut/SPEC.md REQ-FI-6 (rates with
95 % intervals, AVF, FIT); the zero-claims are those of the hardened
variant (REQ-HARD-1, REQ-HARD-4: no SDC, no uncorrectable error).
"""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path

import pytest
from junitparser import JUnitXml

from siftqual.cli import main
from siftqual.ground.errors import SiftqualError
from siftqual.reports.certification import generate, spec_requirements

#: Requirement groups of the matching core (RTL); the others are the model's front end.
CORE = {"MATCH", "TX", "KPS", "STAT", "REG"}
SECTIONS = (
    "Document identification and scope",
    "Configuration identification",
    "Requirements traceability matrix",
    "Regression results",
    "Functional and code coverage",
    "Fault-injection campaigns",
    "Synthesis resources",
    "Performance",
    "Waivers, open items and non-conformances",
)


def _rate(k: int, n: int) -> dict:
    p = k / n
    return {"k": k, "n": n, "p": p, "lo": max(p - 0.05, 0.0), "hi": min(p + 0.05, 1.0)}


def _campaign(variant: str, sdc: int, upper: float, n: int = 200) -> dict:
    counts = {
        "masked": n - sdc,
        "latent": 0,
        "sdc": sdc,
        "detected_corrected": 0,
        "detected_uncorrectable": 0,
        "hang": 0,
        "crash": 0,
    }
    rates = {k: _rate(v, n) for k, v in counts.items()}
    fit = {"nominal": 100.0 + sdc, "lo": 50.0, "hi": 300.0 + sdc, "by_structure": {}}
    return {
        "label": variant,
        "database": f"{variant}.sqlite",
        "identity": {
            "variant": variant,
            "seed": 7,
            "model": "sbu",
            "protections": ["ecc", "tmr"] if variant == "hardened" else [],
            "workload": {},
        },
        "injections_planned": n,
        "injections_done": n,
        "selected_bits": 1000,
        "sites_selected": 10,
        "statistics": {
            "injections": n,
            "counts": counts,
            "rates": {"overall": rates},
            "failure": {**_rate(sdc, n), "one_sided_upper": upper},
            "avf": {"ring_buffer": {**_rate(sdc, n), "bits": 900}},
            "uninjected_structures": {"tx_buffer": {"bits": 100, "avf": 1.0}},
            "sample_size": {"required": 9604, "sufficient": False, "achieved_margin": 0.07},
        },
        "fit": {"geo": fit, "leo": fit},
        "zero_claims": {
            "sdc": {"count": sdc, "one_sided_upper": upper},
            "detected_uncorrectable": {"count": 0, "one_sided_upper": upper},
        },
    }


def _regress(folder: Path, variant: str, failed: bool = False) -> None:
    folder.mkdir(parents=True)
    results = []
    for i, case in enumerate(("ties", "threshold_and_ratio_corners")):
        status = "fail" if failed and i == 0 else "pass"
        results.append(
            {
                "id": f"engine.{case}.LimitMax64.s1",
                "test": "engine",
                "testcase": case,
                "seed": 1,
                "status": status,
                "duration": 1.5,
                "message": "assertion failed: d1" if status == "fail" else "",
                "reproduce": "siftqual regress --test engine.ties --seed 1 --waves"
                if status == "fail"
                else None,
            }
        )
    counts = {
        "pass": sum(r["status"] == "pass" for r in results),
        "fail": int(failed),
        "error": 0,
        "timeout": 0,
    }
    summary = {
        "profile": "smoke",
        "executor": "local -j 1",
        "duration_s": 3.0,
        "counts": counts,
        "results": results,
    }
    (folder / "summary.json").write_text(json.dumps(summary))
    cases = "".join(
        f'<testcase name="{r["testcase"]}" classname="regress.engine" time="1.5">'
        + ('<failure message="assertion failed"/>' if r["status"] == "fail" else "")
        + "</testcase>"
        for r in results
    )
    (folder / "junit.xml").write_text(
        f'<?xml version="1.0"?><testsuites><testsuite name="engine" tests="2">{cases}'
        "</testsuite></testsuites>"
    )
    (folder / "command.txt").write_text(f"siftqual regress --variant {variant} --out x\n")


def _qualify(root: Path, failed: bool = False, upper: float = 0.0005) -> Path:
    """A complete qualify folder whose verdict is a pass unless told otherwise."""
    _regress(root / "regress" / "base", "base")
    _regress(root / "regress" / "hardened", "hardened", failed)
    control = {
        **_campaign("base", 5, 0.1),
        "label": "base [control]",
        "database": "x/base-control.sqlite",
    }
    camps = {"campaigns": [_campaign("base", 60, 0.4), control, _campaign("hardened", 0, upper)]}
    (root / "campaigns").mkdir()
    (root / "campaigns" / "campaigns.json").write_text(json.dumps(camps))
    # Each campaign's own summary (siftqual campaign writes <database>.json): the base
    # campaign's has no throughput (a resumed run that injected nothing new).
    for name, seconds in (("hardened", 36.0), ("base-control", 90.0), ("base", None)):
        own = {"campaign": {"variant": name.split("-")[0], "seed": 7}}
        if seconds is not None:
            own["throughput"] = {"injections": 200, "seconds": seconds, "per_hour": 1.0}
        (root / "campaigns" / f"{name}.json").write_text(json.dumps(own))
    res = {
        "lut": 1000,
        "ff": 2000,
        "bram": 8,
        "dsp": 0,
        "percent": {"lut": 0.4, "ff": 0.4, "bram": 0.5, "dsp": 0.0},
        "parameters": {"LimitMax": 64, "P": 1},
        "tmr": {"registers": 0, "voted_bits": 0, "kept_ff": 0},
    }
    synth = {
        "results": [
            {**res, "target": "xc7k410t", "variant": "base"},
            {**res, "target": "xc7k410t", "variant": "hardened", "ff": 5000},
        ],
        "overhead": {
            "xc7k410t": {
                "variants": {
                    "hardened": {
                        "ratio": {"lut": 1.1, "ff": 2.5, "bram": 1.0, "dsp": None},
                        "ff_per_voted_bit": 2.0,
                    }
                }
            }
        },
        "paper": {
            "matching_kintex7_410t": {
                "bram18_percent": 36.0,
                "ff": 2781,
                "lut_percent": 5.0,
                "features": 490,
            },
            "note": "Kintex-7 only",
        },
    }
    (root / "synth").mkdir()
    (root / "synth" / "synth.json").write_text(json.dumps(synth))
    cov = root / "coverage"
    (cov / "code").mkdir(parents=True)
    functional = {
        "tool": "cocotb-coverage",
        "runs": 4,
        "covergroups": [
            {
                "name": "cg_threshold",
                "requirements": ["REQ-MATCH-6"],
                "coverage": 1.0,
                "bins": [{"name": "below", "hits": 3, "at_least": 1, "covered": True}],
                "holes": [],
            },
            {
                "name": "cg_ratio",
                "requirements": ["REQ-MATCH-7"],
                "coverage": 0.5,
                "bins": [
                    {"name": "on", "hits": 2, "at_least": 1, "covered": True},
                    {"name": "tie", "hits": 0, "at_least": 1, "covered": False},
                ],
                "holes": ["tie"],
            },
        ],
        "total": {"bins": 3, "covered": 2, "percent": 66.7},
    }
    (cov / "functional.json").write_text(json.dumps(functional))
    code = {
        "tool": "verilator_coverage",
        "runs": 4,
        "types": ["line", "toggle"],
        "modules": [
            {
                "module": "match_engine",
                "file": "dut/match/rtl/match_engine.sv",
                "line": {"covered": 90, "total": 100},
                "toggle": {"covered": 50, "total": 80},
                "branch": {"covered": 9, "total": 10},
                "user": {"covered": 2, "total": 2},
                "holes": [
                    {"type": "line", "file": "match_engine.sv", "line": 42, "what": "else branch"}
                ],
            },
        ],
        "total": {"line": {"covered": 90, "total": 100}},
        "merged": "coverage/code/merged.dat",
        "lcov": "coverage/code/lcov.info",
    }
    (cov / "code" / "summary.json").write_text(json.dumps(code))
    # The matching core's requirements have a regress entry; the front end's only
    # pytest tests of the model (closure.json without "level": derived from the tests).
    reqs = [
        {
            "id": rid,
            "title": title,
            "tests": [
                {"id": "regress:engine.ties", "status": "pass"}
                if rid.split("-")[1] in CORE
                else {"id": "pytest:siftqual/model/tests/test_x.py::test_y", "status": "pass"}
            ],
            "coverpoints": [{"name": "cg_threshold", "covered": True, "percent": 100.0}],
            "status": "pass",
            "waiver": None,
        }
        for rid, title in spec_requirements()
    ]
    reqs[-1] = {**reqs[-1], "status": "waived", "waiver": "verified by analysis only"}
    m6 = next(i for i, r in enumerate(reqs) if r["id"] == "REQ-MATCH-7")
    reqs[m6] = {
        **reqs[m6],
        "status": "pass_with_waivers",
        "waiver": "ties need equal descriptors; covered by the model tests",
    }
    closure = {
        "requirements": reqs,
        "holes": [
            {
                "kind": "functional",
                "what": "cg_ratio.tie",
                "waived": True,
                "rationale": "ties need equal descriptors; covered by the model tests",
            }
        ],
        "closed": True,
        "problems": [],
    }
    (cov / "closure.json").write_text(json.dumps(closure))
    (root / "model").mkdir()
    model = {
        "pairs": [
            {
                "dataset": "homography",
                "name": "astronaut",
                "size": [640, 480],
                "model": {"matches": 10, "correct": 9, "precision": 0.9},
                "opencv": {"matches": 20, "correct": 18, "precision": 0.9},
                "model_seconds": 0.2,
            }
        ],
        "speed": {
            "frame": {"width": 2048, "height": 1088, "photo": "astronaut"},
            "repetitions": 1,
            "cpu_count": 2,
            "timings": {"model": {"median_s": 0.4, "min_s": 0.4}},
            "stages": {},
            "ratio_model_over_opencv": 0.6,
            "target": {"name": "model / OpenCV <= 1", "value": 0.6, "pass": True},
        },
    }
    (root / "model" / "summary.json").write_text(json.dumps(model))
    steps = [
        {
            "step": "SEU campaign (base)",
            "command": "siftqual campaign --variant base",
            "seconds": 50.0,
            "status": 0,
        },
        {
            "step": "SEU campaign (hardened)",
            "command": "siftqual campaign --variant hardened",
            "seconds": 36.0,
            "status": 0,
        },
        {
            "step": "synthesis (quick)",
            "command": "siftqual synth --quick",
            "seconds": 9.0,
            "status": 0,
        },
    ]
    (root / "commands.json").write_text(json.dumps(steps))
    (root / "pytest").mkdir()
    (root / "pytest" / "junit.xml").write_text(
        '<?xml version="1.0"?><testsuites><testsuite name="pytest" tests="2">'
        '<testcase classname="siftqual.model.tests.test_match" name="test_threshold" time="0.1"/>'
        '<testcase classname="siftqual.model.tests.test_match" name="test_slow" time="0">'
        '<skipped message="slow"/></testcase></testsuite></testsuites>'
    )
    return root


def _pages(pdf: Path) -> int:
    return len(re.findall(rb"/Type\s*/Page[^s]", pdf.read_bytes()))


@pytest.fixture(scope="module")
def passing(tmp_path_factory):
    root = _qualify(tmp_path_factory.mktemp("q"))
    out = root.parent / "report"
    return root, out, generate(out, root)


@pytest.fixture(scope="module")
def config(passing):
    """The configuration record of the first report, reused (git and hashing once)."""
    return json.loads((passing[1] / "summary.json").read_text())["configuration_record"]


def test_both_files_every_section_and_requirement(passing):
    root, out, summary = passing
    pdf = out / "report.pdf"
    assert pdf.read_bytes().startswith(b"%PDF")
    assert _pages(pdf) >= 8  # title, contents, one page per section at least
    outline = re.findall(rb"/Title \(([^)]*)\)", pdf.read_bytes())
    for i, title in enumerate(SECTIONS, start=1):  # numbered, bookmarked sections
        assert f"{i} {title}".encode() in outline
    html = (out / "report.html").read_text()
    for title in SECTIONS:
        assert title in html
    closure = json.loads((root / "coverage" / "closure.json").read_text())
    for r in closure["requirements"]:
        assert r["id"] in html
    assert "REQ-FI-6" in html  # the campaign section cites its requirement
    for png in summary["plots"]:
        assert (out / png).is_file()
        assert png in html
    assert summary["configuration"] in html
    assert "siftqual regress --variant hardened --out x" in html  # regress/hardened/command.txt
    assert "siftqual synth --quick" in html  # from commands.json


def test_pass_verdict_and_junit(passing):
    _, out, summary = passing
    assert summary["verdict"] == "pass", (summary["nonconformances"], summary["open_items"])
    s = json.loads((out / "summary.json").read_text())
    assert s["verdict"] == "pass"
    assert s["sections"]["requirements"]["pass"] == len(spec_requirements()) - 2
    assert s["sections"]["requirements"]["waived"] == 1
    assert s["sections"]["requirements"]["pass_with_waivers"] == 1
    assert s["sections"]["campaigns"]["fit"]["hardened"]["leo"]["mtbf_hours"] == 1e9 / 100.0
    # Each campaign's throughput is its own summary's, not another campaign's of the
    # same variant.
    rate = {r["campaign"]: r["per_hour"] for r in s["sections"]["campaigns"]["throughput"]}
    assert rate == {"base": None, "base [control]": 8000.0, "hardened": 20000.0}
    xml = JUnitXml.fromfile(str(out / "junit.xml"))
    suites = {suite.name: suite for suite in xml}
    assert {
        "requirements",
        "regression-base",
        "regression-hardened",
        "fault-campaigns",
        "synthesis",
        "functional-coverage",
        "code-coverage",
        "inputs",
        "model-tests",
    } <= set(suites)
    req = suites["requirements"]
    assert req.tests == len(spec_requirements())
    assert req.failures == 0 and req.skipped == 1  # the waived one, not the pass with waivers
    assert xml.failures == 0
    assert suites["model-tests"].tests == 2 and suites["model-tests"].skipped == 1


def _row(html: str, rid: str) -> str:
    """The traceability matrix row of ``rid`` in the HTML."""
    start = html.index(f"<td>{rid}</td>")
    return html[start : html.index("</tr>", start)]


def test_level_and_waiver_statuses_in_the_matrix(passing):
    """A requirement with only model tests reads 'model only', one with a regress entry
    'RTL'; a pass with coverage holes waived reads 'pass with waivers',
    is no open item, and keeps the verdict a pass."""
    _, out, summary = passing
    html = (out / "report.html").read_text()
    assert "model only" in _row(html, "REQ-RX-1") and "model only" in _row(html, "REQ-DOG-1")
    assert "<td>RTL</td>" not in _row(html, "REQ-BAYER-1")
    assert "<td>RTL</td>" in _row(html, "REQ-MATCH-1")
    assert "pass with waivers" in _row(html, "REQ-MATCH-7")
    levels = summary["sections"]["requirements"]["levels"]
    n_core = sum(1 for rid, _ in spec_requirements() if rid.split("-")[1] in CORE)
    assert levels == {"rtl": n_core, "model": len(spec_requirements()) - n_core, "none": 0}
    assert f"Verified on RTL: {n_core}; on the model only:" in html
    assert f"RTL {n_core}; model only {len(spec_requirements()) - n_core}" in html
    by = {r["id"]: r for r in summary["requirements"]}
    assert by["REQ-RX-1"]["level"] == "model" and by["REQ-MATCH-7"]["level"] == "rtl"
    assert not any(o["what"] == "REQ-MATCH-7" for o in summary["open_items"])
    assert summary["verdict"] == "pass"


def test_campaign_throughput_is_its_own(passing):
    """Two base campaigns: each shows its own summary's figures; one without a recorded
    throughput says so rather than borrowing a qualify step's time."""
    _, out, _ = passing
    html = (out / "report.html").read_text()
    table = html[html.index("Campaign throughput</h3>") :]
    table = table[: table.index("</table>")]
    control = table[table.index("base [control]") :]
    assert "90 s" in control[: control.index("</tr>")]
    assert "8000" in control[: control.index("</tr>")]
    base = table[table.index("<td>base</td>") :]
    assert "not recorded" in base[: base.index("</tr>")]


def test_a_stale_campaign_summary_is_an_error(tmp_path, config):
    root = _qualify(tmp_path / "q")
    (root / "campaigns" / "hardened.json").write_text(
        json.dumps({"campaign": {"variant": "hardened", "seed": 99}, "throughput": {}})
    )
    with pytest.raises(SiftqualError, match="seed 99 is not that of campaign hardened"):
        generate(tmp_path / "r", root, config, formats=("html",))


def test_wrong_field_type_is_one_line(tmp_path, config):
    root = _qualify(tmp_path / "q")
    synth = json.loads((root / "synth" / "synth.json").read_text())
    synth["results"][0]["lut"] = "many"
    (root / "synth" / "synth.json").write_text(json.dumps(synth))
    with pytest.raises(SiftqualError, match=r"synth.json: results\[0\]: lut: expected an integer"):
        generate(tmp_path / "r", root, config, formats=("html",))


def test_failed_test_fails_the_verdict(tmp_path, config):
    root = _qualify(tmp_path / "q", failed=True)
    s = generate(tmp_path / "r", root, config, formats=("html",))
    assert s["verdict"] == "fail"
    assert any(n["kind"] == "test failed" for n in s["nonconformances"])
    html = (tmp_path / "r" / "report.html").read_text()
    assert "siftqual regress --test engine.ties --seed 1 --waves" in html
    xml = JUnitXml.fromfile(str(tmp_path / "r" / "junit.xml"))
    assert {x.name: x for x in xml}["regression-hardened"].failures == 1


def test_zero_claim_violation_fails_the_verdict(tmp_path, config):
    root = _qualify(tmp_path / "q", upper=0.0198)  # 150 clean injections: bound 1.98 %
    s = generate(tmp_path / "r", root, config, formats=("html",))
    assert s["verdict"] == "fail"
    kinds = [n["what"] for n in s["nonconformances"] if n["kind"] == "zero-claim violated"]
    assert len(kinds) == 2  # SDC and detected_uncorrectable
    assert "violated" in (tmp_path / "r" / "report.html").read_text()


def test_missing_input_is_not_run(tmp_path, config):
    root = _qualify(tmp_path / "q")
    (root / "synth" / "synth.json").unlink()
    (root / "model" / "summary.json").unlink()
    s = generate(tmp_path / "r", root, config)
    assert s["verdict"] == "fail"
    assert s["sections"]["synthesis"] == "not run"
    assert any("synthesis" in w for w in s["not_run"])
    html = (tmp_path / "r" / "report.html").read_text()
    synth = html[html.index("Synthesis resources</h2>") : html.index("Performance</h2>")]
    assert "not run" in synth
    assert (tmp_path / "r" / "report.pdf").read_bytes().startswith(b"%PDF")


def test_without_closure_every_requirement_is_not_covered(tmp_path, config):
    root = _qualify(tmp_path / "q")
    (root / "coverage" / "closure.json").unlink()
    s = generate(tmp_path / "r", root, config, formats=("html",))
    n = len(spec_requirements())
    assert s["sections"]["requirements"]["not_covered"] == n
    xml = JUnitXml.fromfile(str(tmp_path / "r" / "junit.xml"))
    assert {x.name: x for x in xml}["requirements"].skipped == n


def test_only_some_inputs(tmp_path, config):
    """A folder with one campaign file still gives every section."""
    root = tmp_path / "q"
    (root / "campaigns").mkdir(parents=True)
    camps = {"campaigns": [copy.deepcopy(_campaign("base", 3, 0.05))]}
    (root / "campaigns" / "campaigns.json").write_text(json.dumps(camps))
    s = generate(tmp_path / "r", root, config, formats=("html",))
    assert s["verdict"] == "fail"
    html = (tmp_path / "r" / "report.html").read_text()
    assert html.count("not run") >= 5
    assert "not recorded" in html  # no command for the campaign


def test_user_mistakes_are_one_line(tmp_path, capsys):
    with pytest.raises(SiftqualError, match="no such qualify folder"):
        generate(tmp_path / "r", tmp_path / "missing")
    with pytest.raises(SiftqualError, match="none of the qualify inputs"):
        generate(tmp_path / "r", tmp_path)
    (tmp_path / "campaigns").mkdir()
    (tmp_path / "campaigns" / "campaigns.json").write_text("{not json")
    assert main(["report", "-o", str(tmp_path / "r"), "--from", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("siftqual: error:") and "not valid JSON" in err
    assert len(err.strip().splitlines()) == 1


def test_sparse_inputs_never_crash(tmp_path, config):
    """Empty or partial inputs are reported, not tracebacks: a junit.xml without summary."""
    root = tmp_path / "q"
    reg = root / "regress" / "base"
    reg.mkdir(parents=True)
    (reg / "junit.xml").write_text(
        '<?xml version="1.0"?><testsuite name="engine" tests="2">'
        '<testcase name="ties" classname="regress.engine" time="1"/>'
        '<testcase name="corners" classname="regress.engine" time="1">'
        '<failure message="mismatch at slot 3"/></testcase></testsuite>'
    )
    empty = _campaign("hardened", 0, 0.5)
    del empty["statistics"], empty["fit"], empty["zero_claims"]
    (root / "campaigns").mkdir()
    (root / "campaigns" / "campaigns.json").write_text(json.dumps({"campaigns": [empty]}))
    (root / "synth").mkdir()
    (root / "synth" / "synth.json").write_text(json.dumps({"results": []}))
    (root / "coverage" / "code").mkdir(parents=True)
    (root / "coverage" / "functional.json").write_text(json.dumps({"covergroups": []}))
    (root / "coverage" / "code" / "summary.json").write_text(json.dumps({"modules": []}))
    (root / "model").mkdir()
    (root / "model" / "summary.json").write_text("{}")
    (root / "commands.json").write_text("[]")
    s = generate(tmp_path / "r", root, config)
    assert s["verdict"] == "fail"
    assert any("corners" in n["what"] for n in s["nonconformances"])
    assert any(o["kind"] == "campaign without results" for o in s["open_items"])
    assert (tmp_path / "r" / "report.pdf").read_bytes().startswith(b"%PDF")
