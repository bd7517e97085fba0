"""The classification core every block's judgement shares (REQ-FI-4, REQ-FI-6).

A block's plugin (fault_injection/blocks/) names what one injection did to
its outputs, its *effect*, and maps the effect to an outcome class of
siftqual/ground/outcomes.py.  What is the same for every block is here:

* the hang bound: a run that has not ended after ``hang_factor`` x the golden
  run's cycles + :data:`HANG_SLACK` is hung (the harness stops it there);
* the two ways a run can end without a result, first of every block's rules:
  ``crash`` (the child process died on a signal or exited; for the matching
  core also a bound FSM checker's fatal assertion) and ``hang``;
* ``none`` (every output as the golden run's) is ``masked`` when the final
  state equals the golden state and ``latent`` otherwise;
* the counts of a campaign's effects for its summary: per effect, per
  structure, and the outcome classes each effect was judged to.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from siftqual.ground.outcomes import Outcome

#: Slack over the golden run's cycles before a run counts as hung.
HANG_SLACK = 10_000
#: Default hang bound factor: a run that takes 1.5 x the golden cycles is hung.
HANG_FACTOR = 1.5
#: The outcome of a run that ended without a result, by its effect name.
ENDINGS: dict[str, Outcome] = {"crash": Outcome.CRASH, "hang": Outcome.HANG}


def hang_bound(golden_cycles: int, factor: float = HANG_FACTOR) -> int:
    """Cycles after which an injection run counts as hung."""
    return int(golden_cycles * factor) + HANG_SLACK


def ending(status: str) -> str | None:
    """``crash`` or ``hang`` for a run that ended without a result, else None.

    ``status`` is the harness's: done, hang, crash:SIGNAL or exit:CODE.
    """
    if status.startswith(("crash", "exit")):
        return "crash"
    if status == "hang":
        return "hang"
    return None


def outcome_of(effect: str, outcomes: Mapping[str, Outcome], state_eq: bool) -> Outcome:
    """The outcome class of an effect: ``none`` by the final state, others by ``outcomes``."""
    if effect == "none":
        return Outcome.MASKED if state_eq else Outcome.LATENT
    return {**ENDINGS, **outcomes}[effect]


def tally(effects: Sequence[Mapping[str, Any]], names: Iterable[str], key: str = "effect") -> dict:
    """``effects`` (name -> injections, every name), ``by_structure`` (structure ->
    name -> injections) and ``outcome_of`` (name -> the outcome classes it was
    judged to) of stored effect rows (Store.effects: each has ``structure`` and
    ``outcome`` beside its own columns)."""
    count = Counter(e[key] for e in effects)
    by_structure: dict[str, dict[str, int]] = {}
    outcomes: dict[str, set[str]] = {}
    for e in effects:
        d = by_structure.setdefault(e["structure"], {})
        d[e[key]] = d.get(e[key], 0) + 1
        outcomes.setdefault(e[key], set()).add(e["outcome"])
    return {
        "effects": {name: count.get(name, 0) for name in names},
        "by_structure": dict(sorted(by_structure.items())),
        "outcome_of": {k: sorted(v) for k, v in sorted(outcomes.items())},
    }


def median_max(values: Iterable[int]) -> dict[str, int] | None:
    """The median (upper, for an even count) and the largest of ``values``; None if empty."""
    v = sorted(values)
    return {"median": v[len(v) // 2], "max": v[-1]} if v else None


def spread_line(what: str, spread: Mapping[str, int] | None) -> list[str]:
    """``differing <what>: median M, max X`` of a :func:`median_max`, or nothing."""
    return [f"differing {what}: median {spread['median']}, max {spread['max']}"] if spread else []


def effect_lines(title: str, summary: Mapping[str, Any]) -> list[str]:
    """The printed table of a summary's ``effects`` with their outcome classes."""
    outcomes = summary.get("outcome_of", {})
    lines = [f"{title:24} {'count':>7}  outcome"]
    for name, k in summary["effects"].items():
        if k:
            lines.append(f"{name:24} {k:7d}  {'/'.join(outcomes.get(name, ()))}")
    return lines
