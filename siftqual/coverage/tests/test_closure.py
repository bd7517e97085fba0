"""Coverage closure (siftqual coverage closure) on the real SPEC and testplan, with
results made up here: closed on a consistent set; exit 1 naming the problem when a
requirement is removed from the testplan, when the testplan names one the SPEC lacks,
when a hole has no waiver, when a waiver has no rationale, when a test fails.

REQ-SYS-1, REQ-SYS-2, REQ-MATCH-3, REQ-MATCH-6, REQ-TX-1, REQ-FI-4."""

from __future__ import annotations

import copy
import functools
import json
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml

from siftqual.cli import main
from siftqual.coverage import functional as fc
from siftqual.coverage.closure import closure, status_of_test
from siftqual.coverage.testplan import (
    SPEC,
    TESTPLAN,
    level_of_test,
    load_testplan,
    normalise_test,
    plan_files,
    spec_requirements,
    verification_level,
)
from siftqual.ground.errors import SiftqualError

#: A requirement ID the SPEC lacks (built, so the traceability test does not see a citation).
UNKNOWN = "REQ-FI-" + "99"


def _junit(path: Path, tests: list[str], status: dict[str, str] | None = None) -> Path:
    """A JUnit file in which every test passes (two shapes for regress ones), unless
    ``status`` says fail or skipped."""
    status = status or {}
    root = ET.Element("testsuites")
    suite = ET.SubElement(root, "testsuite", name="made-up")
    for t in tests:
        kind, _, rest = t.partition(":")
        if kind == "regress":
            entry, _, case = rest.partition(".")
            cases = [(f"regress.{entry}", f"{case}[LimitMax=64,P={p},seed=1]") for p in (1, 4)]
        else:
            path_, *inner = rest.split("::")
            cls = path_[:-3].replace("/", ".") + "".join("." + c for c in inner[:-1])
            cases = [(cls, inner[-1])]
        for i, (cls, name) in enumerate(cases):
            el = ET.SubElement(suite, "testcase", classname=cls, name=name)
            st = status.get(t)
            if st == "fail" and i == len(cases) - 1:
                ET.SubElement(el, "failure", message="boom")
            elif st == "skipped":
                ET.SubElement(el, "skipped")
    ET.ElementTree(root).write(path)
    return path


def _functional(path: Path, uncovered: tuple[str, ...] = ()) -> Path:
    """functional.json with every bin covered except the ``group.bin`` names given."""
    groups = copy.deepcopy(fc.read_xml(fc.empty_db(path.with_suffix(".xml"))))
    for g in groups:
        for b in g["bins"]:
            hit = f"{g['name']}.{b['name']}" not in uncovered
            b["hits"], b["covered"] = int(hit), hit
        g["holes"] = [b["name"] for b in g["bins"] if not b["covered"]]
        g["coverage"] = sum(b["covered"] for b in g["bins"]) / len(g["bins"])
    path.write_text(json.dumps(fc.summary(groups, runs=1)))
    return path


def _code(path: Path, modules: set[str], holes: dict[str, list[dict]] | None = None) -> Path:
    holes = holes or {}
    full = {"covered": 10, "total": 10}
    mods = [
        {"module": m, "line": full, "toggle": full, "branch": full, "holes": holes.get(m, [])}
        for m in sorted(modules)
    ]
    path.write_text(json.dumps({"modules": mods, "total": {}}))
    return path


@pytest.fixture
def consistent(tmp_path: Path) -> dict[str, Path]:
    """The real testplan with every test passed and every coverpoint covered."""
    entries = load_testplan(TESTPLAN)
    tests = sorted({t for e in entries for t in e.tests})
    modules = {c[5:] for e in entries for c in e.coverpoints if c.startswith("code:")}
    return {
        "testplan": TESTPLAN,
        "junit": _junit(tmp_path / "j.xml", tests),
        "functional": _functional(tmp_path / "functional.json"),
        "code": _code(tmp_path / "summary.json", modules),
        "dir": tmp_path,
    }


def _run(cs: dict[str, Path], **over: object) -> tuple[int, dict]:
    args = {k: cs[k] for k in ("testplan", "junit", "functional", "code")} | over
    argv = ["coverage", "closure", "--testplan", str(args["testplan"])]
    argv += [
        "--junit",
        *[str(j) for j in (args["junit"] if isinstance(args["junit"], list) else [args["junit"]])],
    ]
    for k in ("functional", "code", "waivers"):
        if args.get(k) is not None:
            argv += [f"--{k}", str(args[k])]
    out = cs["dir"] / "closure.json"
    argv += ["-o", str(out)]
    rc = main(argv)
    return rc, json.loads(out.read_text())


