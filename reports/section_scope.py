"""Section 1, document identification and scope: what was verified, from which
evidence, and the verification summary per junit.xml suite.  Built last: it counts
the checks every other section recorded."""

from __future__ import annotations

from siftqual.ground.variants import VARIANTS
from siftqual.reports.context import NOT_RUN, Context
from siftqual.reports.document import Para, Section, Table
from siftqual.reports.section_traceability import LEVEL_WORD


def variants(ctx: Context) -> list[str]:
    """The build variants the evidence covers (regress/blocks is not one)."""
    inp = ctx.inp
    found = {r.variant for r in inp.regressions}
    found |= {c.identity.variant for c in (inp.campaigns.campaigns if inp.campaigns else [])}
    found |= {r.variant for r in (inp.synth.results if inp.synth else [])}
    return [v for v in VARIANTS if v in found]


def suite_status(cases: list[dict]) -> str:
    """fail, open (a skipped check not waived), waived (every skipped one is), or pass."""
    fail = sum(1 for c in cases if c["status"] == "fail")
    skipped = sum(1 for c in cases if c["status"] == "skipped")
    waived = sum(1 for c in cases if c["status"] == "skipped" and c.get("waived"))
    if fail:
        return "fail"
    if skipped > waived:
        return "open"
    return "waived" if waived else "pass"


def _levels(ctx: Context) -> str:
    """How many requirements were verified on the RTL and how many on the model only."""
    n = {level: sum(1 for r in ctx.requirements if r.level == level) for level in LEVEL_WORD}
    return "; ".join(f"{LEVEL_WORD[k]} {v}" for k, v in n.items())


def build(ctx: Context, sec: Section) -> None:
    """Fill section 1."""
    inp, doc = ctx.inp, ctx.doc
    vs = variants(ctx)
    not_run = [what for what, _ in inp.missing()]
    sec.add(
        Para(
            "This report records the verification of the siftqual FPGA keypoint-matching "
            "core (match_top, dut/match) against its bit-level specification dut/SPEC.md: "
            "which requirement is verified by which method and evidence, at which level "
            "(RTL regression or model only), the results of the regressions, coverage, "
            "single-event-upset campaigns and synthesis, and what remains open. It follows "
            "the structure of a space project's verification report (ECSS-Q-ST-60-02C / "
            "ECSS-Q-ST-60-03C: verification control, traceability, non-conformances)."
        ),
        Table(
            ["item", "value"],
            [
                ["document", doc.doc_id],
                ["revision of this report", doc.revision],
                ["design under test", "match_top (two-bank nearest-neighbour matcher, TX)"],
                ["specification", "dut/SPEC.md"],
                ["variants in the evidence", ", ".join(vs) or NOT_RUN],
                ["evidence folder", str(inp.root)],
                ["inputs read", ", ".join(inp.found)],
                ["inputs not run", ", ".join(not_run) or "none"],
                ["requirements by level", _levels(ctx)],
                ["verdict", doc.verdict],
            ],
            widths=[1, 3],
        ),
    )
    rows = []
    for suite, cases in ctx.junit.items():
        n = {st: sum(1 for c in cases if c["status"] == st) for st in ("pass", "fail", "skipped")}
        rows.append(
            [
                suite,
                str(len(cases)),
                str(n["pass"]),
                str(n["fail"]),
                str(n["skipped"]),
                suite_status(cases),
            ]
        )
    sec.add(
        Table(
            ["evidence (junit.xml suite)", "checks", "pass", "fail", "skipped", "status"],
            rows,
            caption="Verification summary: skipped are requirements not covered or waived, "
            "holes, and inputs not run; a suite whose every skipped check is waived is "
            "'waived'; section 9 lists each.",
            status=5,
            widths=[3, 1, 1, 1, 1, 1],
        )
    )
    ctx.sections["scope"] = {"variants": vs, "inputs": inp.found}
