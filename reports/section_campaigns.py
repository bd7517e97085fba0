"""Section 6, fault-injection campaigns (dut/SPEC.md REQ-FI-6): rates with 95 %
Clopper-Pearson intervals, AVF per structure, FIT and MTBF per orbit, and the
hardened variant's zero-claims."""

from __future__ import annotations

from typing import Any

from siftqual.reports import plots
from siftqual.reports.context import NOT_RECORDED, NOT_RUN, Context, f
from siftqual.reports.document import Para, Section, Table
from siftqual.reports.inputs_campaigns import Campaign, Rate
from siftqual.reports.verdict import ZERO_CLAIM_LIMIT


def _ci(r: Rate | dict[str, Any]) -> str:
    return f"{100 * r['p']:.2f} % [{100 * r['lo']:.2f}, {100 * r['hi']:.2f}]"


def _sample(s: dict[str, Any]) -> str:
    """Required injections, whether reached, and the margin achieved."""
    if not s:
        return NOT_RECORDED
    reached = "sufficient" if s.get("sufficient") else "not reached"
    m = s.get("achieved_margin")
    margin = f(100 * m if m is not None else None, ".1f", " %")
    return f"{s.get('required', '?')} ({reached}; margin achieved {margin})"


def _workload(w: dict[str, Any]) -> str:
    if not w:
        return NOT_RECORDED
    return (
        f"{w.get('photo')} {w.get('width')}x{w.get('height')}, {w.get('frames')} frames, "
        f"feature limit {w.get('feature_limit')}"
    )


def _side_by_side(ctx: Context, sec: Section, cs: list[Campaign]) -> None:
    st = [c.statistics or {} for c in cs]
    rows = [
        ["variant", *[c.identity.variant for c in cs]],
        ["fault model", *[f"{c.identity.model} seed {c.identity.seed}" for c in cs]],
        ["workload", *[_workload(c.identity.workload) for c in cs]],
        ["injections", *[f"{c.injections_done} / {c.injections_planned}" for c in cs]],
        ["bits in scope", *[f"{c.selected_bits:,}" for c in cs]],
    ]
    for k in list(st[0]["rates"]["overall"]) if cs else []:
        rows.append([k, *[_ci(s["rates"]["overall"][k]) for s in st]])
    rows.append(["failure", *[_ci(s["failure"]) for s in st]])
    rows.append(
        [
            "failure, one-sided 95 % upper",
            *[f"{100 * s['failure']['one_sided_upper']:.3f} %" for s in st],
        ]
    )
    rows.append(
        ["sample size for +-1 % (Leveugle)", *[_sample(s.get("sample_size") or {}) for s in st]]
    )
    sec.add(Table(["", *[c.label for c in cs]], rows, widths=[2, *[3] * len(cs)]))
    ctx.figure(
        sec,
        plots.campaign_rates([c.raw for c in cs], ctx.figures_dir / "campaign_rates.png"),
        "Outcome rates per campaign with 95 % intervals (REQ-FI-6).",
    )


def _avf(ctx: Context, sec: Section, cs: list[Campaign]) -> None:
    for c in cs:
        s = c.statistics or {}
        arow = [
            [n, str(r.get("bits", "-")), str(r["n"]), _ci(r)]
            for n, r in sorted(s.get("avf", {}).items())
        ]
        arow += [
            [n, str(r.get("bits", "-")), "0", f"{100 * r.get('avf', 1):.0f} % (assumed)"]
            for n, r in sorted(s.get("uninjected_structures", {}).items())
        ]
        sec.add(
            Table(
                ["structure", "bits", "injections", "AVF [95 % CI]"],
                arow,
                caption=f"{c.label}: AVF per structure (uninjected structures assumed AVF 1).",
                widths=[2.5, 1, 1, 3],
            )
        )
    ctx.figure(
        sec,
        plots.campaign_avf([c.raw for c in cs], ctx.figures_dir / "campaign_avf.png"),
        "AVF per injected structure, campaigns side by side.",
    )