def _copy_plan(cs: dict[str, Path], edit) -> Path:
    """The bundled testplan (central file and fragments) as one file, edited."""
    data = {
        "requirements": [
            r for f in plan_files() for r in yaml.safe_load(f.read_text())["requirements"]
        ]
    }
    edit(data["requirements"])
    p = cs["dir"] / "testplan.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False))
    return p


def test_testplan_names_exactly_the_spec_requirements() -> None:
    """REQ-SYS-1: the committed testplan has one entry per SPEC requirement, each with a test."""
    entries = load_testplan(TESTPLAN)
    assert [e.id for e in entries] == list(spec_requirements())
    assert all(e.tests for e in entries)
    sys2 = next(e for e in entries if e.id == "REQ-SYS-2")
    assert any("test_synth.py" in t for t in sys2.tests)  # synthesis evidence (REQ-SYS-2)


def test_consistent_set_is_closed(consistent: dict[str, Path]) -> None:
    """REQ-SYS-1, REQ-MATCH-3: everything passed and covered: exit 0, every status pass."""
    rc, doc = _run(consistent)
    assert rc == 0, doc["problems"][:5]
    assert doc["closed"] is True and doc["problems"] == [] and doc["holes"] == []
    assert set(doc) == {"requirements", "holes", "closed", "problems"}
    assert {r["status"] for r in doc["requirements"]} == {"pass"}
    r = next(r for r in doc["requirements"] if r["id"] == "REQ-MATCH-3")
    assert r["title"].startswith("*Feature budget.*") or "budget" in r["title"]
    assert all(t["status"] == "pass" for t in r["tests"] if t.get("required", True))
    # Development evidence (``also``) that was not given opens no hole.
    assert all(t["status"] == "not_run" for t in r["tests"] if not t.get("required", True))
    assert {c["name"] for c in r["coverpoints"]} >= {"features.count", "code:match_kp_filter"}
    assert all(c["covered"] and c["percent"] == 100.0 for c in r["coverpoints"])
    assert r["waiver"] is None


def test_requirement_removed_from_testplan_fails(consistent: dict[str, Path], capsys) -> None:
    """REQ-MATCH-6 removed from a copy of the testplan: exit 1, and the problem names it."""
    plan = _copy_plan(
        consistent, lambda reqs: reqs.remove(next(r for r in reqs if r["id"] == "REQ-MATCH-6"))
    )
    rc, doc = _run(consistent, testplan=plan)
    assert rc == 1 and doc["closed"] is False
    assert len(doc["problems"]) == 1
    assert "REQ-MATCH-6" in doc["problems"][0] and "not in the testplan" in doc["problems"][0]
    assert "REQ-MATCH-6" in capsys.readouterr().err
    r = next(r for r in doc["requirements"] if r["id"] == "REQ-MATCH-6")
    assert r["status"] == "not_covered"


def test_unknown_requirement_in_testplan_is_reported(consistent: dict[str, Path]) -> None:
    """REQ-FI-4 renamed to a REQ the SPEC lacks: both directions are named."""

    def rename(reqs: list) -> None:
        next(r for r in reqs if r["id"] == "REQ-FI-4")["id"] = UNKNOWN

    rc, doc = _run(consistent, testplan=_copy_plan(consistent, rename))
    assert rc == 1
    assert any(UNKNOWN in p and "does not define" in p for p in doc["problems"])
    assert any(p.startswith("REQ-FI-4 ") and "not in the testplan" in p for p in doc["problems"])


