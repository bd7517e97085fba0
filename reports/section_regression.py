"""Section 4, regression results: each variant's regression (and block-level evidence),
failures with the commands that reproduce them, and the pytest run."""

from __future__ import annotations

from typing import Any

from siftqual.ground.variants import VARIANTS
from siftqual.reports.context import NOT_RECORDED, NOT_RUN, Context, f
from siftqual.reports.document import Para, Section, Table
from siftqual.reports.inputs_runs import Junit, Regression


def _variant(ctx: Context, sec: Section, r: Regression) -> dict[str, Any]:
    ctx.present(f"regress/{r.variant}")
    # A regression folder of another name (regress/blocks) is evidence, not a variant.
    s = sec.sub(f"Variant {r.variant}" if r.variant in VARIANTS else f"Regression {r.variant}")
    total = sum(r.counts.values())
    s.add(
        Table(
            ["item", "value"],
            [
                ["folder", str(r.folder)],
                ["profile", r.profile or NOT_RECORDED],
                ["executor", r.executor or NOT_RECORDED],
                ["tests", str(total)],
                *[[k, str(v)] for k, v in r.counts.items()],
                ["wall time", f(r.duration_s, ".1f", " s")],
                ["junit.xml", "present" if r.junit else NOT_RUN],
            ],
            widths=[1, 3],
        )
    )
    by_test: dict[str, list[Any]] = {}
    for x in r.results:
        by_test.setdefault(x.test, []).append(x)
    s.add(
        Table(
            ["test", "runs", "passed", "time (s)"],
            [
                [
                    t,
                    str(len(xs)),
                    str(sum(x.status == "pass" for x in xs)),
                    f(sum(x.duration or 0.0 for x in xs), ".1f"),
                ]
                for t, xs in sorted(by_test.items())
            ],
            caption="Runs per test module.",
            widths=[3, 1, 1, 1],
        )
    )
    failed = r.failed()
    if failed:
        s.add(
            Table(
                ["run", "status", "message", "reproduce"],
                [[x.id, x.status, x.message, x.reproduce or NOT_RECORDED] for x in failed],
                caption="Failed runs and the commands that reproduce them.",
                status=1,
                widths=[3, 1, 3, 4],
            )
        )
    else:
        s.add(Para("No failed run."))
    ctx.junit.setdefault(f"regression-{r.variant}", [])
    for x in r.results:
        ctx.check(
            f"regression-{r.variant}",
            x.id,
            "pass" if x.status == "pass" else "fail",
            x.message or x.status,
            time=x.duration,
        )
    return {
        "tests": total,
        **r.counts,
        "duration_s": r.duration_s,
        "failed": [x.id for x in failed],
    }


def _pytest(ctx: Context, sec: Section, j: Junit) -> dict[str, Any]:
    ctx.present("pytest/junit.xml")
    s = sec.sub("Model and classification tests (pytest)")
    n = {k: j.count(k) for k in ("fail", "error", "skipped")}
    s.add(
        Table(
            ["tests", "failures", "errors", "skipped", "time (s)"],
            [[str(j.tests), str(n["fail"]), str(n["error"]), str(n["skipped"]), f(j.time, ".1f")]],
        )
    )
    if j.failed:
        s.add(
            Table(
                ["test", "status", "message"],
                [[c.name, c.status, c.message] for c in j.failed],
                status=1,
                widths=[3, 1, 4],
            )
        )
    ctx.junit["model-tests"] = [
        {
            "name": c.name,
            "status": {"error": "fail"}.get(c.status, c.status),
            "message": c.message,
            "time": c.time,
        }
        for c in j.cases
    ]
    return {
        "tests": j.tests,
        "failures": n["fail"],
        "errors": n["error"],
        "skipped": n["skipped"],
        "time": j.time,
    }


def build(ctx: Context, sec: Section) -> None:
    """Fill section 4."""
    per_variant: dict[str, Any] = {}
    ctx.missing(sec, "regressions")
    for r in ctx.inp.regressions:
        per_variant[r.variant] = _variant(ctx, sec, r)
    if ctx.inp.pytest is not None:
        per_variant["pytest"] = _pytest(ctx, sec, ctx.inp.pytest)
    ctx.sections["regression"] = per_variant
