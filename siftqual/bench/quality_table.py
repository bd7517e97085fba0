"""The quality table: pairs summed per set, the targets, the printed report.

Per set (tuning, held-out, stereo, each apart): the sums of correct and
judged matches of both methods (precision = sum correct / sum judged, with
its Wilson interval), per sensor size and over the set; the ratio of the
model's correct matches to OpenCV's; the lowest ratio of a pair; and the
targets, printed PASS or FAIL and never asserted:

* aggregate correct matches of the model at least 0.8 x OpenCV's;
* aggregate precision of the model at least OpenCV's;
* no pair below 0.5 x OpenCV's correct matches;
* at 2048x1088, every row-eighth of frame 1 with at least feature_limit/8
  detections keeps at least feature_limit/16 stored keypoints.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from siftqual.model.config import PipelineConfig

from . import spread
from .quality import CV_GREY, METHODS, TOL_PX, PairResult, Score, aggregate, model_reset_values

#: Targets: model correct matches over OpenCV's, in aggregate and per pair.
TARGET_CORRECT_RATIO = 0.8
TARGET_PAIR_RATIO = 0.5

#: Table titles of the sets.
SET_TITLES: dict[str, str] = {
    "tuning": "tuning set (photographs and transforms the model was tuned on)",
    "held_out": "held-out set (photographs and transforms the tuning never used)",
    "stereo": "stereo pair (disparity ground truth)",
}


@dataclass(frozen=True)
class Target:
    """One PASS/FAIL target (printed, never asserted)."""

    name: str
    value: float | None
    target: float | None
    none_passes: bool = False  #: a missing value passes: nothing to hold to the target

    @property
    def passed(self) -> bool:
        """value >= target; a missing target passes, a missing value per ``none_passes``."""
        if self.value is None:
            return self.none_passes
        return self.target is None or self.value >= self.target

    def to_dict(self) -> dict[str, object]:
        """JSON form."""
        return {"name": self.name, "value": self.value, "target": self.target, "pass": self.passed}


def ratio(model: Score, opencv: Score) -> float | None:
    """Model correct over OpenCV correct; None when OpenCV has none."""
    return model.correct / opencv.correct if opencv.correct else None


def _size_key(size: tuple[int, int]) -> str:
    return f"{size[0]}x{size[1]}"


@dataclass
class SetSummary:
    """One set's pairs, sums and targets."""

    name: str
    pairs: list[PairResult]
    totals: dict[str, dict[str, Score]]  #: "all" or "WxH" -> method -> summed score
    targets: list[Target]

    @property
    def lowest(self) -> PairResult | None:
        """The pair of the lowest model/OpenCV ratio (pairs where OpenCV has matches)."""
        rated = [p for p in self.pairs if p.ratio is not None]
        return min(rated, key=lambda p: p.ratio or 0.0) if rated else None

    @property
    def spreads(self) -> list[PairResult]:
        """Pairs whose spread was measured."""
        return [p for p in self.pairs if p.spread is not None]

    def to_dict(self) -> dict[str, object]:
        """JSON form."""
        low = self.lowest
        return {
            "title": SET_TITLES.get(self.name, self.name),
            "pairs": len(self.pairs),
            "aggregate": {
                k: {**{m: s.to_dict() for m, s in t.items()}, "ratio_correct": _ratio(t)}
                for k, t in self.totals.items()
            },
            "lowest_pair": None if low is None else {"name": low.name, "ratio": low.ratio},
            "targets": [t.to_dict() for t in self.targets],
        }


def _ratio(t: dict[str, Score]) -> float | None:
    return ratio(t["model"], t["opencv"])


