"""Typed evidence files: synthesis, functional and code coverage, the model path."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from siftqual.reports.inputs_fields import (
    JSON,
    counts,
    integer,
    mapping,
    number,
    obj,
    objects,
    strings,
    text,
)

# ---- synthesis --------------------------------------------------------------------------


@dataclass(frozen=True)
class SynthResult:
    """One synthesis run (target x variant)."""

    target: str
    variant: str
    lut: int
    ff: int
    bram: int
    dsp: int
    percent: dict[str, float]
    parameters: JSON
    tmr: dict[str, int]
    lut_mapper: str = "abc9"  #: siftqual.synth.LUT_MAPPERS


@dataclass
class Synthesis:
    """synth/synth.json; ``overhead`` and ``paper`` are passed through to the tables."""

    results: list[SynthResult]
    overhead: JSON
    paper: JSON
    command: str | None
    raw: JSON  #: for the plot


def synthesis(value: Any, path: Path) -> Synthesis:
    """synth.json, validated."""
    d = mapping(value, str(path))
    rows = []
    for i, r in enumerate(objects(d, "results", str(path))):
        w = f"{path}: results[{i}]"
        pct = obj(r, "percent", w)
        rows.append(
            SynthResult(
                target=text(r, "target", w, "?") or "?",
                variant=text(r, "variant", w, "?") or "?",
                lut=integer(r, "lut", w),
                ff=integer(r, "ff", w),
                bram=integer(r, "bram", w),
                dsp=integer(r, "dsp", w),
                percent={k: number(pct, k, f"{w}: percent", 0.0) or 0.0 for k in pct},
                parameters=obj(r, "parameters", w),
                tmr=counts(r, "tmr", w),
                lut_mapper=text(r, "lut_mapper", w, "abc9") or "abc9",
            )
        )
    return Synthesis(
        rows,
        obj(d, "overhead", str(path)),
        obj(d, "paper", str(path)),
        text(d, "command", str(path)),
        d,
    )


# ---- functional coverage ----------------------------------------------------------------


@dataclass(frozen=True)
class Covergroup:
    """One covergroup of functional.json."""

    name: str
    requirements: list[str]
    coverage: float
    bins: int
    covered: int
    holes: list[str]


@dataclass
class Functional:
    """coverage/functional.json."""

    tool: str | None
    runs: str | None
    covergroups: list[Covergroup]
    total: JSON
    command: str | None
    raw: JSON  #: for the plot


def functional(value: Any, path: Path) -> Functional:
    """functional.json, validated."""
    d = mapping(value, str(path))
    groups = []
    for i, g in enumerate(objects(d, "covergroups", str(path))):
        w = f"{path}: covergroups[{i}]"
        bins = objects(g, "bins", w)
        groups.append(
            Covergroup(
                name=text(g, "name", w, "?") or "?",
                requirements=strings(g, "requirements", w),
                coverage=number(g, "coverage", w, 0.0) or 0.0,
                bins=len(bins),
                covered=sum(bool(b.get("covered")) for b in bins),
                holes=strings(g, "holes", w),
            )
        )
    return Functional(
        text(d, "tool", str(path)),
        text(d, "runs", str(path)),
        groups,
        obj(d, "total", str(path)),
        text(d, "command", str(path)),
        d,
    )


# ---- code coverage ----------------------------------------------------------------------


@dataclass(frozen=True)
class CodeHole:
    """An uncovered line, branch, toggle or cover point (a toggle hole is one signal)."""

    type: str
    file: str
    line: str
    what: str
    points: int


@dataclass
class CodeModule:
    """One module of the code coverage summary."""

    module: str
    counts: dict[str, dict[str, int]]  #: type -> {covered, total}
    holes: list[CodeHole]
    holes_more: int

    @property
    def uncovered(self) -> int:
        """Uncovered points (a toggle hole counts its transitions)."""
        return sum(h.points for h in self.holes) + self.holes_more


@dataclass
class CodeCoverage:
    """coverage/code/summary.json."""

    tool: str | None
    runs: str | None
    types: list[str]
    modules: list[CodeModule]
    total: dict[str, dict[str, int]]
    merged: str | None
    lcov: str | None
    command: str | None
    raw: JSON  #: for the plot


TYPES = ("line", "toggle", "branch", "user")


def _per_type(d: JSON, where: str) -> dict[str, dict[str, int]]:
    return {t: counts(d, t, where) for t in TYPES if isinstance(d.get(t), dict)}


def code(value: Any, path: Path) -> CodeCoverage:
    """code/summary.json, validated."""
    d = mapping(value, str(path))
    mods = []
    for i, m in enumerate(objects(d, "modules", str(path))):
        w = f"{path}: modules[{i}]"
        mods.append(
            CodeModule(
                module=text(m, "module", w, "?") or "?",
                counts=_per_type(m, w),
                holes=[
                    CodeHole(
                        text(h, "type", w, "") or "",
                        text(h, "file", w, "") or "",
                        text(h, "line", w, "") or "",
                        text(h, "what", w, "") or "",
                        integer(h, "points", w, 1),
                    )
                    for h in objects(m, "holes", w)
                ],
                holes_more=integer(m, "holes_more", w),
            )
        )
    return CodeCoverage(
        tool=text(d, "tool", str(path)),
        runs=text(d, "runs", str(path)),
        types=strings(d, "types", str(path)) or list(TYPES),
        modules=mods,
        total=_per_type(obj(d, "total", str(path)), f"{path}: total"),
        merged=text(d, "merged", str(path)),
        lcov=text(d, "lcov", str(path)),
        command=text(d, "command", str(path)),
        raw=d,
    )


# ---- the model path ---------------------------------------------------------------------


@dataclass(frozen=True)
class Pair:
    """Matching quality of the model and OpenCV on one image pair."""

    name: str
    size: str
    matches: int | None
    correct: int | None
    precision: float | None
    opencv_matches: int | None
    opencv_precision: float | None
    seconds: float | None


@dataclass
class Model:
    """model/summary.json; ``speed`` and ``robustness`` are passed through."""

    pairs: list[Pair]
    speed: JSON
    robustness: JSON
    command: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)


def _opt_int(d: JSON, key: str, where: str) -> int | None:
    return None if d.get(key) is None else integer(d, key, where)


def model(value: Any, path: Path) -> Model:
    """model/summary.json, validated."""
    d = mapping(value, str(path))
    pairs = []
    for i, p in enumerate(objects(d, "pairs", str(path))):
        w = f"{path}: pairs[{i}]"
        m, cv = obj(p, "model", w), obj(p, "opencv", w)
        pairs.append(
            Pair(
                name=f"{text(p, 'dataset', w)}:{text(p, 'name', w)}",
                size="x".join(strings(p, "size", w)),
                matches=_opt_int(m, "matches", f"{w}: model"),
                correct=_opt_int(m, "correct", f"{w}: model"),
                precision=number(m, "precision", f"{w}: model"),
                opencv_matches=_opt_int(cv, "matches", f"{w}: opencv"),
                opencv_precision=number(cv, "precision", f"{w}: opencv"),
                seconds=number(p, "model_seconds", w),
            )
        )
    return Model(
        pairs,
        obj(d, "speed", str(path)),
        obj(d, "robustness", str(path)),
        text(d, "command", str(path)),
    )
