"""The regression testlist: loading, validation, expansion into jobs.

A bad testlist is a user's mistake and raises :class:`SiftqualError` with
one line naming the file, the entry and the field.  An entry whose cocotb
module or testcase cannot be found is not fatal: it is kept with its
``error`` set, so the rest of the regression still runs and the report
shows that one entry as an error.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from siftqual.ground import blocks
from siftqual.ground.errors import SiftqualError

#: The testlist shipped next to this module (package data).
TESTLIST = Path(__file__).resolve().parent / "testlist.yaml"
#: The repository root (uvm_env/regress/ is two levels below it).
REPO = Path(__file__).resolve().parents[2]
PROFILES = ("smoke", "nightly")
_ENTRY_KEYS = {
    "name",
    "module",
    "test_dir",
    "testcases",
    "toplevel",
    "sources",
    "params",
    "seeds",
    "profiles",
    "timeout",
    "internals",
    "variants",
}
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_.-]*$")


@dataclass(frozen=True)
class Entry:
    """One validated testlist entry."""

    name: str
    module: str
    test_dir: Path
    testcases: tuple[str, ...]
    toplevel: str
    sources: tuple[str, ...]  #: paths relative to the RTL root
    params: tuple[dict[str, int], ...]
    seeds: tuple[int, ...]
    profiles: tuple[str, ...]
    timeout: float
    #: The build opens the TMR copies and RAM arrays to VPI (upset injection).
    internals: bool = False
    #: The siftqual.ground.variants the entry runs on; empty: every variant.
    variants: tuple[str, ...] = ()
    #: Why the entry cannot run (missing module or testcase), or None.
    error: str | None = field(default=None, compare=False)
    #: The block whose fragment holds the entry; None for the central testlist's.
    block: str | None = field(default=None, compare=False)


def params_text(params: dict[str, int]) -> str:
    """``LimitMax=64,P=1`` (the ``--params`` syntax); ``default`` for none."""
    return ",".join(f"{k}={v}" for k, v in params.items()) or "default"


def parse_params(text: str) -> dict[str, int]:
    """``K=V,...`` with integer values into a dict; ``default`` or empty is {}."""
    out: dict[str, int] = {}
    if text.strip() in ("", "default"):
        return out
    for part in text.split(","):
        key, sep, value = part.partition("=")
        key = key.strip()
        if not sep or not _NAME.match(key):
            raise SiftqualError(f"--params {text!r}: expected K=V[,K=V...]")
        try:
            out[key] = int(value.strip(), 0)
        except ValueError as exc:
            raise SiftqualError(f"--params {text!r}: {key} must be an integer") from exc
    return out


def _int_list(where: str, key: str, value: Any) -> tuple[int, ...]:
    if not isinstance(value, list) or not value:
        raise SiftqualError(f"{where}: '{key}' must be a non-empty list of integers")
    for v in value:
        if not isinstance(v, int) or isinstance(v, bool) or v < 0:
            raise SiftqualError(f"{where}: '{key}' must hold integers >= 0, not {v!r}")
    return tuple(value)


def _str_list(where: str, key: str, value: Any) -> tuple[str, ...]:
    if not isinstance(value, list) or not value:
        raise SiftqualError(f"{where}: '{key}' must be a non-empty list of names")
    for v in value:
        if not isinstance(v, str) or not _NAME.match(v):
            raise SiftqualError(f"{where}: '{key}' holds a bad name {v!r}")
    return tuple(value)


def _variants(where: str, value: Any) -> tuple[str, ...]:
    from siftqual.ground.variants import VARIANTS

    names = _str_list(where, "variants", value)
    bad = [v for v in names if v not in VARIANTS]
    if bad:
        raise SiftqualError(
            f"{where}: unknown variant(s) {', '.join(bad)} (choose from {', '.join(VARIANTS)})"
        )
    return tuple(dict.fromkeys(names))


def _param_sets(where: str, value: Any) -> tuple[dict[str, int], ...]:
    if not isinstance(value, list) or not value:
        raise SiftqualError(f"{where}: 'params' must be a non-empty list of mappings")
    sets = []
    for p in value:
        if not isinstance(p, dict):
            raise SiftqualError(f"{where}: 'params' entries must be mappings, not {p!r}")
        for k, v in p.items():
            if not isinstance(k, str) or not _NAME.match(k):
                raise SiftqualError(f"{where}: bad parameter name {k!r}")
            if not isinstance(v, int) or isinstance(v, bool):
                raise SiftqualError(f"{where}: parameter {k} must be an integer, not {v!r}")
        sets.append(dict(p))
    return tuple(sets)


def _sources_of(path: Path) -> str:
    """The text of a cocotb module and of the sibling modules it imports relatively
    (``from . import x``, ``from .x import y``): an entry module made by
    ``entry_points`` lists test classes defined beside it."""
    text = path.read_text()
    tree = ast.parse(text, str(path))
    parts = [text]
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            names = [node.module] if node.module else [a.name for a in node.names]
            for name in names:
                sibling = path.parent / f"{name.split('.')[0]}.py"
                if sibling.is_file():
                    parts.append(sibling.read_text())
    return "\n".join(parts)


def _missing(test_dir: Path, module: str, testcases: tuple[str, ...]) -> str | None:
    """Why the module or a testcase is absent, or None when all are there."""
    # A dotted module (a package's, for its relative imports) is checked by its
    # last part; importing it here would need the simulator.  A testcase is an
    # async function or a test class of the module or of a sibling it imports.
    path = test_dir / f"{module.rsplit('.', 1)[-1]}.py"
    if not path.is_file():
        return f"cocotb test module {path} not found"
    text = _sources_of(path)
    absent = [
        tc
        for tc in testcases
        if not re.search(rf"^\s*(async\s+def|class)\s+{re.escape(tc)}\b", text, re.M)
    ]
    if absent:
        return f"testcase(s) {', '.join(absent)} not found in {path} or its siblings"
    return None


def _core_files(where: str, ref: object) -> list[str]:
    """The files of core ``ref`` relative to dut/ (the default RTL root, which
    ``--rtl-root`` replaces); a file outside dut/ (a block kept elsewhere, found
    through siftqual.ground.paths.BLOCK_PATH_ENV) as its absolute path."""
    from siftqual.ground import sources as manifest

    if not isinstance(ref, str):
        raise SiftqualError(f"{where}: a source set must name a core, not {ref!r}")
    dut = REPO / "dut"
    return [
        str(p.relative_to(dut)) if p.is_relative_to(dut) else str(p) for p in manifest.sources(ref)
    ]


def _read(path: Path) -> dict:
    try:
        doc = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise SiftqualError(f"{path}: cannot read the testlist ({exc.strerror})") from exc
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f" line {mark.line + 1}" if mark is not None else ""
        raise SiftqualError(f"{path}:{line} not valid YAML") from exc
    if not isinstance(doc, dict) or not isinstance(doc.get("tests"), list):
        raise SiftqualError(f"{path}: expected a mapping with a 'tests' list")
    return doc


def _test_dir(folder: Path) -> str:
    """A fragment folder as a test_dir: repository-relative inside the checkout."""
    try:
        return folder.resolve().relative_to(REPO).as_posix()
    except ValueError:
        return str(folder.resolve())


def load(path: Path | None = None) -> list[Entry]:
    """Read and validate a testlist.  The default is the bundled ``testlist.yaml``
    with every block's fragment (its description's ``testlist``) appended; a
    fragment's entries default their test_dir to its folder, their sources to the
    block's core (a source set named after the block) and their toplevel to its top."""
    bundled = path is None
    path = TESTLIST if path is None else Path(path)
    doc = _read(path)
    unknown_top = set(doc) - {"defaults", "sources", "tests"}
    if unknown_top:
        raise SiftqualError(f"{path}: unknown top-level key(s) {', '.join(sorted(unknown_top))}")
    defaults = doc.get("defaults") or {}
    if not isinstance(defaults, dict) or set(defaults) - _ENTRY_KEYS:
        raise SiftqualError(f"{path}: 'defaults' must be a mapping of entry keys")
    source_sets = doc.get("sources") or {}
    if not isinstance(source_sets, dict):
        raise SiftqualError(f"{path}: 'sources' must map names to lists of files")
    parts: list[tuple[Path, list, dict, str | None]] = [(path, doc["tests"], defaults, None)]
    if bundled:
        for b in blocks.blocks().values():
            source_sets.setdefault(b.name, b.core)
            if b.testlist is None:
                continue
            frag = _read(b.testlist)
            if set(frag) != {"tests"}:
                raise SiftqualError(f"{b.testlist}: a block's fragment holds 'tests' only")
            local = {"test_dir": _test_dir(b.testlist.parent), "sources": b.name}
            base = {**defaults, **local, "toplevel": b.top}
            parts.append((b.testlist, frag["tests"], base, b.name))
    entries: list[Entry] = []
    seen: set[str] = set()
    for where_path, tests, base, block in parts:
        entries += _entries(where_path, tests, base, source_sets, seen, block)
    return entries


