"""Every RTL module a testplan test builds answers to a requirement (or a module waiver).

A block whose modules no requirement names as a ``code:`` coverpoint lands with a
code coverage nobody reviews, and the main job's closure fails on it only after a
whole ``make qualify``: this suite finds the gap from the testplan alone, in
``make test-fast``.  REQ-SYS-2, REQ-RX-1, REQ-DOG-1.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from siftqual.coverage.modules import built_modules, declared_modules, unnamed_modules
from siftqual.coverage.testplan import (
    TESTPLAN,
    WAIVERS,
    load_testplan,
    load_waivers,
)


def test_every_built_module_is_named_by_a_requirement_or_waived() -> None:
    """REQ-SYS-2: the real testplan and waivers leave no module of a block unnamed."""
    entries = load_testplan(TESTPLAN)
    waivers, problems = load_waivers(WAIVERS)
    assert not problems, problems
    gaps = unnamed_modules(entries, waivers)
    assert not gaps, "\n".join(gaps)


def test_the_blocks_modules_are_found() -> None:
    """REQ-RX-1, REQ-DOG-1: the check sees each block's manifest through its tests: the
    receiver's and the pyramid's modules through their regress entries and cocotb tests,
    the matching core's through its regress entries."""
    built = built_modules(load_testplan(TESTPLAN))
    for module in ("gvsp_rx_parse", "bayer_demosaic", "dog_ring", "match_engine", "eth_udp_tx"):
        assert module in built, f"{module} is built by no testplan test"
    assert any(t.startswith("regress:uvm_frontend_smoke.") for t in built["gvsp_rx_parse"])
    assert any(t.startswith("pytest:dut/dog/dv/") for t in built["dog_ring"])


def _plan(tmp_path: Path, requirements: list[dict]) -> Path:
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump({"requirements": requirements}))
    return path


def test_a_new_block_without_coverpoints_fails(tmp_path: Path) -> None:
    """REQ-DOG-1: a testplan whose pyramid tests build dog_* modules that no requirement
    names fails, one line per module naming a test that builds it; a coverpoint or a
    module waiver each close the gap."""
    test = "regress:uvm_dog_smoke.DogSmokeTest"
    entries = load_testplan(_plan(tmp_path, [{"id": "REQ-DOG-1", "tests": [test]}]))
    gaps = unnamed_modules(entries, [])
    assert any(g.startswith("module dog_ring is built by " + test) for g in gaps), gaps
    assert all("code: coverpoint of no requirement" in g for g in gaps)
    named = load_testplan(
        _plan(
            tmp_path,
            [
                {
                    "id": "REQ-DOG-1",
                    "tests": [test],
                    "coverpoints": [f"code:{m}" for m in built_modules(entries)],
                }
            ],
        )
    )
    assert unnamed_modules(named, []) == []
    waivers_file = tmp_path / "waivers.yaml"
    waivers_file.write_text(
        yaml.safe_dump(
            {
                "waivers": [
                    {
                        "what": "code:dog_*",
                        "rationale": "kept out for this check",
                        "approved_by": "verification lead",
                    }
                ]
            }
        )
    )
    waivers, problems = load_waivers(waivers_file)
    assert not problems
    assert unnamed_modules(entries, waivers) == []


def test_model_tests_build_nothing(tmp_path: Path) -> None:
    """REQ-RX-1: a requirement verified by model tests alone builds no module."""
    plan = _plan(
        tmp_path,
        [
            {
                "id": "REQ-RX-1",
                "tests": ["pytest:siftqual/model/tests/test_gvsp_rx.py::test_x"],
            }
        ],
    )
    assert built_modules(load_testplan(plan)) == {}


def test_declarations_are_read_without_comments(tmp_path: Path) -> None:
    """REQ-SYS-2: modules are taken from their declarations, not from comments."""
    sv = tmp_path / "m.sv"
    sv.write_text(
        "// module not_this\n/* module nor_this */\nmodule real_one #(\n) ();\nendmodule\n"
        "  module automatic second;\nendmodule\n"
    )
    assert declared_modules([sv, tmp_path / "x.vlt"]) == {"real_one", "second"}
