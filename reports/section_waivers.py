"""Section 9: the waiver register, the requirements and holes it accepts, and the
non-conformances and open items of the verdict (reports/verdict.py)."""

from __future__ import annotations

import fnmatch

from siftqual.reports.context import MAX_ROWS, NOT_RECORDED, Context
from siftqual.reports.document import Para, Section, Table
from siftqual.reports.inputs_closure import Waiver
from siftqual.reports.section_traceability import word
from siftqual.reports.verdict import Item


def _waiver_of(hole: str, register: list[Waiver]) -> str:
    for w in register:
        if any(fnmatch.fnmatchcase(hole, p) for p in w.patterns):
            return w.id
    return "-"


def _items(sec: Section, head: str, prefix: str, items: list[Item], none: str) -> None:
    if not items:
        sec.add(Para(none))
        return
    sec.add(
        Table(
            [head, "kind", "what", "detail"],
            [[f"{prefix}-{i + 1:03d}", x.kind, x.what, x.detail] for i, x in enumerate(items)],
            widths=[1, 1.5, 3, 4],
        )
    )


def build(ctx: Context, sec: Section) -> None:
    """9.1 the waiver register (one row per waivers.yaml entry, the holes it accepts
    counted), 9.2 each requirement with waivers, 9.3 each waived hole with its waiver:
    the rationale is written once, in the register; 9.4 and 9.5 the verdict's findings."""
    inp = ctx.inp
    w = sec.sub("Waivers")
    register = inp.waivers or []
    waived = [h for h in (inp.closure.holes if inp.closure else []) if h.waived]
    by_hole = {h.what: _waiver_of(h.what, register) for h in waived}
    wrows = [
        [
            x.id,
            " ".join(x.patterns),
            str(sum(1 for v in by_hole.values() if v == x.id)),
            x.requirement or "any",
            x.rationale or "-",
            x.approved_by or NOT_RECORDED,
        ]
        for x in register
    ]
    if wrows:
        w.add(
            Table(
                [
                    "waiver",
                    "holes named (patterns)",
                    "holes",
                    "requirement",
                    "rationale",
                    "approved by",
                ],
                wrows,
                caption="Waiver register (coverage/waivers.yaml): each waiver once, "
                "with the number of holes of this run it accepts.",
                widths=[0.8, 3.2, 0.6, 1.1, 4.6, 1.1],
            )
        )
    else:
        w.add(Para("No waiver."))
    if inp.waivers_file:
        w.add(Para(f"Waiver file: {inp.waivers_file}.", "note"))
    if inp.closure and inp.closure.unused_waivers:
        unused = ", ".join(inp.closure.unused_waivers)
        w.add(Para(f"Waivers that match no hole: {unused}.", "note"))
    rrows = []
    for r in ctx.requirements:
        if r.status == "waived" or r.waiver:
            text = r.waiver or ""
            ids = [x.id for x in register if x.rationale and x.rationale.strip() in text]
            rrows.append([r.id, word(r.status), ", ".join(sorted(ids)) or text or "-"])
    if rrows:
        sec.sub("Requirements with waivers").add(
            Table(
                ["requirement", "status", "waivers applied"],
                rrows,
                caption="'pass with waivers': every test passed and the waivers accept "
                "coverage holes; 'waived': the requirement's verification itself (a test "
                "that did not run) is waived.",
                widths=[2, 1.6, 6.4],
            )
        )
    if waived:
        hrows = [[h.kind, h.what, by_hole[h.what]] for h in waived[:MAX_ROWS]]
        sec.sub("Waived holes").add(
            Table(
                ["kind", "hole", "waiver"],
                hrows,
                caption=f"{len(waived)} waived holes, {len(hrows)} listed (all in "
                "coverage/closure.json); a toggle hole is one signal, every bit.",
                widths=[1.2, 7.6, 1.2],
            )
        )
    a = ctx.assessment
    _items(sec.sub("Non-conformances"), "NCR", "NCR", a.nonconformances, "No non-conformance.")
    _items(sec.sub("Open items"), "item", "OI", a.open_items, "No open item.")
    ctx.sections["waivers"] = {
        "waivers": len(wrows),
        "nonconformances": len(a.nonconformances),
        "open_items": len(a.open_items),
    }
