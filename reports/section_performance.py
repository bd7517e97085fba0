"""Section 8, performance: matching quality on real images, model speed, receiver
robustness, and the throughput of each fault-injection campaign."""

from __future__ import annotations

from typing import Any

from siftqual.reports.context import NOT_RECORDED, NOT_RUN, Context, f
from siftqual.reports.document import Para, Section, Table
from siftqual.reports.inputs_evidence import Model


def _quality(sec: Section, m: Model, perf: dict[str, Any]) -> None:
    rows = [
        [
            p.name,
            p.size,
            str(p.matches),
            f(p.precision, ".3f"),
            str(p.opencv_matches),
            f(p.opencv_precision, ".3f"),
            f(p.seconds, ".2f"),
        ]
        for p in m.pairs
    ]
    sec.add(
        Table(
            [
                "pair",
                "size",
                "model matches",
                "precision",
                "OpenCV matches",
                "precision",
                "model s",
            ],
            rows,
            widths=[3, 1.2, 1, 1, 1, 1, 1],
        )
    )
    perf["pairs"] = len(m.pairs)
    n = sum(p.matches or 0 for p in m.pairs)
    k = sum(p.correct or 0 for p in m.pairs)
    perf["model_precision"] = k / n if n else None


def _speed(sec: Section, sp: dict[str, Any], perf: dict[str, Any]) -> None:
    rows = [
        [k, f(t.get("median_s"), ".3f"), f(t.get("min_s"), ".3f")]
        for k, t in {**sp.get("timings", {}), **sp.get("stages", {})}.items()
    ]
    tgt = sp.get("target") or {}
    fr = sp.get("frame", {})
    sec.add(
        Para(
            f"Frame {fr.get('width')}x{fr.get('height')} ({fr.get('photo')}), "
            f"{sp.get('repetitions')} repetitions, {sp.get('cpu_count')} CPUs."
        ),
        Table(["contender / stage", "median s", "min s"], rows),
        Table(
            ["target", "value", "status"],
            [
                [
                    str(tgt.get("name")),
                    f(tgt.get("value"), ".3f"),
                    "pass" if tgt.get("pass") else "fail",
                ]
            ],
            status=2,
        ),
    )
    perf["speed_ratio_model_over_opencv"] = sp.get("ratio_model_over_opencv")
    perf["speed_target_pass"] = tgt.get("pass")


def _throughput(ctx: Context, sec: Section) -> None:
    """Injections per hour of each campaign, from the campaign's own summary."""
    camps = ctx.inp.campaigns.with_results if ctx.inp.campaigns else []
    if not camps:
        sec.add(Para(f"Campaign throughput: {NOT_RUN} (no campaign results).", "notrun"))
        return
    rows = []
    for c in camps:
        t = c.throughput
        step = ctx.inp.step(f"SEU campaign ({c.name})")
        rows.append(
            [
                c.label,
                str(t.injections) if t else NOT_RECORDED,
                f(t.seconds, ".0f", " s") if t else NOT_RECORDED,
                f(t.per_hour, ".0f") if t else NOT_RECORDED,
                f(step.seconds, ".0f", " s") if step else "-",
            ]
        )
    sec.add(
        Table(
            ["campaign", "injections run", "injection time", "injections / hour", "qualify step"],
            rows,
            caption="Injections, time and rate as each campaign's own summary (campaigns/"
            "<database>.json of siftqual campaign) records them for its run; the qualify "
            "step's wall time (commands.json) adds the build and the golden run.",
            widths=[3, 1.2, 1.2, 1.2, 1.2],
        )
    )


def build(ctx: Context, sec: Section) -> None:
    """Fill section 8."""
    m = ctx.inp.model
    if m is None:
        ctx.missing(sec, "model")
        ctx.sections["performance"] = NOT_RUN
    else:
        ctx.present("model/summary.json")
        perf: dict[str, Any] = {}
        if m.pairs:
            _quality(sec.sub("Matching quality on real images"), m, perf)
        if m.speed:
            _speed(sec.sub("Model speed"), m.speed, perf)
        rb = m.robustness
        if rb:
            sec.sub("Receiver robustness").add(
                Para(
                    f"{rb.get('frames_in')} frames in, {rb.get('frames_out')} out; flags "
                    f"{rb.get('frame_flags')}; counters {rb.get('counters')}."
                )
            )
        ctx.sections["performance"] = perf
    _throughput(ctx, sec.sub("Campaign throughput"))
