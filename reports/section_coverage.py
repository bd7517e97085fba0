"""Section 5, functional and code coverage: per covergroup and per module, the holes,
and a bar plot each."""

from __future__ import annotations

from typing import Any

from siftqual.reports import plots
from siftqual.reports.context import MAX_ROWS, NOT_RECORDED, NOT_RUN, Context, f
from siftqual.reports.document import Para, Section, Table
from siftqual.reports.inputs_evidence import CodeCoverage, Functional


def _functional(ctx: Context, sec: Section, fj: Functional) -> dict[str, Any]:
    ctx.present("coverage/functional.json")
    tot = fj.total
    sec.add(
        Para(
            f"Tool {fj.tool or NOT_RECORDED}, {fj.runs or '?'} runs; "
            f"{tot.get('covered', '?')} of {tot.get('bins', '?')} bins covered "
            f"({f(tot.get('percent'), '.1f', ' %')})."
        )
    )
    closure = ctx.inp.closure
    rows = []
    for g in fj.covergroups:
        rows.append(
            [
                g.name,
                ", ".join(g.requirements) or "-",
                f"{100 * g.coverage:.1f} %",
                f"{g.covered} / {g.bins}",
                ", ".join(g.holes) or "none",
            ]
        )
        waived = bool(g.holes) and closure is not None
        waived = waived and all(closure.hole_waived(f"{g.name}.{b}") for b in g.holes)
        ctx.check(
            "functional-coverage",
            g.name,
            "pass" if not g.holes else "skipped",
            ("holes: " + ", ".join(g.holes)) if g.holes else "",
            waived=waived,
        )
    sec.add(
        Table(
            ["covergroup", "requirements", "coverage", "bins", "holes"],
            rows,
            widths=[2, 2, 1, 1, 4],
        )
    )
    ctx.figure(
        sec,
        plots.functional_coverage(fj.raw, ctx.figures_dir / "functional.png"),
        "Functional coverage per covergroup.",
    )
    return {
        "total": tot,
        "covergroups": len(rows),
        "holes": sum(len(g.holes) for g in fj.covergroups),
    }


def _cell(d: dict[str, int] | None) -> str:
    if not d or not d.get("total"):
        return "-"
    return f"{d['covered']}/{d['total']} ({100 * d.get('covered', 0) / d['total']:.1f} %)"


def _code(ctx: Context, sec: Section, cj: CodeCoverage) -> dict[str, Any]:
    ctx.present("coverage/code/summary.json")
    types = cj.types
    rows = [
        [m.module, *[_cell(m.counts.get(t)) for t in types], str(m.uncovered)] for m in cj.modules
    ]
    rows.append(["total", *[_cell(cj.total.get(t)) for t in types], "-"])
    sec.add(
        Para(
            f"Tool {cj.tool or NOT_RECORDED}, {cj.runs or '?'} runs; "
            f"merged data {cj.merged or NOT_RECORDED}, "
            f"LCOV {cj.lcov or NOT_RECORDED}."
        ),
        Table(["module", *types, "holes"], rows, widths=[2, *[1.5] * len(types), 0.7]),
    )
    ctx.figure(
        sec,
        plots.code_coverage(cj.raw, ctx.figures_dir / "code.png"),
        "Code coverage per module.",
    )
    holes = [(m.module, h) for m in cj.modules for h in m.holes]
    total_holes = sum(m.uncovered for m in cj.modules)
    if holes:
        hrows = [
            [
                mod,
                h.type,
                f"{h.file}:{h.line}",
                h.what + (f" ({h.points} transitions)" if h.type == "toggle" else ""),
            ]
            for mod, h in holes[:MAX_ROWS]
        ]
        sec.add(
            Table(
                ["module", "type", "where", "what"],
                hrows,
                caption=f"Code coverage holes: {total_holes}, {len(hrows)} listed "
                "(the rest in coverage/code/summary.json and the LCOV file).",
                widths=[1.5, 1, 3, 3],
            )
        )
    closure = ctx.inp.closure
    for m in cj.modules:
        n = m.uncovered
        ctx.check(
            "code-coverage",
            m.module,
            "pass" if not n else "skipped",
            f"{n} holes" if n else "",
            waived=bool(n) and closure is not None and closure.module_waived(m.module),
        )
    return {"total": cj.total, "modules": len(cj.modules), "holes": total_holes}


def build(ctx: Context, sec: Section) -> None:
    """Fill section 5."""
    fsec, fj = sec.sub("Functional coverage"), ctx.inp.functional
    fsum = _functional(ctx, fsec, fj) if fj is not None else None
    if fj is None:
        ctx.missing(fsec, "functional")
    csec, cj = sec.sub("Code coverage"), ctx.inp.code
    csum = _code(ctx, csec, cj) if cj is not None else None
    if cj is None:
        ctx.missing(csec, "code")
    ctx.sections["coverage"] = {"functional": fsum or NOT_RUN, "code": csum or NOT_RUN}
