"""The qualify job's plan: every step has its place in the order, waits name steps."""

from __future__ import annotations

from pathlib import Path

from siftqual import qualify


def test_every_step_is_ordered_and_waits_on_steps_of_the_plan(tmp_path: Path) -> None:
    steps = qualify.plan(tmp_path, ["a_test.py::test_x"])
    names = [c.name for c in steps]
    assert len(set(names)) == len(names)
    ranks = [qualify._longest_first(c) for c in steps]  # raises on an unordered step
    assert ranks == sorted(ranks)
    for c in steps:
        assert set(c.after) <= set(names), c.name
        assert c.log.parent == tmp_path / "logs"
    # Each worker-taking step runs with one worker: two steps share the two cores.
    for c in steps:
        if "regress" in c.argv or "campaign" in c.argv:
            assert c.argv[c.argv.index("-j") + 1] == "1", c.name
    assert steps[0].name == "synthesis (ng-ultra:hardened)"
    table = next(c for c in steps if c.name == "synthesis (quick)")
    assert set(table.after) == {n for n in names if n.startswith("synthesis (") and n != table.name}
