"""Test tiers: a test file says itself whether it builds or runs RTL.

``make test-fast`` runs the tests that build no RTL (the model, the codecs,
the statistics, the report, the tooling's own logic) and one small RTL
build; ``make test`` adds every test marked ``sim``; ``make test-slow`` runs
the ``slow`` ones (full 2048x1088 frames, long streams).  A test is ``sim``
when it builds a Verilator model, runs a simulation or runs Yosys, and says
so where it is written: ``pytestmark = pytest.mark.sim`` for a whole file,
``@pytest.mark.sim`` on one test.  No central list names them, so a new
block's tests need no edit here.

The same marks tell the coverage closure where a pytest test verifies a
requirement (:func:`is_rtl_test`): a ``sim`` test produced its evidence from
the RTL (a cocotb test, a C++ harness, a synthesis or lint of it), any other
from the reference model or the tools alone.  The marks are read from the
file's syntax tree, so the closure needs no pytest collection.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

from siftqual.ground.paths import REPO_ROOT

#: The one small RTL build of ``make test-fast``: the toolchain works end to end.
FAST_RTL = ("dut/prim/dv/test_prim_tmr_reg.py",)


def _is_sim_mark(node: ast.expr) -> bool:
    """``pytest.mark.sim`` (or a list or tuple holding it)."""
    if isinstance(node, (ast.List, ast.Tuple)):
        return any(_is_sim_mark(e) for e in node.elts)
    if isinstance(node, ast.Call):
        node = node.func
    return (
        isinstance(node, ast.Attribute)
        and node.attr == "sim"
        and isinstance(node.value, ast.Attribute)
        and node.value.attr == "mark"
    )


@functools.cache
def sim_marks(path: Path) -> tuple[bool, frozenset[str]]:
    """(whole file is ``sim``, the tests marked ``sim`` one by one) of a test file."""
    try:
        tree = ast.parse(path.read_text(), str(path))
    except (OSError, SyntaxError):
        return False, frozenset()
    whole = False
    tests: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "pytestmark" for t in node.targets
        ):
            whole = whole or _is_sim_mark(node.value)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)) and any(
            _is_sim_mark(d) for d in node.decorator_list
        ):
            tests.add(node.name)
    return whole, frozenset(tests)


def is_rtl_test(path: str, name: str = "", root: Path = REPO_ROOT) -> bool:
    """True when the test ``path::name`` (repository-relative path, test name without
    parameters) is marked ``sim``: it builds, simulates or synthesizes RTL."""
    whole, tests = sim_marks(root / path)
    return whole or (name.split("[")[0] in tests if name else False)
