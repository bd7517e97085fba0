"""The requirements of dut/SPEC.md, and the traceability list the report shows.

The SPEC is the contract: every requirement it numbers appears in the report,
with the closure's status when closure.json has it and "not covered"
otherwise.
"""

from __future__ import annotations

import re
from pathlib import Path

from siftqual.ground.paths import REPO_ROOT
from siftqual.reports.inputs_closure import Closure, Requirement

SPEC = REPO_ROOT / "dut" / "SPEC.md"


def spec_requirements(spec: Path = SPEC) -> list[tuple[str, str]]:
    """(ID, short title) of every numbered requirement, in SPEC order."""
    text = spec.read_text()
    out: list[tuple[str, str]] = []
    for m in re.finditer(r"\*\*(REQ-[A-Z]+-\d+)\*\*\s*(.*?)(?:\n\n|$)", text, re.S):
        body = " ".join(m.group(2).split())
        t = re.match(r"\*([^*]+?)\*", body)
        title = t.group(1) if t else body.split(". ")[0]
        title = title.rstrip(".:, ")
        out.append((m.group(1), title if len(title) <= 90 else title[:89] + "..."))
    return out


def traced(closure: Closure | None, spec: list[tuple[str, str]]) -> list[Requirement]:
    """The closure's requirements, then every SPEC requirement it lacks (not covered);
    without a closure, every SPEC requirement not covered."""
    titles = dict(spec)
    if closure is None:
        return [Requirement(rid, title) for rid, title in spec]
    reqs = [r for r in closure.requirements]
    for r in reqs:
        r.title = r.title or titles.get(r.id, "")
    known = {r.id for r in reqs}
    reqs += [
        Requirement(rid, title, note="absent from closure.json")
        for rid, title in spec
        if rid not in known
    ]
    return reqs
