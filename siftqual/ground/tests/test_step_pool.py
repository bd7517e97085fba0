"""The step pool: at most ``slots`` at once, ``after`` respected, failures recorded."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from siftqual.ground.errors import SiftqualError
from siftqual.ground.step_pool import Command, StepLog, run_steps


def _sleep(name: str, tmp: Path, seconds: float, code: int = 0, **kw: object) -> Command:
    argv = [sys.executable, "-c", f"import time, sys; time.sleep({seconds}); sys.exit({code})"]
    return Command(name, argv, tmp / f"{name}.log", **kw)  # type: ignore[arg-type]


def _overlap(a: object, b: object) -> bool:
    return a.start < b.start + b.seconds and b.start < a.start + a.seconds  # type: ignore[attr-defined]


def test_two_slots_run_two_at_once_and_after_waits(tmp_path: Path) -> None:
    cmds = [
        _sleep("a", tmp_path, 0.8),
        _sleep("b", tmp_path, 0.8),
        _sleep("c", tmp_path, 0.1, after=("a", "b")),
    ]
    steps = {s.step: s for s in run_steps(cmds, 2, StepLog())}
    assert _overlap(steps["a"], steps["b"])
    assert steps["c"].start >= max(steps["a"].start + 0.7, steps["b"].start + 0.7)
    assert all(s.status == 0 for s in steps.values())


def test_one_slot_runs_them_one_after_another(tmp_path: Path) -> None:
    steps = run_steps([_sleep("a", tmp_path, 0.3), _sleep("b", tmp_path, 0.3)], 1, StepLog())
    assert not _overlap(*steps)


def test_a_failing_step_does_not_stop_the_others(tmp_path: Path) -> None:
    cmds = [_sleep("bad", tmp_path, 0.0, code=3), _sleep("next", tmp_path, 0.0, after=("bad",))]
    steps = run_steps(cmds, 2, StepLog())
    assert [(s.step, s.status) for s in steps] == [("bad", 3), ("next", 0)]
    assert (tmp_path / "bad.log").is_file()


@pytest.mark.parametrize("after", [("nope",), ("a",)])
def test_unknown_or_circular_waits_are_errors(tmp_path: Path, after: tuple[str, ...]) -> None:
    cmds = [_sleep("a", tmp_path, 0.0, after=after)]
    with pytest.raises(SiftqualError, match="steps:"):
        run_steps(cmds, 2, StepLog())
