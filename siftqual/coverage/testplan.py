"""The testplan (coverage/testplan.yaml) and the waivers (coverage/waivers.yaml).

Testplan, in the spirit of OpenTitan's: one entry per requirement of
dut/SPEC.md::

    requirements:
      - id: REQ-MATCH-3
        desc: keypoints beyond feature_limit are not stored   # optional
        tests:
          - regress:kp_filter.suppression_and_limit   # testlist entry . cocotb testcase
          - pytest:siftqual/model/tests/test_matcher.py::test_limit
        coverpoints:
          - features.count              # functional: group, group.coverpoint, group.coverpoint.bin
          - code:match_kp_filter        # code coverage of one RTL module

``tests`` are the qualification evidence: ``make qualify`` runs every one
of them (siftqual/qualify.py reads this list), and a test of it that
did not run is a hole.  ``also`` lists further tests of the requirement from
the development regression (``make test``, nightly regress entries): their
results count when given (a failure fails the requirement), their absence
does not.

The level a test verifies at is where its evidence came from: a ``regress:``
entry simulates the RTL in the regression (``siftqual regress``); a
``pytest:`` test (also ``synth:`` and ``lint:``) verifies the RTL when it
builds, simulates or synthesizes it (a cocotb test, a C++ harness, a Yosys
run: the ``sim`` tier of siftqual/ground/test_tiers.py, the one list that
also decides ``make test-fast``), and the model, the codecs or the tools
otherwise.  A requirement none of whose run tests touched the RTL is
verified on the model only (:func:`verification_level`).

``synth:<test>`` stands for ``pytest:siftqual/tests/test_synth.py::<test>`` and
``lint:<path>`` for ``pytest:<path>::test_lint`` (the synthesis and Verilator
lint evidence of RTL-structural requirements such as REQ-SYS-2).

Waivers::

    waivers:
      - what: "code:match_top:toggle:*"      # a hole's name; fnmatch patterns allowed
        requirement: REQ-TX-1                # optional: only holes of this requirement
        rationale: why the hole is acceptable
        approved_by: verification lead      # a role
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from siftqual.ground import blocks
from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT
from siftqual.ground.test_tiers import is_rtl_test

SPEC = REPO_ROOT / "dut" / "SPEC.md"
TESTPLAN = REPO_ROOT / "coverage" / "testplan.yaml"
WAIVERS = REPO_ROOT / "coverage" / "waivers.yaml"

_HEADING = re.compile(r"\*\*(REQ-[A-Z]+-\d+)\*\*\s*(.*)")
_REQ_ID = re.compile(r"REQ-[A-Z]+-\d+")
_TEST_KINDS = ("regress", "pytest", "synth", "lint")


def spec_requirements(spec: Path = SPEC) -> dict[str, str]:
    """Requirement ID -> title (the rest of its heading line), in SPEC order."""
    try:
        text = spec.read_text()
    except OSError as exc:
        raise SiftqualError(f"{spec}: cannot read the SPEC ({exc.strerror})") from None
    out: dict[str, str] = {}
    for rid, rest in _HEADING.findall(text):
        title = re.sub(r"[*`]", "", rest).strip()
        out.setdefault(rid, title[:100])
    if not out:
        raise SiftqualError(f"{spec}: no **REQ-...** requirement headings")
    return out


def normalise_test(ref: str) -> str:
    """A test reference in its ``regress:`` or ``pytest:`` form (aliases resolved)."""
    kind, sep, rest = ref.partition(":")
    if not sep or kind not in _TEST_KINDS or not rest:
        raise SiftqualError(
            f"test {ref!r}: expected regress:<entry>.<testcase> or pytest:<path>::<test>"
            " (or synth:<test>, lint:<path>)"
        )
    if kind == "synth":
        return f"pytest:siftqual/tests/test_synth.py::{rest}"
    if kind == "lint":
        return f"pytest:{rest}::test_lint"
    if kind == "regress" and (rest.count(".") != 1 or rest.startswith(".") or rest.endswith(".")):
        raise SiftqualError(f"test {ref!r}: expected regress:<entry>.<testcase>")
    if kind == "pytest" and ("::" not in rest or not rest.split("::")[0].endswith(".py")):
        raise SiftqualError(f"test {ref!r}: expected pytest:<path>.py::<test>")
    return ref


#: Verification levels of a requirement (closure.json's ``level``).
LEVEL_RTL = "rtl"  #: a test of it that ran simulated (or synthesized) the RTL
LEVEL_MODEL = "model"  #: only tests of the model, codecs or tools ran
LEVEL_NONE = "none"  #: no test of it ran


def level_of_test(ref: str) -> str:
    """``rtl`` for a regress entry or an RTL pytest test (:func:`is_rtl_test`), ``model``
    for any other (normalised) test reference."""
    if ref.startswith("regress:"):
        return LEVEL_RTL
    path, _, rest = ref.removeprefix("pytest:").partition("::")
    name = rest.split("::")[-1]
    return LEVEL_RTL if is_rtl_test(path, name) else LEVEL_MODEL


def verification_level(tests: list[tuple[str, str]]) -> str:
    """The level of a requirement from its (test, status) pairs: a test that did not run
    or was skipped verifies nothing, a failed one still says where it was verified."""
    ran = [level_of_test(t) for t, st in tests if st in ("pass", "fail")]
    if LEVEL_RTL in ran:
        return LEVEL_RTL
    return LEVEL_MODEL if ran else LEVEL_NONE


@dataclass
class Entry:
    """One requirement of the testplan."""

    id: str
    desc: str = ""
    tests: list[str] = field(default_factory=list)
    coverpoints: list[str] = field(default_factory=list)
    also: list[str] = field(default_factory=list)  #: development evidence, not required


def _str_list(value: Any, where: str) -> list[str]:
    if value is None:
        return []
    if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
        raise SiftqualError(f"{where}: expected a list of strings")
    return list(value)


def load_testplan(path: Path) -> list[Entry]:
    """The testplan's entries; a malformed file is a SiftqualError naming the place.
    The bundled testplan (:data:`TESTPLAN`) is read with every block's fragment (its
    description's ``testplan``), the requirements in dut/SPEC.md's order."""
    files = plan_files() if path.resolve() == TESTPLAN.resolve() else [path]
    entries = [e for f in files for e in _load_entries(f)]
    seen: dict[str, Path] = {}
    for e in entries:
        if e.id in seen:
            raise SiftqualError(f"{e.id}: in the testplan twice")
        seen[e.id] = path
    order = {rid: i for i, rid in enumerate(spec_requirements())}
    return sorted(entries, key=lambda e: order.get(e.id, len(order)))


def plan_files() -> list[Path]:
    """The bundled testplan: the central file, then each block's fragment."""
    return [TESTPLAN, *(b.testplan for b in blocks.blocks().values() if b.testplan)]


