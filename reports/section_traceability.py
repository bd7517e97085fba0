"""Section 3, the requirements traceability matrix (verification control document):
every requirement of dut/SPEC.md with its method, the level it was verified at,
its evidence and status."""

from __future__ import annotations

from siftqual.coverage.testplan import LEVEL_MODEL, LEVEL_NONE, LEVEL_RTL
from siftqual.reports.context import Context, f
from siftqual.reports.document import Para, Section, Table
from siftqual.reports.inputs_closure import Requirement

STATUS_WORD = {
    "pass": "pass",
    "pass_with_waivers": "pass with waivers",
    "fail": "fail",
    "not_covered": "not covered",
    "waived": "waived",
}
#: Where a requirement was verified (closure.json's level).
LEVEL_WORD = {LEVEL_RTL: "RTL", LEVEL_MODEL: "model only", LEVEL_NONE: "no test run"}


def method(r: Requirement) -> str:
    """The verification method (ECSS: test, analysis, review of design, inspection)."""
    methods = []
    if r.tests or r.coverpoints:
        methods.append("test")
    if r.id.startswith(("REQ-FI-", "REQ-HARD-")) or r.id == "REQ-SYS-2":
        methods.append("analysis")
    return ", ".join(methods) or "review of design"


def word(status: str) -> str:
    """The status as the report writes it."""
    return STATUS_WORD.get(status, status)


def build(ctx: Context, sec: Section) -> None:
    """Fill section 3."""
    inp = ctx.inp
    if inp.closure is not None:
        ctx.present("coverage/closure.json")
        source = "coverage/closure.json"
    else:
        ctx.missing(sec, "closure")
        source = "dut/SPEC.md only (no closure.json): every requirement not covered"
    rows = []
    counts = dict.fromkeys(STATUS_WORD, 0)
    levels = dict.fromkeys(LEVEL_WORD, 0)
    for r in ctx.requirements:
        counts[r.status] = counts.get(r.status, 0) + 1
        levels[r.level] = levels.get(r.level, 0) + 1
        ev = [f"{t.id} ({t.status})" for t in r.tests]
        ev += [f"cp {c.name} {f(c.percent, '.0f', ' %')}" for c in r.coverpoints]
        level = LEVEL_WORD.get(r.level, r.level)
        rows.append([r.id, r.title, method(r), level, "; ".join(ev) or "-", word(r.status)])
        msg = r.waiver or r.note or ""
        text = f"{word(r.status)}, {level}"
        ctx.check(
            "requirements",
            r.id,
            {"pass": "pass", "pass_with_waivers": "pass", "fail": "fail"}.get(r.status, "skipped"),
            f"{text}: {msg}" if msg else text,
            waived=r.status == "waived",
        )
    sec.add(
        Para(
            f"Source: {source}. Every requirement of dut/SPEC.md with its verification "
            "method (ECSS: test, analysis, review of design, inspection), the level it was "
            "verified at, the evidence (regression tests and coverpoints) and its status. "
            "The level is RTL when a test of it that ran simulated or synthesized the RTL "
            "(a siftqual regress entry, a cocotb test, a C++ harness, a synthesis), model "
            "only when only tests of the reference model, codecs or tools did: a model-only "
            "pass says nothing of RTL. 'pass with waivers': every "
            "test passed, and coverage holes are accepted by waivers; 'waived': the "
            "verification itself is waived."
        ),
        Para(
            "Status counts: "
            + ", ".join(f"{word(k)} {v}" for k, v in counts.items())
            + ". Verified on RTL: "
            + f"{levels[LEVEL_RTL]}; on the model only: {levels[LEVEL_MODEL]}; "
            + f"no test run: {levels[LEVEL_NONE]}."
        ),
        Table(
            ["requirement", "title", "method", "level", "evidence", "status"],
            rows,
            status=5,
            widths=[1.3, 2.6, 1, 1.1, 3.2, 1],
        ),
    )
    if inp.closure is not None and inp.closure.closed is False:
        sec.add(Para("closure.json: coverage closure is not reached (closed: false).", "note"))
    ctx.sections["requirements"] = {
        "source": source,
        "total": len(ctx.requirements),
        **counts,
        "levels": levels,
    }
