"""Section 1, document identification and scope: what was verified, from which
evidence, and the verification summary per junit.xml suite.  Built last: it counts
the checks every other section recorded."""

from __future__ import annotations

from siftqual.ground import blocks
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


def _block_of_entries() -> dict[str, str]:
    """Regression entry name -> block (its testlist fragment's, else its top's block)."""
    from siftqual.uvm_env.regress import testlist

    tops = {b.top: n for n, b in blocks.blocks().items()}
    return {e.name: e.block or tops.get(e.toplevel, "") for e in testlist.load()}


def block_rows(ctx: Context) -> list[list[str]]:
    """One row per block of the design (its block.yaml): its top, its requirements by
    level, and the regression jobs of it that the evidence holds."""
    owner = _block_of_entries()
    jobs: dict[str, int] = {}
    for reg in ctx.inp.regressions:
        for r in reg.results:
            b = owner.get(r.test.split(".")[0], "")
            jobs[b] = jobs.get(b, 0) + 1
    rows = []
    for name, b in blocks.blocks().items():
        reqs = [r for r in ctx.requirements if r.id.split("-")[1] in b.requirements]
        levels = ", ".join(
            f"{LEVEL_WORD[k]} {n}"
            for k in LEVEL_WORD
            if (n := sum(1 for r in reqs if r.level == k))
        )
        rows.append(
            [
                name,
                b.top,
                b.title,
                ", ".join(f"REQ-{p}" for p in b.requirements) or "-",
                levels or NOT_RUN,
                str(jobs.get(name, 0)),
            ]
        )
    return rows


def build(ctx: Context, sec: Section) -> None:
    """Fill section 1."""
    inp, doc = ctx.inp, ctx.doc
    vs = variants(ctx)
    not_run = [what for what, _ in inp.missing()]
    sec.add(
        Para(
            "This report records the verification of the blocks of the siftqual FPGA "
            "keypoint pipeline (the table below, one per dut/<block>/block.yaml) against "
            "their bit-level specification dut/SPEC.md: "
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
                ["design under test", ", ".join(b.top for b in blocks.blocks().values())],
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
    brows = block_rows(ctx)
    sec.add(
        Table(
            ["block", "top", "what it is", "requirements", "verified", "regression jobs"],
            brows,
            caption="The blocks in scope, from their descriptions: each block's requirements "
            "by the level they were verified at, and its regression jobs in the evidence.",
            widths=[1, 1, 3, 2, 2, 1],
        )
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
    ctx.sections["scope"] = {
        "variants": vs,
        "inputs": inp.found,
        "blocks": {r[0]: {"top": r[1], "regression_jobs": int(r[5])} for r in brows},
    }
