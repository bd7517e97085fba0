"""Coverage closure: every SPEC requirement against its tests and coverpoints.

Per requirement of the testplan (coverage/testplan.yaml, see testplan.py):

* ``fail``        a test of it failed (or errored) in a given JUnit file;
* ``not_covered`` a test of ``tests`` did not run (or only skipped; a test of
  ``also`` may be absent), or a coverpoint has a
  hole no waiver covers, or the requirement has no test and no coverpoint;
* ``waived``      its verification itself is waived: a test of it did not run
  and a written waiver accepts that (or nothing of it passed or was covered);
* ``pass_with_waivers`` every test ran and passed, and the coverage holes it
  has (functional bins, code points) are each covered by a written waiver;
* ``pass``        every test passed and every coverpoint is covered.

``level`` says where it was verified (testplan.verification_level): ``rtl``
when a test of it that ran simulated or synthesized the RTL (a regress entry,
a cocotb test, a C++ harness, a synthesis), ``model`` when only tests of the
model, codecs or tools did, ``none`` when no test of it ran.

Tests are matched against JUnit testcases: ``regress:<entry>.<testcase>`` is a
``siftqual regress`` case of classname ``regress.<entry>`` named
``<testcase>`` or ``<testcase>[params,seed]`` (every shape and seed must pass);
``pytest:<path>::<test>`` is pytest's classname (the path with dots, without
.py, plus any class) and name (``<test>`` or ``<test>[param]``).

Holes (``kind``, ``what``): ``test`` (a test that did not run: its ID),
``functional`` (an uncovered bin: ``group.coverpoint.label``), ``code`` (an
entry of code/summary.json's holes: ``code:<module>:<type>:<file>:<line>``),
``missing`` (a coverpoint no given result file has).  A waiver's ``what`` is
an fnmatch pattern over these names.

The check is closed when there is no problem: the SPEC and the testplan name
the same requirements, no test failed, and every hole is waived.
"""

from __future__ import annotations

import fnmatch
import json
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from siftqual.ground.errors import SiftqualError

from .modules import module_waiver, named_modules
from .testplan import (
    LEVEL_NONE,
    Entry,
    Waiver,
    load_testplan,
    load_waivers,
    spec_requirements,
    verification_level,
)

# ---- test results -------------------------------------------------------------------------------


def read_junit(paths: Sequence[Path]) -> dict[str, list[tuple[str, str]]]:
    """classname -> [(testcase name, pass/fail/skipped)] over every JUnit file."""
    out: dict[str, list[tuple[str, str]]] = {}
    for path in paths:
        try:
            root = ET.parse(path).getroot()
        except OSError as exc:
            raise SiftqualError(f"{path}: cannot read ({exc.strerror})") from None
        except ET.ParseError as exc:
            raise SiftqualError(f"{path}: not a JUnit XML file ({exc})") from None
        if root.tag not in ("testsuites", "testsuite"):
            raise SiftqualError(f"{path}: not a JUnit XML file (root <{root.tag}>)")
        for case in root.iter("testcase"):
            status = "pass"
            if case.find("failure") is not None or case.find("error") is not None:
                status = "fail"
            elif case.find("skipped") is not None:
                status = "skipped"
            out.setdefault(case.get("classname", ""), []).append((case.get("name", ""), status))
    return out


def _junit_key(test: str) -> tuple[str, str]:
    kind, _, rest = test.partition(":")
    if kind == "regress":
        entry, _, case = rest.partition(".")
        return f"regress.{entry}", case
    path, *inner = rest.split("::")
    classname = path[: -len(".py")].replace("/", ".")
    if len(inner) > 1:
        classname += "." + ".".join(inner[:-1])
    return classname, inner[-1]


def status_of_test(test: str, results: dict[str, list[tuple[str, str]]]) -> str:
    """pass, fail, skipped or not_run of one testplan test over its JUnit cases."""
    classname, name = _junit_key(test)
    found = [s for n, s in results.get(classname, []) if n == name or n.startswith(name + "[")]
    if not found:
        return "not_run"
    if "fail" in found:
        return "fail"
    return "pass" if "pass" in found else "skipped"


