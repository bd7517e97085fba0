"""The front end's frame-level effects and their outcome classes (REQ-FI-4), no RTL."""

from __future__ import annotations

import pytest

from siftqual.fault_injection.blocks.frontend_judge import (
    EFFECTS,
    FrontendRaw,
    StageDiff,
    classify,
    effect,
)
from siftqual.ground.outcomes import FAILURES, Outcome

COUNTERS = tuple(range(18))
SAME = StageDiff()


def raw(
    status: str = "done",
    mosaic: StageDiff = SAME,
    rgb: StageDiff = SAME,
    px: tuple[int, int, int] = (0, 0, 0),
    regs_eq: bool = True,
    state_eq: bool = True,
) -> FrontendRaw:
    frames_eq = mosaic.frames_eq and rgb.frames_eq
    return FrontendRaw(
        0, status, 100, frames_eq, regs_eq, state_eq, False, mosaic, rgb, *px, COUNTERS
    )


@pytest.mark.parametrize(
    ("r", "name", "stage", "outcome"),
    [
        (raw("crash:11"), "crash", "", Outcome.CRASH),
        (raw("exit:2"), "crash", "", Outcome.CRASH),
        (raw("hang"), "hang", "", Outcome.HANG),
        (raw(mosaic=StageDiff(lost=1), rgb=StageDiff(lost=1)), "frame_lost", "", Outcome.SDC),
        (raw(rgb=StageDiff(extra=1)), "frame_extra", "", Outcome.SDC),
        (raw(mosaic=StageDiff(silent=1), px=(4, 9, 9)), "pixels", "mosaic", Outcome.SDC),
        (raw(rgb=StageDiff(silent=1), px=(0, 3, 2)), "pixels", "rgb", Outcome.SDC),
        (raw(rgb=StageDiff(silent=1), px=(0, 0, 1)), "pixels", "grey", Outcome.SDC),
        (raw(rgb=StageDiff(silent=1, meta=1)), "metadata", "", Outcome.SDC),
        (
            raw(mosaic=StageDiff(flagged=1, meta=1), rgb=StageDiff(flagged=1, meta=1)),
            "flagged",
            "mosaic",
            Outcome.DETECTED_UNCORRECTABLE,
        ),
        # A silent frame anywhere outweighs a flagged one.
        (
            raw(mosaic=StageDiff(flagged=1), rgb=StageDiff(silent=1), px=(0, 2, 0)),
            "pixels",
            "rgb",
            Outcome.SDC,
        ),
        (raw(regs_eq=False, state_eq=False), "counters", "", Outcome.SDC),
        (raw(), "none", "", Outcome.MASKED),
        (raw(state_eq=False), "none", "", Outcome.LATENT),
    ],
)
def test_effect_and_outcome(r: FrontendRaw, name: str, stage: str, outcome: Outcome) -> None:
    """REQ-FI-8: each frame-level effect maps to the outcome class its rule names."""
    e = effect(r)
    assert (e.name, e.stage, classify(r)) == (name, stage, outcome)


def test_failures_are_the_visible_effects() -> None:
    """Only ``none`` is not a failure: every frame or counter difference, hang and
    crash counts for the AVF (REQ-FI-6)."""
    assert EFFECTS[-1] == "none"
    for name, r in [
        ("crash", raw("crash:6")),
        ("hang", raw("hang")),
        ("frame_lost", raw(mosaic=StageDiff(lost=1))),
        ("counters", raw(regs_eq=False)),
    ]:
        assert effect(r).name == name and classify(r) in FAILURES


def test_parse_harness_lines() -> None:
    """The harness's result line, done and hang (harness/fi_frontend_tb.cpp)."""
    line = "R 7 done 106388 0 0 0 0 1 0 1 0 1 1 0 1 0 1 0 0 0 " + " ".join(map(str, COUNTERS))
    r = FrontendRaw.parse(line)
    assert (r.fault_id, r.cycles, r.frames_eq, r.mosaic.lost, r.rgb.silent) == (
        7,
        106388,
        False,
        1,
        1,
    )
    assert r.registers == COUNTERS and effect(r).name == "frame_lost"
    h = FrontendRaw.parse("R 3 hang 170000")
    assert (h.status, h.registers, classify(h)) == ("hang", (), Outcome.HANG)
