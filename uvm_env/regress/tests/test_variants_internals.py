"""Testlist keys ``internals`` and ``variants``, and a testcase's own skip.

No simulation here: selection, build keys, the control file, result parsing
and a run whose only entry is not scheduled on the variant.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import json
import sys
from pathlib import Path

import pytest
from junitparser import JUnitXml, Skipped

from siftqual.ground.errors import SiftqualError
from siftqual.uvm_env.regress import cli, jobs, runner, testlist

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

REPO = Path(__file__).resolve().parents[3]
_ENTRY = "{name: a, module: m, toplevel: t, sources: [x.sv], testcases: [c]"


def _load(tmp_path: Path, text: str) -> list[testlist.Entry]:
    path = tmp_path / "tl.yaml"
    path.write_text(text)
    return testlist.load(path)


def _upsets() -> testlist.Entry:
    return next(e for e in testlist.load() if e.name == "top_upsets")


def test_keys_default_to_a_normal_build_on_every_variant(tmp_path: Path) -> None:
    [e] = _load(tmp_path, f"tests:\n  - {_ENTRY}}}\n")
    assert e.internals is False and e.variants == ()
    for v in ("base", "tmr", "ecc", "hardened"):
        assert runner.runs_on(e, v)


def test_keys_are_read(tmp_path: Path) -> None:
    [e] = _load(tmp_path, f"tests:\n  - {_ENTRY}, internals: true, variants: [ecc, hardened]}}\n")
    assert e.internals is True and e.variants == ("ecc", "hardened")
    assert [v for v in ("base", "tmr", "ecc", "hardened") if runner.runs_on(e, v)] == [
        "ecc",
        "hardened",
    ]


@pytest.mark.parametrize(
    "extra, message",
    [
        ("internals: yes-please", "'internals' must be true or false"),
        ("internals: 1", "'internals' must be true or false"),
        ("variants: [turbo]", "unknown variant(s) turbo"),
        ("variants: [tmr, Tmr]", "unknown variant(s) Tmr"),
        ("variants: []", "'variants' must be a non-empty list"),
        ("variants: hardened", "'variants' must be a non-empty list"),
    ],
)
def test_bad_values_are_one_line_errors(tmp_path: Path, extra: str, message: str) -> None:
    with pytest.raises(SiftqualError) as exc:
        _load(tmp_path, f"tests:\n  - {_ENTRY}, {extra}}}\n")
    text = str(exc.value)
    assert "tests[0] (a):" in text and message in text and "\n" not in text


def test_bad_values_in_defaults_are_errors_too(tmp_path: Path) -> None:
    with pytest.raises(SiftqualError, match="unknown variant"):
        _load(tmp_path, f"defaults: {{variants: [nope]}}\ntests:\n  - {_ENTRY}}}\n")


def test_top_upsets_entry() -> None:
    e = _upsets()
    assert e.internals and e.variants == ("tmr", "ecc", "hardened")
    assert e.testcases == ("upsets_repaired",)
    assert e.params == ({"LimitMax": 64, "P": 1},)
    assert set(e.profiles) == {"smoke", "nightly"} and e.timeout == 900 and e.error is None
    entries = testlist.load()
    names = [x.name for x in entries]
    assert names.index("top_upsets") == names.index("top_smoke") + 1
    # Two upsets in one SECDED lane need ECC RAMs: not scheduled on tmr at all.
    unc = next(x for x in entries if x.name == "top_uncorrectable")
    assert unc.testcases == ("uncorrectable_flagged",) and unc.variants == ("ecc", "hardened")
    assert unc.internals and unc.params == e.params
    # The four-way runs: the nightly profile's.
    for name, base in (("top_upsets_ways", e), ("top_uncorrectable_ways", unc)):
        w = next(x for x in entries if x.name == name)
        assert w.testcases == base.testcases and w.variants == base.variants and w.internals
        assert w.params == ({"LimitMax": 64, "P": 4},) and w.profiles == ("nightly",)


@pytest.mark.parametrize(
    "variant, shape",
    [
        ("tmr", {"Tmr": 1, "Ecc": 0}),
        ("ecc", {"Tmr": 0, "Ecc": 1}),
        ("hardened", {"Tmr": 1, "Ecc": 1}),
    ],
)
def test_scheduled_on_its_variants_with_their_parameters(variant: str, shape: dict) -> None:
    entries = testlist.load()
    opt = runner.Options(profile="smoke", variant=variant)
    sel, broken = runner.select(entries, opt)
    assert not broken
    up = [j for j in sel if j.entry.name in ("top_upsets", "top_uncorrectable")]
    want = ["upsets_repaired"] + (["uncorrectable_flagged"] if shape["Ecc"] else [])
    assert sorted(j.testcase for j in up) == sorted(want)
    assert all(j.params == {"LimitMax": 64, "P": 1, **shape} for j in up)
    left_out = [e.name for e in runner.not_scheduled(entries, opt)]
    # The block smoke entries run on base only (their hardened twins are nightly), and
    # so do the front end's and the pyramid's (they have no Tmr or Ecc parameter).
    unc = [] if shape["Ecc"] else ["top_uncorrectable"]
    # (in testlist order: the blocks' fragments come in block order)
    assert sorted(left_out) == sorted(
        ["kp_filter", "engine", *unc, "uvm_frontend_smoke", "uvm_dog_smoke"]
    )


def test_not_scheduled_on_base() -> None:
    entries = testlist.load()
    upsets = ["top_upsets", "top_uncorrectable"]
    for opt in (
        runner.Options(profile="smoke"),
        runner.Options(profile="nightly"),
        runner.Options(test=("top_upsets", "top_uncorrectable")),
    ):
        sel, broken = runner.select(entries, opt)
        assert not [j for j in sel if j.entry.name.startswith(tuple(upsets))] and not broken
        nightly = opt.profile == "nightly"
        ways = [f"{u}_ways" for u in upsets] if nightly else []
        twins = ["kp_filter_hardened", "engine_hardened"] if nightly else []
        left_out = [e.name for e in runner.not_scheduled(entries, opt)]
        assert sorted(left_out) == sorted(twins + upsets + ways)
    # The other smoke entries are untouched by the new one.
    base, _ = runner.select(entries, runner.Options(profile="smoke"))
    assert {j.entry.name for j in base} == {
        "kp_filter",
        "engine",
        "top_smoke",
        "uvm_smoke",
        "uvm_frontend_smoke",
        "uvm_dog_smoke",
    }


def test_internals_build_has_its_own_folder_and_key() -> None:
    e = _upsets()
    plain = dataclasses.replace(e, internals=False)
    params = {"LimitMax": 64, "P": 4, "Tmr": 1, "Ecc": 1}
    rtl = runner.DEFAULT_RTL_ROOT
    for waves, cov in ((False, False), (True, False), (False, True)):
        a = runner._build_dir(runner.Job(e, "upsets_repaired", params, 1), rtl, waves, cov)
        b = runner._build_dir(runner.Job(plain, "upsets_repaired", params, 1), rtl, waves, cov)
        assert a != b and "-int" in a.name and "-int" not in b.name
    # A normal build keeps the key it had before the key existed.
    srcs = runner._sources(plain, rtl)
    assert jobs.build_key("match_top", srcs, params, False) == jobs.build_key(
        "match_top", srcs, params, False, None, False
    )
    assert jobs.build_key("match_top", srcs, params, False, None, True) != jobs.build_key(
        "match_top", srcs, params, False
    )


def test_a_shape_with_an_internals_job_is_opened_for_all_its_jobs() -> None:
    """Hardened smoke: match_top's jobs share one internals build; base keeps ports only."""
    entries = testlist.load()
    rtl = runner.DEFAULT_RTL_ROOT
    for variant, want in (("hardened", True), ("base", False)):
        sel, _ = runner.select(entries, runner.Options(profile="smoke", variant=variant))
        opened = runner.open_internals(sel)
        tops = [j for j in sel if j.entry.toplevel == "match_top"]
        dirs = {runner._build_dir(j, rtl, False, True, opened(j)) for j in tops}
        assert len(dirs) == 1 and ("-int-cov" in dirs.pop().name) is want
        others = [j for j in sel if j.entry.toplevel != "match_top"]
        assert not any(opened(j) for j in others)
        assert bool(others) is (variant == "base")  # the block entries smoke base only


