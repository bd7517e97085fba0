"""RTL modules the testplan's tests build, and the requirement that answers for each.

A block lands with its manifest (its ``.core`` file), its tests and its
testplan entries.  Code coverage measures every module a regression build
compiles, and a module that no requirement names as a ``code:<module>``
coverpoint has holes nobody reviews: the closure of the main job then fails
(closure.py), but only after a whole ``make qualify``.  This check finds the
same gap statically, from the testplan alone, so that ``make test-fast``
fails on it:

* a ``regress:<entry>.<testcase>`` test builds the files of its testlist
  entry's source core (uvm_env/regress/testlist.yaml ``sources``);
* a ``pytest:`` test of the RTL (the ``sim`` tier) under ``dut/<block>/``
  builds the default target of the block's cores (``dut/<block>/*.core``);
* every module declared in those files must be a ``code:<module>``
  coverpoint of some requirement, or be waived as a whole by a waiver whose
  ``what`` matches ``code:<module>`` (a module kept out of the closure, with
  its rationale).
"""

from __future__ import annotations

import fnmatch
import re
from collections.abc import Iterable
from pathlib import Path

from siftqual.ground import sources as manifest
from siftqual.ground.paths import REPO_ROOT
from siftqual.ground.test_tiers import is_rtl_test

from .testplan import Entry, Waiver

#: A module declaration at the start of a line (SystemVerilog; lifetimes allowed).
_MODULE = re.compile(r"^[ \t]*module\s+(?:automatic\s+|static\s+)?([A-Za-z_]\w*)", re.M)
_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
#: The suffixes of the HDL files a build compiles (control files declare no module).
_HDL = (".sv", ".v", ".svh", ".vh")


def declared_modules(files: Iterable[Path]) -> set[str]:
    """The modules declared in ``files`` (comments stripped first)."""
    out: set[str] = set()
    for f in files:
        if f.suffix in _HDL:
            out.update(_MODULE.findall(_COMMENT.sub("", f.read_text())))
    return out


def _regress_files(entry: str) -> list[Path]:
    from siftqual.uvm_env.regress import testlist

    for e in testlist.load():
        if e.name == entry:
            return [REPO_ROOT / "dut" / s for s in e.sources]
    return []


def _block_files(path: str) -> list[Path]:
    parts = Path(path).parts
    if len(parts) < 3 or parts[0] != "dut":
        return []
    root = (REPO_ROOT / "dut" / parts[1]).resolve()
    files: list[Path] = []
    for name, core in manifest.cores().items():
        if core.root.resolve() == root:
            files += manifest.sources(name)
    return files


def built_modules(entries: Iterable[Entry]) -> dict[str, list[str]]:
    """Module -> the testplan tests (``tests`` and ``also``) that build it."""
    out: dict[str, list[str]] = {}
    cache: dict[str, list[Path]] = {}
    for e in entries:
        for test in [*e.tests, *e.also]:
            kind, _, rest = test.partition(":")
            if kind == "regress":
                key = "regress:" + rest.partition(".")[0]
                if key not in cache:
                    cache[key] = _regress_files(rest.partition(".")[0])
            else:
                path, _, node = rest.partition("::")
                if not is_rtl_test(path, node.split("::")[-1]):
                    continue
                key = "block:" + "/".join(Path(path).parts[:2])
                if key not in cache:
                    cache[key] = _block_files(path)
            for module in sorted(declared_modules(cache[key])):
                users = out.setdefault(module, [])
                if test not in users:
                    users.append(test)
    return out


def named_modules(entries: Iterable[Entry]) -> set[str]:
    """The modules some requirement names as a ``code:<module>`` coverpoint."""
    return {c[5:] for e in entries for c in e.coverpoints if c.startswith("code:")}


def module_waiver(module: str, waivers: Iterable[Waiver]) -> Waiver | None:
    """A waiver that keeps ``module`` as a whole out of the closure, or None."""
    return next(
        (w for w in waivers if fnmatch.fnmatchcase(f"code:{module}", w.what)),
        None,
    )


def unnamed_modules(entries: list[Entry], waivers: list[Waiver]) -> list[str]:
    """One line per module a testplan test builds that no requirement names and no
    waiver keeps out: the gap the closure of the main job would fail on."""
    named = named_modules(entries)
    problems = []
    for module, tests in sorted(built_modules(entries).items()):
        if module in named or module_waiver(module, waivers) is not None:
            continue
        problems.append(
            f"module {module} is built by {tests[0]}"
            + (f" and {len(tests) - 1} more test(s)" if len(tests) > 1 else "")
            + " but is a code: coverpoint of no requirement and has no module waiver"
        )
    return problems
