"""Section 7, synthesis resources per target and variant, the hardening overhead,
and this build against the paper's Table 3."""

from __future__ import annotations

from dataclasses import asdict

from siftqual.reports import plots
from siftqual.reports.context import NOT_RUN, Context, f
from siftqual.reports.document import Section, Table
from siftqual.reports.inputs_evidence import Synthesis, SynthResult


def _paper_caption(sj: Synthesis, ours: SynthResult | None) -> str:
    """What the Table 3 comparison means for this build's shape."""
    note = str(sj.paper.get("note", "")).rstrip(".")
    text = "Against the paper's Table 3" + (f" ({note})." if note else ".")
    lm = ours.parameters.get("LimitMax") if ours else None
    if isinstance(lm, int) and lm < 490:
        text += (
            f" This build has LimitMax {lm} (siftqual synth --quick), fewer slots than the "
            "paper's 490 features, so its BRAM is not comparable; run without --quick for "
            "LimitMax 512."
        )
    return text


def _paper(sec: Section, sj: Synthesis) -> None:
    paper = sj.paper.get("matching_kintex7_410t")
    if not paper:
        return
    ours = next((r for r in sj.results if r.target == "xc7k410t" and r.variant == "base"), None)
    rows = [
        [
            "LUT (% of XC7K410T)",
            f"{paper['lut_percent']:.1f} %",
            f"{ours.percent.get('lut', 0):.2f} %" if ours else NOT_RUN,
        ],
        ["FF", f"{paper['ff']:,}", f"{ours.ff:,}" if ours else NOT_RUN],
        [
            "BRAM (% of RAMB18)",
            f"{paper['bram18_percent']:.1f} %",
            f"{ours.percent.get('bram', 0):.2f} %" if ours else NOT_RUN,
        ],
        [
            "features / LimitMax",
            str(paper["features"]),
            str(ours.parameters.get("LimitMax")) if ours else NOT_RUN,
        ],
    ]
    sec.add(
        Table(
            ["resource", "paper Table 3 (matching, Kintex-7 410T)", "this build (xc7k410t, base)"],
            rows,
            caption=_paper_caption(sj, ours),
            widths=[2, 2, 2],
        )
    )


def build(ctx: Context, sec: Section) -> None:
    """Fill section 7."""
    sj = ctx.inp.synth
    if sj is None:
        ctx.missing(sec, "synth")
        ctx.sections["synthesis"] = NOT_RUN
        return
    ctx.present("synth/synth.json")
    rows = []
    for r in sj.results:
        p = r.percent
        rows.append(
            [
                r.target,
                r.variant,
                ", ".join([*(f"{k}={v}" for k, v in r.parameters.items()), r.lut_mapper]),
                f"{r.lut:,} ({p.get('lut', 0):.2f} %)",
                f"{r.ff:,} ({p.get('ff', 0):.2f} %)",
                f"{r.bram:,} ({p.get('bram', 0):.2f} %)",
                str(r.dsp),
                f"{r.tmr.get('registers', 0)} / {r.tmr.get('voted_bits', 0)}",
                str(r.tmr.get("kept_ff", 0)),
            ]
        )
        ctx.check(
            "synthesis",
            f"{r.target} {r.variant}",
            "pass",
            f"LUT {r.lut}, FF {r.ff}, BRAM {r.bram}, DSP {r.dsp}",
        )
    sec.add(
        Table(
            [
                "target",
                "variant",
                "shape",
                "LUT",
                "FF",
                "BRAM",
                "DSP",
                "voters / voted bits",
                "kept FF",
            ],
            rows,
            widths=[1.3, 1.1, 2.2, 1.5, 1.5, 1.3, 0.6, 1.3, 0.9],
        )
    )
    ctx.figure(
        sec,
        plots.synthesis(sj.raw, ctx.figures_dir / "synthesis.png"),
        "Device utilisation per target and variant.",
    )
    orow = []
    for target, e in sj.overhead.items():
        for v, ov in (e.get("variants") or {}).items():
            q = ov.get("ratio", {})
            orow.append(
                [
                    target,
                    f"{v} / base",
                    *[f(q.get(k), ".2f", "x") for k in ("lut", "ff", "bram", "dsp")],
                    f(ov.get("ff_per_voted_bit"), ".2f"),
                ]
            )
    if orow:
        sec.add(
            Table(
                ["target", "ratio", "LUT", "FF", "BRAM", "DSP", "extra FF / voted bit"],
                orow,
                caption="Hardening overhead (same target and shape).",
            )
        )
    _paper(sec, sj)
    ctx.sections["synthesis"] = {
        "results": [{k: v for k, v in asdict(r).items() if k != "tmr"} for r in sj.results],
        "overhead": sj.overhead or None,
    }
