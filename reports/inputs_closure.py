"""Typed requirement closure (coverage/closure.json) and waiver register (waivers.yaml)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from siftqual.coverage.testplan import LEVEL_NONE, verification_level
from siftqual.reports.inputs_fields import bad, flag, mapping, number, objects, strings, text

#: Requirement statuses of closure.json (siftqual/coverage/closure.py).
STATUSES = ("pass", "pass_with_waivers", "waived", "fail", "not_covered")


@dataclass(frozen=True)
class Evidence:
    """A test of a requirement and its status in the given JUnit files."""

    id: str
    status: str
    required: bool = True


@dataclass(frozen=True)
class Coverpoint:
    """A coverpoint of a requirement."""

    name: str
    covered: bool
    percent: float | None


@dataclass
class Requirement:
    """One requirement with its evidence, status and verification level."""

    id: str
    title: str
    status: str = "not_covered"
    tests: list[Evidence] = field(default_factory=list)
    coverpoints: list[Coverpoint] = field(default_factory=list)
    waiver: str | None = None
    note: str | None = None
    level: str = LEVEL_NONE  #: rtl, model or none (siftqual.coverage.testplan)


@dataclass(frozen=True)
class Hole:
    """A coverage or test hole and whether a waiver accepts it."""

    kind: str
    what: str
    waived: bool
    rationale: str | None = None


@dataclass
class Closure:
    """closure.json."""

    requirements: list[Requirement]
    holes: list[Hole]
    closed: bool | None
    problems: list[str]
    unused_waivers: list[str]
    command: str | None = None

    def hole_waived(self, name: str) -> bool:
        """Whether the closure accepted hole ``name`` under a waiver."""
        return any(h.what == name and h.waived for h in self.holes)

    def module_waived(self, module: str) -> bool:
        """Whether the closure names code holes of ``module`` and accepted every one."""
        mine = [h for h in self.holes if h.what.startswith(f"code:{module}:")]
        return bool(mine) and all(h.waived for h in mine)


def closure(value: Any, path: Path) -> Closure:
    """closure.json, validated; a requirement without ``level`` (older closure files)
    gets it from its tests, by the rule the closure uses."""
    d = mapping(value, str(path))
    reqs = []
    for i, r in enumerate(objects(d, "requirements", str(path))):
        where = f"{path}: requirements[{i}]"
        rid = text(r, "id", where)
        if not rid:
            raise bad(f"{where}: id", "a requirement ID", r.get("id"))
        tests = [
            Evidence(
                text(t, "id", where, "") or "",
                text(t, "status", where, "not_run") or "not_run",
                flag(t, "required", where) is not False,
            )
            for t in objects(r, "tests", where)
        ]
        level = text(r, "level", where) or verification_level([(t.id, t.status) for t in tests])
        reqs.append(
            Requirement(
                id=rid,
                title=text(r, "title", where, "") or "",
                status=text(r, "status", where, "not_covered") or "not_covered",
                tests=tests,
                coverpoints=[
                    Coverpoint(
                        text(c, "name", where, "") or "",
                        bool(flag(c, "covered", where)),
                        number(c, "percent", where),
                    )
                    for c in objects(r, "coverpoints", where)
                ],
                waiver=text(r, "waiver", where),
                note=text(r, "note", where),
                level=level,
            )
        )
    where = str(path)
    holes = [
        Hole(
            text(h, "kind", where, "") or "",
            text(h, "what", where, "") or "",
            bool(flag(h, "waived", where)),
            text(h, "rationale", where),
        )
        for h in objects(d, "holes", where)
    ]
    return Closure(
        requirements=reqs,
        holes=holes,
        closed=flag(d, "closed", where),
        problems=strings(d, "problems", where),
        unused_waivers=strings(d, "unused_waivers", where),
        command=text(d, "command", where),
    )


@dataclass(frozen=True)
class Waiver:
    """One entry of the waiver register: the hole patterns it names, and why."""

    id: str  #: W-01, W-02 ... in file order
    patterns: list[str]
    requirement: str | None
    rationale: str | None
    approved_by: str | None


def waivers(data: Any) -> list[Waiver]:
    """The entries of a parsed waivers.yaml (a mapping with ``waivers:`` or a list)."""
    if isinstance(data, dict):
        data = data.get("waivers", [data])
    out = []
    for k, w in enumerate(data or []):
        x = w if isinstance(w, dict) else {"what": str(w)}
        what = x.get("what") or x.get("id") or x.get("name") or str(x)
        pats = [str(p) for p in what] if isinstance(what, list) else [str(what)]

        def field_(key: str, x: dict[str, Any] = x) -> str | None:
            return str(x[key]) if x.get(key) else None

        out.append(
            Waiver(
                f"W-{k + 1:02d}",
                pats,
                field_("requirement"),
                field_("rationale"),
                field_("approved_by"),
            )
        )
    return out