def set_targets(name: str, pairs: Sequence[PairResult], total: dict[str, Score]) -> list[Target]:
    """The targets of one set, on its sums and its pairs."""
    limit = PipelineConfig().feature_limit
    rated = [p.ratio for p in pairs if p.ratio is not None]
    out = [
        Target(
            f"{name}: correct matches, model / OpenCV (aggregate) >= {TARGET_CORRECT_RATIO:g}",
            _ratio(total),
            TARGET_CORRECT_RATIO,
        ),
        Target(
            f"{name}: precision, model >= OpenCV (aggregate)",
            total["model"].precision,
            total["opencv"].precision,
        ),
        Target(
            f"{name}: no pair below {TARGET_PAIR_RATIO:g} x OpenCV's correct matches (lowest)",
            min(rated) if rated else None,
            TARGET_PAIR_RATIO,
        ),
    ]
    spreads = [p.spread for p in pairs if p.spread is not None]
    if spreads:
        worst = [s.worst_stored for s in spreads if s.worst_stored is not None]
        size = _size_key((spreads[0].width, spreads[0].height))
        out.append(
            Target(
                f"{name} {size}: every row-eighth with >= {spread.row_min_detections(limit):g}"
                f" detections keeps >= {spread.row_min_stored(limit):g} stored (fewest)",
                min(worst) if worst else None,
                spread.row_min_stored(limit),
                none_passes=True,
            )
        )
    return out


def summarise_set(name: str, pairs: Sequence[PairResult]) -> SetSummary:
    """Sums per size and over the set, and the set's targets."""
    pairs = list(pairs)
    sizes = list(dict.fromkeys(_size_key(p.size) for p in pairs))
    totals: dict[str, dict[str, Score]] = {}
    for key in sizes:
        sel = [p for p in pairs if _size_key(p.size) == key]
        totals[key] = {m: aggregate([p.scores[m] for p in sel]) for m in METHODS}
    totals["all"] = {m: aggregate([p.scores[m] for p in pairs]) for m in METHODS}
    return SetSummary(name, pairs, totals, set_targets(name, pairs, totals["all"]))


@dataclass
class QualitySummary:
    """Every set of the run."""

    sets: dict[str, SetSummary]

    @property
    def pairs(self) -> list[PairResult]:
        """Every pair, set by set."""
        return [p for s in self.sets.values() for p in s.pairs]

    @property
    def targets(self) -> list[Target]:
        """Every set's targets."""
        return [t for s in self.sets.values() for t in s.targets]

    def to_dict(self) -> dict[str, object]:
        """JSON form."""
        return {
            "tolerance_px": TOL_PX,
            "methods": METHODS,
            "model_reset_values": model_reset_values(),
            "opencv_grey": CV_GREY,
            "pairs": [p.to_dict() for p in self.pairs],
            "sets": {k: s.to_dict() for k, s in self.sets.items()},
            "spread": [
                {"set": p.set, "name": p.name, **p.spread.to_dict()}
                for p in self.pairs
                if p.spread is not None
            ],
            "targets": [t.to_dict() for t in self.targets],
        }


def summarise(pairs: Sequence[PairResult]) -> QualitySummary:
    """Pairs grouped by their set, in order of first appearance."""
    names = list(dict.fromkeys(p.set for p in pairs))
    return QualitySummary({n: summarise_set(n, [p for p in pairs if p.set == n]) for n in names})


# --------------------------------------------------------------------------- report

NAME_W = 58


def _pairs(n: int) -> str:
    return f"{n} pair" if n == 1 else f"{n} pairs"


def _fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.3f}"


def _score_cells(s: Score) -> str:
    judged = f"{s.correct}/{s.matches}" + (f" (+{s.excluded})" if s.excluded else "")
    if s.precision is None:
        prec = "-"
    else:
        lo, hi = s.interval
        prec = f"{s.precision:.3f} [{lo:.3f}, {hi:.3f}]"
    return f"{judged:>15} {prec:<20}"


def _line(label: str, size: str, kp_model: str, kp_cv: str, t: dict[str, Score]) -> str:
    r = _ratio(t)
    return (
        f"{label:<{NAME_W}} {size:>9} | {kp_model:>9} {_score_cells(t['model'])} "
        f"| {kp_cv:>5} {_score_cells(t['opencv'])} | {_fmt(r):>6}"
    )