# ---- coverpoints ------------------------------------------------------------------------------


def _read_json(path: Path | None, what: str) -> dict[str, Any] | None:
    if path is None:
        return None
    try:
        doc = json.loads(path.read_text())
    except OSError as exc:
        raise SiftqualError(f"{path}: cannot read ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise SiftqualError(f"{path}: not a {what} JSON file ({exc})") from None
    if not isinstance(doc, dict):
        raise SiftqualError(f"{path}: not a {what} JSON file")
    return doc


@dataclass
class Point:
    """One testplan coverpoint after evaluation."""

    name: str
    percent: float | None
    holes: list[tuple[str, str]] = field(default_factory=list)  # (kind, what)
    unknown: str | None = None  # a problem: the name is not in the given results


def functional_point(name: str, doc: dict[str, Any] | None) -> Point:
    """``group``, ``group.coverpoint`` or ``group.coverpoint.label`` in functional.json."""
    if doc is None:
        return Point(name, None, [("missing", name)])
    group, _, rest = name.partition(".")
    groups = {g["name"]: g for g in doc.get("covergroups", [])}
    if group not in groups:
        return Point(name, None, [("missing", name)], f"no covergroup {group!r} in functional.json")
    bins = [
        b
        for b in groups[group]["bins"]
        if not rest or b["name"] == rest or b["name"].startswith(rest + ".")
    ]
    if not bins:
        return Point(name, None, [("missing", name)], f"no bin {rest!r} in covergroup {group!r}")
    covered = sum(bool(b["covered"]) for b in bins)
    holes = [("functional", f"{group}.{b['name']}") for b in bins if not b["covered"]]
    return Point(name, round(100.0 * covered / len(bins), 2), holes)


def code_hole_name(module: str, hole: dict[str, Any]) -> str:
    """``code:<module>:<type>:<file>:<line>:<what>``, the name a waiver matches: the
    file relative to the repository, ``what`` a line or branch point's kind (``if``,
    ``else``, ``case``, ...), a cover's name, or a toggled signal (all its bits)."""
    return (
        f"code:{module}:{hole.get('type', '')}:{hole.get('file', '')}:"
        f"{hole.get('line', '')}:{hole.get('what', '')}"
    )


def code_point(name: str, doc: dict[str, Any] | None) -> Point:
    """``code:<module>`` in code/summary.json: its line percentage and its holes."""
    module = name.partition(":")[2]
    if doc is None:
        return Point(name, None, [("missing", name)])
    mods = {m.get("module"): m for m in doc.get("modules", [])}
    if module not in mods:
        return Point(name, None, [("missing", name)], f"no module {module!r} in the code summary")
    m = mods[module]
    line = m.get("line") or {}
    total, cov = int(line.get("total", 0)), int(line.get("covered", 0))
    holes = [("code", code_hole_name(module, h)) for h in m.get("holes", [])]
    return Point(name, round(100.0 * cov / total, 2) if total else 100.0, holes)


# ---- the check ----------------------------------------------------------------------------------


def _waiver_for(what: str, req: str, waivers: list[Waiver]) -> Waiver | None:
    for w in waivers:
        if (w.requirement is None or w.requirement == req) and fnmatch.fnmatchcase(what, w.what):
            return w
    return None


def closure(
    testplan: Path,
    junit: Sequence[Path],
    functional: Path | None = None,
    code: Path | None = None,
    waivers: Path | None = None,
    spec: Path | None = None,
) -> dict[str, Any]:
    """The closure.json document (``closed`` False when ``problems`` is not empty)."""
    reqs = spec_requirements(spec) if spec is not None else spec_requirements()
    entries = load_testplan(testplan)
    good_waivers, problems = load_waivers(waivers)
    results = read_junit(junit)
    fdoc = _read_json(functional, "functional coverage")
    cdoc = _read_json(code, "code coverage summary")

    by_id: dict[str, Entry] = {}
    for e in entries:
        if e.id in by_id:
            problems.append(f"{e.id} appears twice in the testplan")
        by_id.setdefault(e.id, e)
    for rid, title in reqs.items():
        if rid not in by_id:
            problems.append(f"{rid} ({title[:60]}) is in dut/SPEC.md but not in the testplan")
    for e in entries:
        if e.id not in reqs:
            problems.append(f"the testplan names {e.id}, which dut/SPEC.md does not define")

    holes: dict[tuple[str, str], dict[str, Any]] = {}
    used: set[int] = set()
    if cdoc is not None:
        # Every module the code coverage measured answers to some requirement: a
        # module no coverpoint names would have holes that nobody reviews (or a
        # module waiver, ``code:<module>``, keeps it out with its rationale).
        mapped = named_modules(entries)
        for m in cdoc.get("modules", []):
            name = str(m.get("module"))
            if name in mapped:
                continue
            w = module_waiver(name, good_waivers)
            if w is not None:
                used.add(id(w))
                continue
            problems.append(
                f"code coverage module {name} is not a coverpoint of any requirement in "
                "the testplan"
            )
    out_reqs = []
    for rid, title in reqs.items():
        e = by_id.get(rid)
        if e is None:
            out_reqs.append(
                {
                    "id": rid,
                    "title": title,
                    "tests": [],
                    "coverpoints": [],
                    "status": "not_covered",
                    "waiver": None,
                    "level": LEVEL_NONE,
                }
            )
            continue
        req_holes: list[tuple[str, str]] = []
        tests = []
        failed = False
        for t in e.tests:
            st = status_of_test(t, results)
            tests.append({"id": t, "status": st})
            if st == "fail":
                failed = True
                problems.append(f"{rid}: test {t} failed")
            elif st in ("not_run", "skipped"):
                req_holes.append(("test", t))
        for t in e.also:  # development evidence: counts when run, not required
            st = status_of_test(t, results)
            tests.append({"id": t, "status": st, "required": False})
            if st == "fail":
                failed = True
                problems.append(f"{rid}: test {t} failed")
        points = []
        for cp in e.coverpoints:
            p = code_point(cp, cdoc) if cp.startswith("code:") else functional_point(cp, fdoc)
            if p.unknown:
                problems.append(f"{rid}: coverpoint {cp}: {p.unknown}")
            req_holes.extend(p.holes)
            points.append({"name": cp, "covered": not p.holes, "percent": p.percent})
        if not e.tests and not e.coverpoints:
            problems.append(f"{rid}: the testplan lists no test and no coverpoint")
        rationales: list[str] = []
        unwaived = 0
        test_waived = False  # a waiver accepts that a test of it did not run
        for kind, what in req_holes:
            w = _waiver_for(what, rid, good_waivers)
            h = holes.setdefault(
                (kind, what), {"kind": kind, "what": what, "waived": True, "rationale": None}
            )
            if w is None:
                unwaived += 1
                h["waived"] = False
                problems.append(f"{rid}: {kind} hole {what} has no waiver")
            else:
                used.add(id(w))
                test_waived = test_waived or kind == "test"
                h["rationale"] = h["rationale"] or w.rationale
                if w.rationale not in rationales:
                    rationales.append(w.rationale)
        if failed:
            status = "fail"
        elif unwaived or (not e.tests and not e.coverpoints):
            status = "not_covered"
        elif rationales:
            evidence = any(t["status"] == "pass" for t in tests) or any(
                p["covered"] for p in points
            )
            status = "waived" if test_waived or not evidence else "pass_with_waivers"
        else:
            status = "pass"
        out_reqs.append(
            {
                "id": rid,
                "title": title,
                "tests": tests,
                "coverpoints": points,
                "status": status,
                "waiver": "; ".join(rationales) if rationales else None,
                "level": verification_level([(t["id"], t["status"]) for t in tests]),
            }
        )
    for h in holes.values():
        if not h["waived"]:
            h["rationale"] = None
    unused = [w.what for w in good_waivers if id(w) not in used]
    return {
        "requirements": out_reqs,
        "holes": list(holes.values()),
        "closed": not problems,
        "problems": problems,
        "unused_waivers": unused,
    }