def _fit(ctx: Context, sec: Section, cs: list[Campaign]) -> dict[str, Any]:
    orbits = sorted({k for c in cs for k, v in c.fit.items() if v})
    rows = []
    out: dict[str, Any] = {}
    for orbit in orbits:
        for c in cs:
            fit = c.fit.get(orbit)
            if not fit:
                continue
            mt = [1e9 / x if x else float("inf") for x in (fit["nominal"], fit["hi"], fit["lo"])]
            rows.append(
                [
                    orbit,
                    c.label,
                    f"{fit['nominal']:.3g} [{fit['lo']:.3g}, {fit['hi']:.3g}]",
                    f"{mt[0]:.3g} [{mt[1]:.3g}, {mt[2]:.3g}]",
                    f"{mt[0] / 8766:.3g}",
                ]
            )
            out.setdefault(c.label, {})[orbit] = {
                "fit": fit["nominal"],
                "fit_lo": fit["lo"],
                "fit_hi": fit["hi"],
                "mtbf_hours": mt[0],
            }
    sec.add(
        Table(
            ["orbit", "campaign", "FIT [95 % CI]", "MTBF h [95 % CI]", "MTBF years"],
            rows,
            caption="FIT = sum of bits x FIT/bit x AVF; MTBF = 1e9 / FIT "
            "(fault_injection/orbits.py upset rates).",
            widths=[1.2, 2, 2.5, 2.5, 1],
        )
    )
    ctx.figure(
        sec,
        plots.campaign_fit([c.raw for c in cs], ctx.figures_dir / "campaign_fit.png"),
        "FIT per orbit with 95 % intervals.",
    )
    return out


def _zero_claims(ctx: Context, sec: Section) -> None:
    checks = ctx.assessment.zero_claims
    limit = f"{100 * ZERO_CLAIM_LIMIT:.1f} %"
    for z in checks:
        ctx.check(
            "fault-campaigns",
            z.name,
            "pass" if z.ok else "fail",
            f"{z.count} events, one-sided 95 % upper {100 * z.upper:.3f} %",
        )
    if not checks:
        why = "no hardened campaign of single-bit upsets in protected sites"
        ctx.check("fault-campaigns", "hardened zero-claims", "skipped", f"{NOT_RUN}: {why}")
        sec.add(Para(f"Zero-claims: {NOT_RUN} ({why}).", "notrun"))
        return
    sec.add(
        Para(
            "The hardened variant claims no silent data corruption and no uncorrectable "
            "error for a single-bit upset in a site it protects (the hardened campaigns of "
            "the single-bit model restricted to TMR and ECC sites; a double-bit campaign's "
            "uncorrectable events are the SECDED detections it exists to show): each "
            f"class's one-sided 95 % upper bound must be below {limit} (about 3,000 "
            "injections without such an event are needed)."
        ),
        Table(
            ["campaign", "class", "events", "upper bound", "limit", "status"],
            [
                [
                    z.campaign,
                    z.outcome,
                    str(z.count),
                    f"{100 * z.upper:.3f} %",
                    f"< {limit}",
                    "pass" if z.ok else "violated",
                ]
                for z in checks
            ],
            status=5,
            widths=[2, 2, 1, 1, 1, 1],
        ),
    )


def build(ctx: Context, sec: Section) -> None:
    """Fill section 6."""
    sec.add(
        Para(
            "Single-event-upset campaigns per variant (dut/SPEC.md REQ-FI-6): outcome "
            "rates with two-sided 95 % Clopper-Pearson intervals, the failure rate with "
            "its one-sided upper bound, AVF per structure, FIT and MTBF per orbit."
        )
    )
    if ctx.missing(sec, "campaigns") or ctx.inp.campaigns is None:
        ctx.check("fault-campaigns", "hardened zero-claims", "skipped", f"{NOT_RUN}: no campaign")
        ctx.sections["campaigns"] = NOT_RUN
        return
    ctx.present("campaigns/campaigns.json")
    cs = ctx.inp.campaigns.with_results
    _side_by_side(ctx, sec.sub("Campaigns side by side"), cs)
    _avf(ctx, sec.sub("AVF per structure"), cs)
    fit = _fit(ctx, sec.sub("FIT and MTBF per orbit"), cs)
    _zero_claims(ctx, sec.sub("Zero-claims of the hardened variant"))
    ctx.sections["campaigns"] = {
        "campaigns": [
            {
                "label": c.label,
                "variant": c.identity.variant,
                "injections": c.injections_done,
                "counts": (c.statistics or {}).get("counts"),
                "failure": (c.statistics or {}).get("failure"),
                "zero_claims": c.raw.get("zero_claims"),
                "avf": {k: v["p"] for k, v in (c.statistics or {}).get("avf", {}).items()},
            }
            for c in cs
        ],
        "fit": fit,
        "zero_claim_limit": ZERO_CLAIM_LIMIT,
        "throughput": [
            {
                "campaign": c.label,
                "injections": c.throughput.injections if c.throughput else None,
                "seconds": c.throughput.seconds if c.throughput else None,
                "per_hour": c.throughput.per_hour if c.throughput else None,
            }
            for c in cs
        ],
    }