def test_hole_without_waiver_then_waived(consistent: dict[str, Path]) -> None:
    """REQ-MATCH-3 with its over_limit bin a hole: exit 1 until a written waiver covers it."""
    func = _functional(consistent["dir"] / "f2.json", ("features.count.over_limit",))
    rc, doc = _run(consistent, functional=func)
    assert rc == 1
    assert doc["holes"] == [
        {
            "kind": "functional",
            "what": "features.count.over_limit",
            "waived": False,
            "rationale": None,
        }
    ]
    assert any("features.count.over_limit has no waiver" in p for p in doc["problems"])
    r = next(r for r in doc["requirements"] if r["id"] == "REQ-MATCH-3")
    assert r["status"] == "not_covered"
    cp = next(c for c in r["coverpoints"] if c["name"] == "features.count")
    assert cp["covered"] is False and cp["percent"] == pytest.approx(100 * 5 / 6, abs=0.01)

    waivers = consistent["dir"] / "waivers.yaml"
    waivers.write_text(
        yaml.safe_dump(
            {
                "waivers": [
                    {
                        "what": "features.count.over_*",
                        "requirement": "REQ-MATCH-3",
                        "rationale": "covered by the dv kp_filter test instead",
                        "approved_by": "verification lead",
                    }
                ]
            }
        )
    )
    rc, doc = _run(consistent, functional=func, waivers=waivers)
    assert rc == 0, doc["problems"]
    r = next(r for r in doc["requirements"] if r["id"] == "REQ-MATCH-3")
    # Its tests passed; only a coverage hole is waived: a pass with waivers, not a waiver
    # of the requirement's verification.
    assert r["status"] == "pass_with_waivers"
    assert r["waiver"] == "covered by the dv kp_filter test instead"
    assert doc["holes"][0]["waived"] is True


def _waive(cs: dict[str, Path], what: str, req: str) -> Path:
    path = cs["dir"] / "waivers.yaml"
    w = {"what": what, "requirement": req, "rationale": "why", "approved_by": "lead"}
    path.write_text(yaml.safe_dump({"waivers": [w]}))
    return path


def test_waived_test_waives_the_requirement(consistent: dict[str, Path]) -> None:
    """REQ-SYS-1 with a test that did not run and a waiver for it: its verification itself
    is waived (status waived), not a pass with waivers."""
    entries = load_testplan(TESTPLAN)
    sys1 = next(e for e in entries if e.id == "REQ-SYS-1").tests[0]
    tests = sorted({t for e in entries for t in e.tests} - {sys1})
    j = _junit(consistent["dir"] / "j3.xml", tests)
    rc, doc = _run(consistent, junit=j, waivers=_waive(consistent, sys1, "REQ-SYS-1"))
    assert rc == 0, doc["problems"]
    by = {r["id"]: r for r in doc["requirements"]}
    assert by["REQ-SYS-1"]["status"] == "waived"
    assert by["REQ-SYS-1"]["waiver"] == "why"
    assert by["REQ-SYS-3"]["status"] == "pass"


def test_level_is_rtl_when_a_test_of_it_ran_on_the_rtl(consistent: dict[str, Path]) -> None:
    """REQ-MATCH-6 and REQ-RX-1 have regress entries (rtl); a requirement whose run tests
    are all model tests reads model; one whose tests did not run was verified at no
    level."""
    rc, doc = _run(consistent)
    assert rc == 0
    by = {r["id"]: r for r in doc["requirements"]}
    assert by["REQ-MATCH-6"]["level"] == "rtl"
    assert by["REQ-RX-1"]["level"] == "rtl"
    entries = load_testplan(TESTPLAN)
    model_only = [
        e.id for e in entries if e.tests and all(level_of_test(t) == "model" for t in e.tests)
    ]
    assert model_only, "no requirement with model tests only left to check"
    assert all(by[rid]["level"] == "model" for rid in model_only)
    m6 = next(e for e in entries if e.id == "REQ-MATCH-6")
    rtl = {t for t in [*m6.tests, *m6.also] if level_of_test(t) == "rtl"}
    tests = sorted({t for e in entries for t in e.tests} - rtl)
    rc, doc = _run(consistent, junit=_junit(consistent["dir"] / "j4.xml", tests))
    by = {r["id"]: r for r in doc["requirements"]}
    assert by["REQ-MATCH-6"]["level"] == ("model" if set(m6.tests) - rtl else "none")
    rx1 = next(e for e in entries if e.id == "REQ-RX-1")
    tests = sorted({t for e in entries for t in e.tests} - set(rx1.tests) - set(rx1.also))
    rc, doc = _run(consistent, junit=_junit(consistent["dir"] / "j5.xml", tests))
    assert {r["id"]: r for r in doc["requirements"]}["REQ-RX-1"]["level"] == "none"


