"""A new block is a description and plugins: a toy block in a temporary tree shows up
in every place that lists blocks, with no shared file touched.  REQ-SYS-2.

The toy (``dut/toy`` outside the checkout, found through SIFTQUAL_BLOCK_PATH) has
RTL, a core file, a block.yaml, testlist and testplan fragments and a plugin
module of each kind on PYTHONPATH.  The tests read the command lines' choices,
the regression's entries, the testplan, the bench sections, the report's scope
and the package list, and synthesize the toy through ``siftqual synth --top``.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from collections.abc import Iterator
from pathlib import Path
from types import SimpleNamespace

import pytest

from siftqual.ground import blocks
from siftqual.ground.paths import BLOCK_PATH_ENV

ROOT = Path(__file__).resolve().parents[2]

TOY_SV = """\
// A toy block: a registered counter, for the block-description tests.
module toy_top #(
  parameter int unsigned Width = 8
) (
  input  logic             clk_i,
  input  logic             rst_ni,
  input  logic             en_i,
  output logic [Width-1:0] count_o
);
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) count_o <= '0;
    else if (en_i) count_o <= count_o + 1'b1;
  end
endmodule
"""
TOY_CORE = """\
CAPI=2:
name: siftqual:toy:top:0.1
filesets:
  rtl:
    files: [rtl/toy_top.sv]
    file_type: systemVerilogSource
targets:
  default:
    filesets: [rtl]
    toplevel: toy_top
"""
TOY_BLOCK = """\
name: toy
title: a toy counter
core: siftqual:toy:top
requirements: [SYS]
parameters: {Width: 8}
fault_sites:
  - ["count_o", control, toy_counter]
  - ["*", control, toy_control]
plugins:
  campaign: toy_plugins
  bench: toy_plugins
  sim: toy_plugins
testlist: dv/testlist.yaml
testplan: dv/testplan.yaml
"""
TOY_TESTLIST = """\
tests:
  - name: toy_smoke
    module: test_toy
    testcases: [counts]
    profiles: [smoke]
"""
TOY_COCOTB = """\
import cocotb


@cocotb.test()
async def counts(dut):
    pass
"""
#: The toy's requirement, built here so that no file cites an ID the SPEC lacks.
TOY_REQ = "-".join(("REQ", "TOY", "1"))
TOY_TESTPLAN = f"""\
requirements:
- id: {TOY_REQ}
  desc: the toy counts
  tests: [regress:toy_smoke.counts]
"""
TOY_PLUGINS = """\
from siftqual.bench.section import Section

TITLE = "toy block (toy_top)"
AFTER = ()
INPUT = "a .toy file"


def section(full, earlier):
    return Section([1], "toy figures", [{"toy": 1}])


def accepts(path):
    return path.suffix == ".toy"


def run(args):
    print("toy simulated", args.keypoints.name)
    return 0
