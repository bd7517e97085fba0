"""The source manifests: every RTL file is in a core, and cores resolve in order."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from siftqual.ground import sources as manifest
from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT


def _core(tmp: Path, rel: str, text: str) -> None:
    p = tmp / rel
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(text)


def test_every_rtl_file_is_in_a_core() -> None:
    listed = {f.path for c in manifest.cores() for f in manifest.files(c)}
    rtl = set((REPO_ROOT / "dut").glob("*/rtl/*.sv"))
    assert rtl and rtl <= listed, sorted(p.name for p in rtl - listed)


def test_packages_come_before_their_users() -> None:
    """A file that imports a package comes after the file that declares it."""
    order = manifest.sources(manifest.MATCH_TOP)
    declared: dict[str, int] = {}
    for i, p in enumerate(order):
        for m in re.finditer(r"^\s*package\s+(\w+)", p.read_text(), re.M):
            declared[m.group(1)] = i
    for i, p in enumerate(order):
        for pkg in re.findall(r"\b(\w+_pkg)::", p.read_text()):
            assert declared[pkg] <= i, f"{p.name} uses {pkg} before it is declared"


def test_dependencies_first_each_file_once() -> None:
    files = manifest.sources("siftqual:fi:harness")
    assert len(files) == len(set(files))
    names = [p.name for p in files]
    assert (
        names.index("prim_tmr_reg.sv") < names.index("eth_udp_tx.sv") < names.index("match_top.sv")
    )
    assert names[-1] == "fi_checks.sv"
    assert [p.name for p in manifest.cpp_sources("siftqual:fi:harness")] == ["fi_tb.cpp"]
    assert manifest.include_dirs("siftqual:fi:harness") == [
        REPO_ROOT / "dut" / "match" / "dv" / "harness"
    ]


def test_digest_follows_every_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _core(
        tmp_path,
        "dut/a/a.core",
        "CAPI=2:\nname: x:y:a:0\nfilesets:\n  f:\n    files: [a.sv]\n"
        "    file_type: systemVerilogSource\ntargets:\n  default:\n    filesets: [f]\n",
    )
    (tmp_path / "dut/a/a.sv").write_text("module a; endmodule\n")
    found = manifest._cores.__wrapped__(tmp_path, ())
    assert list(found) == ["x:y:a"]
    monkeypatch.setattr(manifest, "cores", lambda root=tmp_path: found)
    before = manifest.digest("x:y:a")
    (tmp_path / "dut/a/a.sv").write_text("module a; logic b; endmodule\n")
    assert manifest.digest("x:y:a") != before


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("name: x:y:a:0\n", "CAPI2"),
        ("CAPI=2:\nname: x:y\n", "vendor:library:name:version"),
        ("CAPI=2:\nname: x:y:a:0\nfilesets:\n  f:\n    files: [gone.sv]\n", "missing file"),
    ],
)
def test_bad_core_file_is_one_error(text: str, needle: str, tmp_path: Path) -> None:
    _core(tmp_path, "dut/a/a.core", text)
    with pytest.raises(SiftqualError, match=needle):
        manifest._parse(tmp_path / "dut/a/a.core")


def test_unknown_core_and_cycle(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    for n, dep in (("a", "x:y:b"), ("b", "x:y:a")):
        _core(
            tmp_path,
            f"dut/{n}/{n}.core",
            f"CAPI=2:\nname: x:y:{n}:0\nfilesets:\n  f:\n"
            f"    depend: [{dep}]\ntargets:\n  default:\n    filesets: [f]\n",
        )
    found = manifest._cores.__wrapped__(tmp_path, ())
    monkeypatch.setattr(manifest, "cores", lambda root=tmp_path: found)
    with pytest.raises(SiftqualError, match="cycle"):
        manifest.files("x:y:a")
    with pytest.raises(SiftqualError, match="unknown core"):
        manifest.files("x:y:nope")
    with pytest.raises(SiftqualError, match="bad core reference"):
        manifest.files("nope")


def test_no_python_file_lists_rtl_sources() -> None:
    """RTL file lists live in the core files only (generators name their outputs)."""
    allowed = {"siftqual/ground/rdl_gen.py"}
    bad = []
    for p in REPO_ROOT.rglob("*.py"):
        rel = p.relative_to(REPO_ROOT).as_posix()
        if rel.startswith((".venv", "build")) or "/tests/" in rel or rel in allowed:
            continue
        if re.search(r"""["'][\w/]*rtl/\w+\.sv["']""", p.read_text()):
            bad.append(rel)
    assert bad == []