def header_lines() -> list[str]:
    """What the methods are and what the columns mean."""
    reset = ", ".join(f"{k} {v}" for k, v in model_reset_values().items())
    return [
        f"Matching quality: a match is correct within {TOL_PX:g} px of the ground truth;"
        " precision = correct / judged [Wilson 95 %]; (+N) matches without ground truth",
        f"  {METHODS['model']}: PipelineConfig() at the pair's size: {reset}",
        f"  {METHODS['opencv']}: brute-force L1 nearest neighbour, on {CV_GREY}",
    ]


def format_set(s: SetSummary) -> str:
    """One set: a line per pair, the sums per size and over the set, the lowest pair."""
    head1 = (
        f"{'pair':<{NAME_W}} {'size':>9} | {METHODS['model']:<46} "
        f"| {METHODS['opencv']:<42} | {'model/':>6}"
    )
    head2 = (
        f"{'':<{NAME_W}} {'':>9} | {'det/stor':>9} {'correct/judged':>15} {'precision':<20} "
        f"| {'kp':>5} {'correct/judged':>15} {'precision':<20} | {'OpenCV':>6}"
    )
    rule = "-" * len(head2)
    lines = [f"Quality: {SET_TITLES.get(s.name, s.name)}, {_pairs(len(s.pairs))}", rule]
    lines += [head1, head2, rule]
    for p in s.pairs:
        kp = p.keypoints
        lines.append(
            _line(
                p.name,
                _size_key(p.size),
                f"{kp['model_detected']}/{kp['model_stored']}",
                str(kp["opencv"]),
                p.scores,
            )
        )
    lines.append(rule)
    sums = s.totals.items() if len(s.totals) > 2 else [("all", s.totals["all"])]
    for key, t in sums:
        n = len(s.pairs) if key == "all" else sum(_size_key(p.size) == key for p in s.pairs)
        label = f"ALL {s.name} ({_pairs(n)})" if key == "all" else f"sum {key} ({_pairs(n)})"
        lines.append(_line(label, "", "", "", t))
    low = s.lowest
    if low is not None:
        lines.append(
            f"lowest pair: {low.name} {_size_key(low.size)}, model/OpenCV {_fmt(low.ratio)}"
        )
    lines.append(rule)
    return "\n".join(lines)


def format_spreads(s: SetSummary) -> str:
    """The spatial spread of every pair of the set that has one."""
    pairs = s.spreads
    if not pairs:
        return ""
    first = pairs[0].spread
    assert first is not None
    limit = first.feature_limit
    lines = [
        f"Spatial spread, {s.name}, frame 1 at {first.width}x{first.height}: counts per eighth"
        " of the rows (Y*8//H) and of the columns (X*8//W); target: every row-eighth with"
        f" >= {spread.row_min_detections(limit):g} detections (feature_limit/8) keeps"
        f" >= {spread.row_min_stored(limit):g} stored (feature_limit/16)"
    ]
    for p in pairs:
        assert p.spread is not None
        lines += spread.format_spread(p.name, p.spread)
    return "\n".join(lines)


def format_targets(targets: Sequence[Target]) -> str:
    """PASS/FAIL lines."""
    lines = ["Quality targets (printed, not asserted)"]
    for t in targets:
        verdict = "PASS" if t.passed else "FAIL"
        lines.append(f"  {verdict}  {t.name:<94} {_fmt(t.value)} vs {_fmt(t.target)}")
    return "\n".join(lines)


def format_table(summary: QualitySummary) -> str:
    """The whole quality report: header, then per set its table, spread and targets."""
    blocks = ["\n".join(header_lines())]
    for s in summary.sets.values():
        blocks.append(format_set(s))
        sp = format_spreads(s)
        if sp:
            blocks.append(sp)
        blocks.append(format_targets(s.targets))
    return "\n\n".join(blocks)