"""


@pytest.fixture
def toy(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """The toy block's tree; the environment points at it for the test's duration."""
    root = tmp_path / "blocks"
    d = root / "toy"
    (d / "rtl").mkdir(parents=True)
    (d / "dv").mkdir()
    (d / "rtl" / "toy_top.sv").write_text(TOY_SV)
    (d / "toy.core").write_text(TOY_CORE)
    (d / "block.yaml").write_text(TOY_BLOCK)
    (d / "dv" / "testlist.yaml").write_text(TOY_TESTLIST)
    (d / "dv" / "test_toy.py").write_text(TOY_COCOTB)
    (d / "dv" / "testplan.yaml").write_text(TOY_TESTPLAN)
    plugins = tmp_path / "py"
    plugins.mkdir()
    (plugins / "toy_plugins.py").write_text(TOY_PLUGINS)
    monkeypatch.setenv(BLOCK_PATH_ENV, str(root))
    monkeypatch.syspath_prepend(str(plugins))
    yield d
    sys.modules.pop("toy_plugins", None)


def _choices(argv: list[str], option: str) -> list[str]:
    """The choices of ``option`` of the ``siftqual`` subcommand ``argv``."""
    from siftqual.cli import build_parser

    sub = next(
        a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)
    ).choices[argv[0]]
    for a in sub._actions:
        if option in a.option_strings:
            return list(a.choices or [])
    raise AssertionError(f"{argv[0]} has no {option}")


def test_the_toy_is_a_block(toy: Path) -> None:
    b = blocks.block("toy")
    assert b.top == "toy_top" and b.root == toy
    assert b.fault_sites[0] == ("count_o", "control", "toy_counter")
    assert "toy" in blocks.campaign_choices()
    assert blocks.synth_tops()["toy_top"] == "siftqual:toy:top"


def test_every_command_offers_the_toy(toy: Path) -> None:
    assert "toy" in _choices(["campaign"], "--block")
    assert "toy_top" in _choices(["synth"], "--top")
    assert "toy" in _choices(["sim"], "--block")
    assert "toy" in _choices(["regress"], "--block")
    assert "toy" in _choices(["bench"], "--only")


def test_the_regression_and_testplan_read_its_fragments(toy: Path) -> None:
    from siftqual.coverage.testplan import TESTPLAN, load_testplan
    from siftqual.uvm_env.regress import testlist

    (entry,) = [e for e in testlist.load() if e.block == "toy"]
    assert entry.name == "toy_smoke" and entry.toplevel == "toy_top"
    assert entry.test_dir == (toy / "dv").resolve() and entry.error is None
    assert entry.sources == (str(toy / "rtl" / "toy_top.sv"),)  # outside dut/: as it is
    assert TOY_REQ in {e.id for e in load_testplan(TESTPLAN)}


def test_bench_runs_its_section(toy: Path, tmp_path: Path) -> None:
    from siftqual.bench import run

    assert "toy" in run.block_sections()
    report = run.main(tmp_path / "bench", full=False, sections=("toy",))
    assert report["toy_cycles"] == [{"toy": 1}]
    assert report["match_cycles"] is None


def test_sim_hands_its_input_to_the_toy(toy: Path, tmp_path: Path, capsys) -> None:
    from siftqual.cli import main

    f = tmp_path / "stream.toy"
    f.write_text("x")
    assert main(["sim", str(f), "-o", str(tmp_path / "o")]) == 0
    assert "toy simulated stream.toy" in capsys.readouterr().out


def test_the_report_scope_lists_it(toy: Path) -> None:
    from siftqual.reports.section_scope import block_rows

    ctx = SimpleNamespace(inp=SimpleNamespace(regressions=[]), requirements=[])
    rows = {r[0]: r for r in block_rows(ctx)}  # type: ignore[arg-type]
    assert rows["toy"][1] == "toy_top" and rows["toy"][3] == "REQ-SYS"


def test_a_block_folder_is_packaged(tmp_path: Path) -> None:
    """setup.py finds a new block's package and data on disk (a copy of the
    packaging files beside a toy dut/ folder)."""
    import importlib.util

    shutil.copy(ROOT / "setup.py", tmp_path / "setup.py")
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    d = tmp_path / "dut" / "toy" / "dv"
    d.mkdir(parents=True)
    for p in (tmp_path / "dut", d.parent, d):
        (p / "__init__.py").write_text("")
    (d.parent / "block.yaml").write_text(TOY_BLOCK)
    spec = importlib.util.spec_from_file_location("toy_setup", tmp_path / "setup.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert {"siftqual.dut.toy", "siftqual.dut.toy.dv"} <= set(mod.packages())
    assert "block.yaml" in mod.block_data()["siftqual.dut.toy"]


@pytest.mark.sim
def test_synth_synthesizes_the_toy(toy: Path, tmp_path: Path, capsys) -> None:
    """siftqual synth --top toy_top: the toy's core, its description's parameters."""
    from siftqual.cli import main

    out = tmp_path / "synth.json"
    assert main(["synth", "--top", "toy_top", "--no-cache", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "toy_top" in text
    import json

    (r,) = json.loads(out.read_text())["results"]
    assert r["ff"] == 8  # Width 8: the counter's flops