#: A small closure input: one requirement per kind of evidence, under IDs of its own
#: SPEC (built, so the traceability test does not take them for citations).
TINY = [f"REQ-TINY-{n}" for n in range(1, 5)]
SMALL_SPEC = "".join(
    f"**{rid}** {what}\n\n"
    for rid, what in zip(
        TINY,
        (
            "verified by a regression entry of the RTL.",
            "verified by a cocotb test of the RTL run under pytest.",
            "verified by a test of the reference model.",
            "verified by a test that did not run.",
        ),
        strict=True,
    )
)
SMALL_TESTS = dict(
    zip(
        TINY,
        (
            "regress:engine.ties",
            "pytest:dut/rx/dv/test_gvsp_rx.py::test_gvsp_rx",
            "pytest:siftqual/model/tests/test_pipeline.py::test_legal_sizes",
            "pytest:dut/dog/dv/test_dog_harness.py::test_harness_small",
        ),
        strict=True,
    )
)


def test_level_on_a_small_closure_input(tmp_path: Path) -> None:
    """REQ-SYS-1: the level says where each requirement was verified: a regress entry and a
    cocotb test under pytest are RTL, a model test is model only, a test that did not run
    (or only skipped) verifies nothing; a skipped RTL test leaves a model test's level."""
    spec = tmp_path / "SPEC.md"
    spec.write_text(SMALL_SPEC)
    plan = tmp_path / "plan.yaml"
    plan.write_text(
        yaml.safe_dump({"requirements": [{"id": r, "tests": [t]} for r, t in SMALL_TESTS.items()]})
    )
    ran = [t for r, t in SMALL_TESTS.items() if r != TINY[3]]
    doc = closure(plan, [_junit(tmp_path / "j.xml", ran)], spec=spec)
    levels = {r["id"]: r["level"] for r in doc["requirements"]}
    assert levels == dict(zip(TINY, ("rtl", "rtl", "model", "none"), strict=True))
    # The same requirement with an RTL test skipped and a model test passed: model only.
    plan.write_text(
        yaml.safe_dump(
            {
                "requirements": [
                    {
                        "id": TINY[0],
                        "tests": [SMALL_TESTS[TINY[1]], SMALL_TESTS[TINY[2]]],
                    }
                ]
            }
        )
    )
    spec.write_text(f"**{TINY[0]}** one requirement\n")
    junit = _junit(
        tmp_path / "k.xml",
        [SMALL_TESTS[TINY[1]], SMALL_TESTS[TINY[2]]],
        {SMALL_TESTS[TINY[1]]: "skipped"},
    )
    (req,) = closure(plan, [junit], spec=spec)["requirements"]
    assert req["level"] == "model"


def test_verification_level_rules() -> None:
    """A failed regress entry still verified at RTL; skipped and not run count nothing;
    a pytest test is RTL evidence when it builds or simulates the RTL (the sim tier)."""
    rtl, model = "regress:engine.ties", "pytest:a/test_b.py::test_c"
    assert level_of_test(rtl) == "rtl" and level_of_test(model) == "model"
    assert level_of_test("pytest:dut/rx/dv/test_gvsp_rx.py::test_gvsp_rx") == "rtl"
    assert level_of_test(normalise_test("lint:dut/dog/dv/test_dog_lint.py")) == "rtl"
    assert level_of_test(normalise_test("synth:test_bank_ram_maps_to_ramb36")) == "rtl"
    assert (
        level_of_test("pytest:siftqual/model/tests/test_pipeline.py::test_legal_sizes") == "model"
    )
    assert verification_level([(rtl, "fail"), (model, "pass")]) == "rtl"
    assert verification_level([(rtl, "skipped"), (model, "pass")]) == "model"
    assert verification_level([(rtl, "not_run"), (model, "not_run")]) == "none"
    assert verification_level([]) == "none"


def test_code_holes_are_named_by_module_file_line_and_what(consistent: dict[str, Path]) -> None:
    """REQ-TX-1: a code hole's name is repository-relative (a waiver holds in any clone);
    one waiver may list several holes; a toggle hole is one signal, all its bits."""
    modules = {
        c[5:] for e in load_testplan(TESTPLAN) for c in e.coverpoints if c.startswith("code:")
    }
    tx = "dut/eth/rtl/eth_udp_tx.sv"
    holes = {
        "eth_udp_tx": [
            {"type": "line", "file": tx, "line": 166, "what": "elsif", "points": 1},
            {"type": "toggle", "file": tx, "line": 35, "what": "s_eth_dst_mac_i", "points": 96},
        ]
    }
    code_doc = _code(consistent["dir"] / "s2.json", modules, holes)
    rc, doc = _run(consistent, code=code_doc)
    assert rc == 1
    names = {h["what"] for h in doc["holes"]}
    assert names == {
        f"code:eth_udp_tx:line:{tx}:166:elsif",
        f"code:eth_udp_tx:toggle:{tx}:35:s_eth_dst_mac_i",
    }
    waivers = consistent["dir"] / "waivers.yaml"
    waivers.write_text(
        yaml.safe_dump(
            {
                "waivers": [
                    {
                        "what": [
                            "code:eth_udp_tx:line:*/eth_udp_tx.sv:166:elsif",
                            "code:eth_udp_tx:toggle:*:s_eth_dst_mac_i",
                        ],
                        "rationale": "both unreachable for a stated reason",
                        "approved_by": "verification lead",
                    }
                ]
            }
        )
    )
    rc, doc = _run(consistent, code=code_doc, waivers=waivers)
    assert rc == 0, doc["problems"]
    assert all(h["waived"] for h in doc["holes"])