def _entries(
    path: Path, tests: list, defaults: dict, source_sets: dict, seen: set[str], block: str | None
) -> list[Entry]:
    """The validated entries of one file's ``tests`` list."""
    entries: list[Entry] = []
    for i, raw in enumerate(tests):
        where = f"{path}: tests[{i}]"
        if not isinstance(raw, dict):
            raise SiftqualError(f"{where}: expected a mapping")
        if isinstance(raw.get("name"), str):
            where += f" ({raw['name']})"
        unknown = set(raw) - _ENTRY_KEYS
        if unknown:
            raise SiftqualError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}")
        e = {**defaults, **raw}
        for key in ("name", "module", "toplevel", "sources", "testcases"):
            if key not in e:
                raise SiftqualError(f"{where}: missing '{key}'")
        for key in ("name", "module", "toplevel"):
            if not isinstance(e[key], str) or not _NAME.match(e[key]):
                raise SiftqualError(f"{where}: '{key}' must be a name, not {e[key]!r}")
        if e["name"] in seen:
            raise SiftqualError(f"{where}: duplicate name {e['name']!r}")
        seen.add(e["name"])
        src = e["sources"]
        if isinstance(src, str):
            if src not in source_sets:
                raise SiftqualError(f"{where}: unknown source set {src!r}")
            src = _core_files(where, source_sets[src])
        if not isinstance(src, list) or not src or not all(isinstance(s, str) for s in src):
            raise SiftqualError(f"{where}: 'sources' must be a set name or a list of files")
        profiles = _str_list(where, "profiles", e.get("profiles", ["nightly"]))
        bad = [p for p in profiles if p not in PROFILES]
        if bad:
            raise SiftqualError(f"{where}: unknown profile(s) {', '.join(bad)}")
        timeout = e.get("timeout", 600)
        if not isinstance(timeout, int | float) or isinstance(timeout, bool) or timeout <= 0:
            raise SiftqualError(f"{where}: 'timeout' must be a positive number of seconds")
        test_dir = e.get("test_dir", "dut/match/dv")
        if not isinstance(test_dir, str):
            raise SiftqualError(f"{where}: 'test_dir' must be a path")
        tdir = (REPO / test_dir).resolve()
        testcases = _str_list(where, "testcases", e["testcases"])
        internals = e.get("internals", False)
        if not isinstance(internals, bool):
            raise SiftqualError(f"{where}: 'internals' must be true or false, not {internals!r}")
        variants = _variants(where, e["variants"]) if "variants" in e else ()
        entries.append(
            Entry(
                name=e["name"],
                module=e["module"],
                test_dir=tdir,
                testcases=testcases,
                toplevel=e["toplevel"],
                sources=tuple(src),
                params=_param_sets(where, e.get("params", [{}])),
                seeds=_int_list(where, "seeds", e.get("seeds", [1])),
                profiles=profiles,
                timeout=float(timeout),
                internals=internals,
                variants=variants,
                error=_missing(tdir, e["module"], testcases),
                block=block,
            )
        )
    return entries
