"""The certification report: inputs -> one :class:`Document` -> HTML, PDF, JSON, JUnit.

Structured like a space project's verification report (ECSS-Q-ST-60-02C /
ECSS-Q-ST-60-03C: verification control and traceability), one module per
section (``section_*.py``); the verdict rules are in :mod:`verdict`, applied
to the typed inputs of :mod:`collect` before any section is laid out.
"""

from __future__ import annotations

import datetime as _dt
import json
from pathlib import Path
from typing import Any

from siftqual.reports import (
    section_campaigns,
    section_configuration,
    section_coverage,
    section_performance,
    section_regression,
    section_scope,
    section_synthesis,
    section_traceability,
    section_waivers,
)
from siftqual.reports.collect import Inputs, collect
from siftqual.reports.context import Context
from siftqual.reports.document import Document
from siftqual.reports.spec import spec_requirements, traced
from siftqual.reports.verdict import assess

__all__ = ["build", "generate", "spec_requirements"]

#: Sections in document order: title, builder.  The scope is built last (it counts
#: the checks of the others) and the regression before the matrix (as the old order).
SECTIONS = (
    ("Document identification and scope", section_scope.build),
    ("Configuration identification", section_configuration.build),
    ("Requirements traceability matrix", section_traceability.build),
    ("Regression results", section_regression.build),
    ("Functional and code coverage", section_coverage.build),
    ("Fault-injection campaigns", section_campaigns.build),
    ("Synthesis resources", section_synthesis.build),
    ("Performance", section_performance.build),
    ("Waivers, open items and non-conformances", section_waivers.build),
)


def build(inp: Inputs, config: dict[str, Any], out: Path) -> Context:
    """The document of ``inp`` and what summary.json and junit.xml need."""
    now = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    rev = config["git"]["short"] or "no-git"
    reqs = traced(inp.closure, spec_requirements())
    a = assess(
        regressions=inp.regressions,
        pytest=inp.pytest,
        requirements=reqs,
        closure=inp.closure,
        campaigns=inp.campaigns,
        steps=inp.commands,
        missing=inp.missing(),
    )
    doc = Document(
        title="siftqual verification report",
        subtitle="FPGA keypoint-matching core: verification control and traceability",
        doc_id=f"SIFTQUAL-VR-{rev}",
        revision=f"{rev}{' (work tree modified)' if config['git']['dirty'] else ''}, {now}",
        date=now,
        config_id=config["id"],
        verdict=a.verdict,
        identity=[],
    )
    ctx = Context(inp, config, out, reqs, a, doc)
    sections = [(doc.section(title), fn) for title, fn in SECTIONS]
    for sec, fn in sections[1:]:
        fn(ctx, sec)
    sections[0][1](ctx, sections[0][0])
    doc.identity = [
        ("Document", doc.doc_id),
        ("Revision", doc.revision),
        ("Configuration", doc.config_id),
        (
            "Design under test",
            "match_top (dut/match), variants "
            + (", ".join(section_scope.variants(ctx)) or "none in the evidence"),
        ),
        ("Verdict", doc.verdict),
        ("Non-conformances", str(len(a.nonconformances))),
        ("Open items", str(len(a.open_items))),
    ]
    return ctx


def generate(
    out: Path,
    src: Path,
    config: dict[str, Any] | None = None,
    formats: tuple[str, ...] = ("html", "pdf"),
) -> dict[str, Any]:
    """Read ``src``, write report.html, report.pdf, summary.json, junit.xml to ``out``.

    ``config``: a configuration record of :func:`configuration.identify`
    (default: taken now).  ``formats``: which of the two renderings to write
    (both unless a caller, such as a test of the verdict, needs only one).
    """
    from siftqual.reports import html, junit, pdf
    from siftqual.reports.configuration import identify

    inp = collect(src)
    out.mkdir(parents=True, exist_ok=True)
    ctx = build(inp, config or identify(), out)
    doc, a = ctx.doc, ctx.assessment
    html_path = html.render(doc, out / "report.html") if "html" in formats else None
    pdf_path = pdf.render(doc, out / "report.pdf") if "pdf" in formats else None
    junit_path = junit.write(ctx.junit, out / "junit.xml")
    counts = {
        suite: {
            st: sum(1 for c in cases if c["status"] == st) for st in ("pass", "fail", "skipped")
        }
        for suite, cases in ctx.junit.items()
    }
    summary = {
        "verdict": doc.verdict,
        "document": doc.doc_id,
        "revision": doc.revision,
        "configuration": ctx.config["id"],
        "configuration_record": ctx.config,
        "source": str(src),
        "inputs": inp.found,
        "not_run": [what for what, _ in inp.missing()],
        "counts": counts,
        "nonconformances": [x.as_dict() for x in a.nonconformances],
        "open_items": [x.as_dict() for x in a.open_items],
        "requirements": [
            {
                "id": r.id,
                "status": r.status,
                "level": r.level,
                "method": section_traceability.method(r),
                "waiver": r.waiver,
            }
            for r in ctx.requirements
        ],
        "sections": ctx.sections,
        "plots": ctx.plots,
        "files": {
            "html": str(html_path) if html_path else None,
            "pdf": str(pdf_path) if pdf_path else None,
            "junit": str(junit_path),
        },
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str) + "\n")
    return summary