def test_internals_vlt_is_the_one_of_match_dv(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The regression's control file opens what the pytest builds open (match_dv.py)."""
    path = jobs.internals_vlt(tmp_path / "b")
    assert path.read_text() == jobs.INTERNALS_VLT
    mtime = path.stat().st_mtime_ns
    assert jobs.internals_vlt(tmp_path / "b").stat().st_mtime_ns == mtime  # not rewritten
    dv = REPO / "dut" / "match" / "dv"
    monkeypatch.syspath_prepend(str(dv))
    spec = importlib.util.spec_from_file_location("_match_dv_for_test", dv / "match_dv.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, mod)
    spec.loader.exec_module(mod)
    monkeypatch.setattr(mod, "build_dir_for", lambda top, params: tmp_path / "dv")
    assert mod.internals_vlt("match_top", {}).read_text() == jobs.INTERNALS_VLT


def _results_xml(path: Path, body: str) -> Path:
    path.write_text(
        '<testsuites><testsuite name="t"><testcase name="uncorrectable_flagged" '
        f'classname="test_match_top">{body}</testcase></testsuite></testsuites>'
    )
    return path


def test_a_testcase_skip_is_a_skip_with_its_reason(tmp_path: Path) -> None:
    xml = _results_xml(tmp_path / "r.xml", '<skipped message="Test was skipped" />')
    assert jobs._parse_results(xml, "uncorrectable_flagged")[0] == "skip"
    log = tmp_path / "job.log"
    log.write_text(
        "     0.00ns INFO     cocotb.regression  \x1b[33mskipping\x1b[39m "
        "test_match_top.uncorrectable_flagged: uncorrectable_flagged needs ECC RAMs (Ecc = 1)\n"
    )
    assert jobs._skip_reason(log, "uncorrectable_flagged") == (
        "uncorrectable_flagged needs ECC RAMs (Ecc = 1)"
    )
    assert jobs._skip_reason(log, "upsets_repaired") is None
    ok = _results_xml(tmp_path / "ok.xml", "")
    assert jobs._parse_results(ok, "uncorrectable_flagged")[0] == "pass"


def test_junit_marks_a_skip_skipped(tmp_path: Path) -> None:
    r = runner.Result("a.c.default.s1", "a", "c", {}, 1, "skip", 1.0, 5.0, "needs Ecc", "log")
    runner._junit([r], tmp_path / "j.xml", "smoke")
    xml = JUnitXml.fromfile(str(tmp_path / "j.xml"))
    assert xml.skipped == 1 and xml.failures == 0 and xml.errors == 0
    [case] = [c for s in xml for c in s]
    assert any(isinstance(x, Skipped) for x in case.result)


def test_reproduce_command_keeps_the_variant() -> None:
    e = _upsets()
    job = runner.Job(e, "upsets_repaired", {"LimitMax": 64, "P": 4, "Tmr": 1, "Ecc": 0}, 1)
    cmd = runner.reproduce_command(job, runner.Options(variant="tmr"))
    assert "--variant tmr" in cmd and "--test top_upsets" in cmd
    assert "--variant" not in runner.reproduce_command(job, runner.Options())


def test_run_on_base_says_not_scheduled_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "o"
    status = cli.main(["--test", "top_upsets", "--variant", "base", "--out", str(out)])
    text = capsys.readouterr().out
    assert status == 0, text
    assert text.count("not scheduled on variant base: top_upsets") == 1, text
    summary = json.loads((out / "summary.json").read_text())
    assert summary["results"] == [] and set(summary["counts"].values()) == {0}
    assert summary["not_scheduled"] == [
        {"test": "top_upsets", "variants": ["tmr", "ecc", "hardened"]}
    ]
    assert JUnitXml.fromfile(str(out / "junit.xml")).tests == 0


def test_several_test_entries_and_an_unknown_one() -> None:
    """--test repeated selects each entry named; a name not in the testlist is an error."""
    entries = testlist.load()
    opt = runner.Options(test=("top_upsets", "top_uncorrectable"), variant="ecc")
    sel, _ = runner.select(entries, opt)
    assert {j.entry.name for j in sel} == {"top_upsets", "top_uncorrectable"}
    assert runner._selection(opt) == "top_upsets+top_uncorrectable"
    with pytest.raises(SiftqualError, match="--test nope: no such testlist entry"):
        runner.select(entries, runner.Options(test=("top_upsets", "nope")))