def test_module_no_requirement_maps_fails(consistent: dict[str, Path]) -> None:
    """REQ-SYS-1: a module in the code summary that no coverpoint names is a problem."""
    modules = {
        c[5:] for e in load_testplan(TESTPLAN) for c in e.coverpoints if c.startswith("code:")
    }
    code_doc = _code(consistent["dir"] / "s3.json", modules | {"stray_block"})
    rc, doc = _run(consistent, code=code_doc)
    assert rc == 1
    assert doc["problems"] == [
        "code coverage module stray_block is not a coverpoint of any requirement in the testplan"
    ]
    # A module waiver (what: code:<module>) keeps it out, with its rationale.
    waivers = consistent["dir"] / "w.yaml"
    waivers.write_text(
        "waivers:\n  - what: code:stray_*\n    rationale: a test bench module\n"
        "    approved_by: verification lead\n"
    )
    rc, doc = _run(consistent, code=code_doc, waivers=waivers)
    assert rc == 0 and doc["problems"] == [], doc["problems"]


def test_waiver_without_rationale_is_rejected(consistent: dict[str, Path]) -> None:
    """REQ-MATCH-3: a waiver with no rationale does not apply, and the check says so."""
    func = _functional(consistent["dir"] / "f2.json", ("features.count.zero",))
    waivers = consistent["dir"] / "waivers.yaml"
    waivers.write_text(
        yaml.safe_dump(
            {
                "waivers": [
                    {
                        "what": "features.count.zero",
                        "rationale": "  ",
                        "approved_by": "verification lead",
                    }
                ]
            }
        )
    )
    rc, doc = _run(consistent, functional=func, waivers=waivers)
    assert rc == 1
    assert any("rejected, no rationale" in p for p in doc["problems"])
    assert any("features.count.zero has no waiver" in p for p in doc["problems"])


def test_failed_skipped_and_missing_tests(consistent: dict[str, Path]) -> None:
    """REQ-TX-1: one failing shape fails the requirement; a test not run is a hole."""
    entries = load_testplan(TESTPLAN)
    tx1 = next(e for e in entries if e.id == "REQ-TX-1")
    failing = next(t for t in tx1.tests if t.startswith("regress:"))
    tests = sorted({t for e in entries for t in e.tests})
    sys1 = next(e for e in entries if e.id == "REQ-SYS-1").tests[0]
    tests.remove(sys1)
    j = _junit(consistent["dir"] / "j2.xml", tests, {failing: "fail"})
    rc, doc = _run(consistent, junit=j)
    assert rc == 1
    by = {r["id"]: r for r in doc["requirements"]}
    assert by["REQ-TX-1"]["status"] == "fail"
    assert {"id": failing, "status": "fail"} in by["REQ-TX-1"]["tests"]
    assert by["REQ-SYS-1"]["status"] == "not_covered"
    assert {"kind": "test", "what": sys1, "waived": False, "rationale": None} in doc["holes"]
    assert f"REQ-TX-1: test {failing} failed" in doc["problems"]


def test_junit_matching_rules(tmp_path: Path) -> None:
    """REQ-SYS-2: regress names carry [params,seed]; pytest classnames are dotted paths."""
    from siftqual.coverage.closure import read_junit

    tests = ["regress:engine.ties", "pytest:a/b/test_x.py::TestC::test_y", "pytest:a/test_z.py::t"]
    res = read_junit([_junit(tmp_path / "j.xml", tests, {"pytest:a/test_z.py::t": "skipped"})])
    assert status_of_test("regress:engine.ties", res) == "pass"
    assert status_of_test("regress:engine.tie", res) == "not_run"  # no prefix match
    assert status_of_test("regress:engine_all.ties", res) == "not_run"
    assert status_of_test("pytest:a/b/test_x.py::TestC::test_y", res) == "pass"
    assert status_of_test("pytest:a/test_z.py::t", res) == "skipped"
    assert normalise_test("synth:test_a") == "pytest:siftqual/tests/test_synth.py::test_a"
    assert normalise_test("lint:dut/x/test_m.py") == "pytest:dut/x/test_m.py::test_lint"
    with pytest.raises(SiftqualError):
        normalise_test("regress:no_testcase")


