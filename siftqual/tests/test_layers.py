"""The package's layers, checked on every import the code makes.

Every ``import`` and ``from ... import`` of every Python file is read from
its syntax tree, also those inside functions (a lazy import is still a
dependency).  The rules:

* no import cycle between modules;
* no cycle between folders: two folders never import each other, directly
  or through a third;
* the ground layer (``siftqual/ground``) imports nothing of siftqual above it;
* the blocks (``dut``, ``uvm_env``, ``fault_injection``, ``reports``,
  ``siftqual/coverage``) never import the commands (``siftqual/*.py``,
  ``siftqual/bench``), which sit on top.
"""

from __future__ import annotations

import ast
import functools
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
#: Folders mapped into the ``siftqual`` distribution (pyproject.toml package-dir).
TOPS = {
    "siftqual": "siftqual",
    "uvm_env": "siftqual.uvm_env",
    "dut": "siftqual.dut",
    "fault_injection": "siftqual.fault_injection",
    "reports": "siftqual.reports",
}
GROUND = "siftqual.ground"
#: The commands: every module straight under ``siftqual/`` (``siftqual.cli``,
#: ``siftqual.sim_frontend``, ...), found on disk so that a new one is never
#: missed, and the bench and the package's own tests.
COMMANDS = (
    *sorted(f"siftqual.{p.stem}" for p in (ROOT / "siftqual").glob("*.py") if p.stem != "__init__"),
    "siftqual.bench",
    "siftqual.tests",
)
#: The areas of the package, lowest first: each may import only those before it
#: (and itself).  The reference model, the codecs and the camera sit below both
#: the blocks' DV libraries (``dut``) and the environment (``uvm_env``), so those
#: two never import each other both ways.
AREAS = (
    "siftqual.ground",
    "siftqual.net",
    "siftqual.model",
    "siftqual.camera",
    "siftqual.dut",
    "siftqual.uvm_env",
    "siftqual.fault_injection",
    "siftqual.coverage",
    "siftqual.reports",
)


def _modules() -> dict[str, Path]:
    mods: dict[str, Path] = {}
    for top, pkg in TOPS.items():
        for path in (ROOT / top).rglob("*.py"):
            rel = path.relative_to(ROOT / top).with_suffix("")
            if "build" in rel.parts:
                continue
            parts = [p for p in rel.parts if p != "__init__"]
            mods[".".join([pkg, *parts])] = path
    return mods


def _imports(name: str, path: Path, mods: dict[str, Path]) -> set[str]:
    """The siftqual modules ``name`` imports, resolved to modules that exist."""
    tree = ast.parse(path.read_text(), str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()

    def add(target: str) -> None:
        while target and target not in mods:
            target = target.rpartition(".")[0]
        if target and target != name:
            out.add(target)

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("siftqual"):
                    add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                full = ".".join([*base, *([node.module] if node.module else [])])
            else:
                full = node.module or ""
            if not full.startswith("siftqual"):
                continue
            for alias in node.names:
                add(f"{full}.{alias.name}" if f"{full}.{alias.name}" in mods else full)
    return out


@functools.cache
def _graph() -> tuple[dict[str, Path], dict[str, set[str]]]:
    mods = _modules()
    return mods, {m: _imports(m, p, mods) for m, p in mods.items()}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one node (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _is_package(m: str, mods: dict[str, Path]) -> bool:
    return mods[m].name == "__init__.py"


def test_walk_sees_lazy_imports() -> None:
    """The walk reads imports inside functions (the check would be blind otherwise)."""
    mods, graph = _graph()
    assert len(mods) > 150
    assert "siftqual.ground.sources" in graph["siftqual.uvm_env.regress.testlist"]


def test_no_module_cycle() -> None:
    _, graph = _graph()
    assert _cycles(graph) == []


def test_no_folder_cycle() -> None:
    mods, graph = _graph()
    folder = {m: str(p.parent.relative_to(ROOT)) for m, p in mods.items()}
    fgraph: dict[str, set[str]] = defaultdict(set)
    for m, targets in graph.items():
        for t in targets:
            if folder[m] != folder[t] and not (_is_package(t, mods) and t in m):
                fgraph[folder[m]].add(folder[t])
    assert _cycles(fgraph) == []


def _area(m: str) -> str | None:
    return next((a for a in AREAS if m == a or m.startswith(a + ".")), None)


def test_areas_import_only_lower_areas() -> None:
    """Each area imports only areas below it: dut/*/dv and uvm_env/env share the
    model, the codecs and the camera below them and never import each other both ways."""
    _, graph = _graph()
    bad = {}
    for m, ts in graph.items():
        a = _area(m)
        if a is None or ".tests" in m:
            continue
        up = sorted(t for t in ts if (b := _area(t)) and AREAS.index(b) > AREAS.index(a))
        if up:
            bad[m] = up
    assert bad == {}


def test_commands_are_found_on_disk() -> None:
    """The command list holds every module straight under siftqual/."""
    assert {"siftqual.cli", "siftqual.sim_frontend", "siftqual.qualify"} <= set(COMMANDS)


def test_ground_imports_only_ground() -> None:
    _, graph = _graph()
    bad = {
        m: sorted(t for t in ts if not t.startswith(GROUND) and t != "siftqual")
        for m, ts in graph.items()
        if m.startswith(GROUND)
    }
    assert {m: ts for m, ts in bad.items() if ts} == {}


def test_blocks_never_import_commands() -> None:
    _, graph = _graph()

    def is_command(m: str) -> bool:
        return any(m == c or m.startswith(c + ".") for c in COMMANDS)

    bad = {
        m: sorted(t for t in ts if is_command(t))
        for m, ts in graph.items()
        if not is_command(m) and ".tests" not in m
    }
    assert {m: ts for m, ts in bad.items() if ts} == {}