def _load_entries(path: Path) -> list[Entry]:
    data = _load_yaml(path)
    reqs = data.get("requirements") if isinstance(data, dict) else None
    if not isinstance(reqs, list):
        raise SiftqualError(f"{path}: expected a top-level 'requirements:' list")
    entries = []
    for i, raw in enumerate(reqs):
        where = f"{path}: requirements[{i}]"
        if not isinstance(raw, dict) or not isinstance(raw.get("id"), str):
            raise SiftqualError(f"{where}: each entry needs an 'id' (REQ-...)")
        extra = set(raw) - {"id", "desc", "tests", "coverpoints", "also"}
        if extra:
            raise SiftqualError(f"{where} ({raw['id']}): unknown key {sorted(extra)[0]!r}")
        where = f"{path}: {raw['id']}"
        tests = [normalise_test(t) for t in _str_list(raw.get("tests"), f"{where}: tests")]
        also = [normalise_test(t) for t in _str_list(raw.get("also"), f"{where}: also")]
        entries.append(
            Entry(
                id=raw["id"],
                desc=str(raw.get("desc") or ""),
                tests=list(dict.fromkeys(tests)),
                coverpoints=_str_list(raw.get("coverpoints"), f"{where}: coverpoints"),
                also=[t for t in dict.fromkeys(also) if t not in tests],
            )
        )
    return entries


@dataclass
class Waiver:
    """One accepted hole."""

    what: str
    rationale: str
    approved_by: str
    requirement: str | None = None


def load_waivers(path: Path | None) -> tuple[list[Waiver], list[str]]:
    """(valid waivers, problems): a waiver without rationale or approver is rejected."""
    if path is None:
        return [], []
    data = _load_yaml(path)
    raw = data.get("waivers") if isinstance(data, dict) else None
    if raw is None and (data is None or data == {}):
        return [], []
    if not isinstance(raw, list):
        raise SiftqualError(f"{path}: expected a top-level 'waivers:' list")
    good: list[Waiver] = []
    problems: list[str] = []
    for i, w in enumerate(raw):
        what = w.get("what") if isinstance(w, dict) else None
        # One rationale may cover several named holes: `what` is a pattern or a list.
        patterns = [what] if isinstance(what, str) else what if isinstance(what, list) else []
        if not patterns or not all(isinstance(x, str) and x for x in patterns):
            problems.append(f"waiver {i} of {path}: no 'what' (the hole it waives)")
            continue
        name = f"waiver {i} ({patterns[0]}{', ...' if len(patterns) > 1 else ''})"
        rationale = w.get("rationale")
        approver = w.get("approved_by")
        req = w.get("requirement")
        if not isinstance(rationale, str) or not rationale.strip():
            problems.append(f"{name}: rejected, no rationale")
            continue
        if not isinstance(approver, str) or not approver.strip():
            problems.append(f"{name}: rejected, no approved_by (a role)")
            continue
        if req is not None and (not isinstance(req, str) or not _REQ_ID.fullmatch(req)):
            problems.append(f"{name}: rejected, requirement {req!r} is not a REQ ID")
            continue
        good += [Waiver(x, rationale.strip(), approver.strip(), req) for x in patterns]
    return good, problems


def _load_yaml(path: Path) -> Any:
    try:
        return yaml.safe_load(path.read_text())
    except OSError as exc:
        raise SiftqualError(f"{path}: cannot read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise SiftqualError(f"{path}: not a text file") from None
    except yaml.YAMLError as exc:
        raise SiftqualError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None