@pytest.mark.sim
def test_real_regression_junit_is_read(tmp_path: Path) -> None:
    """REQ-MATCH-6: the JUnit of a real regression run (the engine's corner testcase on
    its RTL, built here) is read: the testcase passes and verifies at RTL level."""
    from siftqual.uvm_env.regress import cli as regress

    out = tmp_path / "regress"
    argv = ["--test", "engine", "--testcase", "threshold_and_ratio_corners", "--seed", "1"]
    assert regress.main([*argv, "-j", "1", "--no-rerun", "--out", str(out)]) == 0
    doc = closure(TESTPLAN, [out / "junit.xml"], spec=SPEC)
    r = next(r for r in doc["requirements"] if r["id"] == "REQ-MATCH-6")
    st = {t["id"]: t["status"] for t in r["tests"]}
    assert st["regress:engine.threshold_and_ratio_corners"] == "pass"
    assert r["level"] == "rtl"
    assert doc["closed"] is False  # the other tests did not run, no coverage given: holes


def test_user_mistakes_are_one_line_exit_2(tmp_path: Path, capsys) -> None:
    """REQ-SYS-1: a missing or malformed input is one error line and exit 2."""
    bad = tmp_path / "plan.yaml"
    bad.write_text("requirements:\n  - id: REQ-SYS-1\n    tests: [nonsense]\n")
    j = _junit(tmp_path / "j.xml", [])
    for argv in (
        ["coverage", "closure", "--testplan", str(tmp_path / "none.yaml"), "--junit", str(j)],
        ["coverage", "closure", "--testplan", str(bad), "--junit", str(j)],
        ["coverage", "closure", "--junit", str(tmp_path / "none.xml")],
    ):
        capsys.readouterr()
        assert main([*argv, "-o", str(tmp_path / "c.json")]) == 2
        err = capsys.readouterr().err
        assert err.startswith("siftqual: error: ") and err.count("\n") == 1, err


@functools.cache
def _functions(path: Path) -> set[str]:
    """``name`` and ``Class::name`` of every function in a Python file."""
    import ast

    out: set[str] = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            out.add(node.name)
        elif isinstance(node, ast.ClassDef):
            out.update(
                f"{node.name}::{n.name}"
                for n in node.body
                if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))
            )
    return out


def test_every_testplan_reference_exists(tmp_path: Path) -> None:
    """REQ-SYS-2: each test names a testlist entry and testcase or a pytest function that
    exists, each coverpoint a covergroup bin of functional.py or an RTL module."""
    root = TESTPLAN.parents[1]
    from siftqual.uvm_env.regress import testlist

    cases = {(e.name, c) for e in testlist.load() for c in e.testcases}
    rtl = {p.stem for p in (root / "dut").rglob("*.sv")}
    # The SVA cover modules bound into the design (their points are `user` coverage).
    for sva in (root / "coverage" / "sva").glob("*.sv"):
        rtl |= set(re.findall(r"^module\s+(\w+)", sva.read_text(), re.M))
    bins = {
        f"{g['name']}.{b['name']}"
        for g in fc.read_xml(fc.empty_db(tmp_path / "empty.xml"))
        for b in g["bins"]
    }
    bad = []
    for e in load_testplan(TESTPLAN):
        for t in e.tests:
            kind, _, rest = t.partition(":")
            if kind == "regress":
                if tuple(rest.split(".")) not in cases:
                    bad.append(f"{e.id}: {t}")
            else:
                path, _, name = rest.partition("::")
                if not (root / path).is_file() or name not in _functions(root / path):
                    bad.append(f"{e.id}: {t}")
        for c in e.coverpoints:
            if c.startswith("code:"):
                ok = c[5:] in rtl
            else:
                ok = any(b == c or b.startswith(c + ".") for b in bins)
            if not ok:
                bad.append(f"{e.id}: {c}")
    assert not bad, bad
