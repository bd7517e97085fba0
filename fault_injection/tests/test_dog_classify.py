"""The pyramid's layer- and keypoint-level effects and their outcome classes, no RTL.

The layer level from synthetic harness reports; the keypoint level from the
model's pyramid of a real photograph (the campaign's first frame) with DoG
values changed where the effect is known (REQ-FI-9, REQ-KP-1..3).
"""

from __future__ import annotations

import numpy as np
import pytest

from siftqual.fault_injection.blocks.dog import greys
from siftqual.fault_injection.blocks.dog_judge import (
    EFFECTS,
    KP_EFFECTS,
    GoldenLayers,
    classify,
    effect,
    keypoint_effect,
    layer_bit,
    layer_names,
)
from siftqual.fault_injection.blocks.dog_results import DogRaw, LayerDiff
from siftqual.fault_injection.plugin import plugin
from siftqual.ground.outcomes import FAILURES, Outcome
from siftqual.model.pyramid import build_pyramid


def raw(*diffs: LayerDiff, marks: int = 0, missing: int = 0, state_eq: bool = True) -> DogRaw:
    return DogRaw(0, "done", 100, not diffs and not marks, state_eq, False, marks, missing, diffs)


#: Frame 1's G[0][2] and D[0][1] (stream 2) with 30 wrong values each.
VALUES = LayerDiff(1, 2, gauss=30, dog=30)
CUT = LayerDiff(1, 2, cut=1, gauss=900, dog=900)


@pytest.mark.parametrize(
    ("r", "name", "outcome"),
    [
        (DogRaw(0, "crash:11", 0), "crash", Outcome.CRASH),
        (DogRaw(0, "exit:2", 0), "crash", Outcome.CRASH),
        (DogRaw(0, "hang", 90_000), "hang", Outcome.HANG),
        # err_sof_o marked frame 1 abandoned and only frame 1 differs: known bad.
        (
            raw(CUT, LayerDiff(1, 8, order=40), marks=0b10),
            "flagged",
            Outcome.DETECTED_UNCORRECTABLE,
        ),
        # A pulse with nothing behind it drops a good frame: known bad all the same.
        (raw(marks=0b100), "flagged", Outcome.DETECTED_UNCORRECTABLE),
        # A pulse marks frame 1, but frame 2 is wrong too, unflagged.
        (raw(CUT, LayerDiff(2, 2, gauss=3), marks=0b10), "layers", Outcome.SDC),
        (raw(CUT, LayerDiff(2, 2, cut=1, gauss=3), marks=0b10), "stream", Outcome.SDC),
        (raw(CUT), "stream", Outcome.SDC),
        (raw(LayerDiff(0, 7, lost=1, gauss=4800, dog=4800)), "stream", Outcome.SDC),
        (raw(LayerDiff(0, 7, extra=1)), "stream", Outcome.SDC),
        (raw(LayerDiff(2, 0, order=3)), "stream", Outcome.SDC),
        (raw(missing=1), "stream", Outcome.SDC),
        (raw(VALUES), "layers", Outcome.SDC),
        (raw(), "none", Outcome.MASKED),
        (raw(state_eq=False), "none", Outcome.LATENT),
    ],
)
def test_effect_and_outcome(r: DogRaw, name: str, outcome: Outcome) -> None:
    """REQ-FI-9: each layer-level effect maps to the outcome class its rule names."""
    assert (effect(r).name, classify(r)) == (name, outcome)


def test_failures_are_the_visible_effects() -> None:
    """Only ``none`` is not a failure: every layer difference, pulse, hang and crash
    counts for the AVF (REQ-FI-6, REQ-FI-9)."""
    assert EFFECTS[-1] == "none"
    for r in (raw(VALUES), raw(CUT), raw(marks=1), DogRaw(0, "hang", 0)):
        assert classify(r) in FAILURES
    assert classify(raw()) not in FAILURES and classify(raw(state_eq=False)) not in FAILURES


def test_which_layers_octaves_frames() -> None:
    """The effect names the first differing layer in cascade order, every differing layer,
    octave and frame, and counts values and layer frames (REQ-FI-9)."""
    e = effect(raw(LayerDiff(2, 6 + 4, dog=2), LayerDiff(0, 3, gauss=5, dog=7), LayerDiff(0, 1)))
    assert e.first_layer == "G[0][3]"  # LayerDiff(0, 1) differs in nothing
    assert layer_names(e.layers) == ["G[0][3]", "D[0][2]", "D[1][3]"]
    assert (e.octaves, e.frames, e.layer_frames, e.values) == (0b11, 0b101, 3, 14)
    assert layer_bit("G", 3, 5) == 23 and layer_bit("D", 0, 0) == 24 and layer_bit("D", 3, 4) == 43
    # A structural difference of a layer counts its G and its D layer.
    s = effect(raw(LayerDiff(1, 13, cut=1)))
    assert layer_names(s.layers) == ["G[2][1]", "D[2][0]"] and s.name == "stream"


def test_parse_harness_lines() -> None:
    """The harness's result lines: done with differences, decided early, hang
    (harness/fi_dog_tb.cpp)."""
    r = DogRaw.parse("R 7 done 51386 0 1 1 2 0 0 1.2.0.0.1.0.40.40,1.8.0.0.0.5.0.0")
    assert (r.fault_id, r.cycles, r.out_eq, r.state_eq, r.early, r.marks) == (
        7,
        51386,
        False,
        True,
        True,
        2,
    )
    assert r.diffs == (LayerDiff(1, 2, cut=1, gauss=40, dog=40), LayerDiff(1, 8, order=5))
    assert effect(r).name == "flagged"
    m = DogRaw.parse("R 3 done 4096 1 1 1 0 0 0 -")
    assert m.out_eq and not m.diffs and classify(m) == Outcome.MASKED
    h = DogRaw.parse("R 4 hang 90000")
    assert (h.status, h.diffs, classify(h)) == ("hang", (), Outcome.HANG)


# ---- Keypoint level -----------------------------------------------------------------


@pytest.fixture(scope="module")
def golden() -> GoldenLayers:
    return GoldenLayers([build_pyramid(greys(plugin("dog").workload({"frames": 1}))[0])], 160, 96)


def _changed(golden: GoldenLayers, i: int, change: dict[tuple[int, int], int]) -> DogRaw:
    """Frame 0 with D[0][i] changed at (row, col) -> value, reported as the harness would."""
    d = golden.pyramids[0][0].dog[i].copy()
    for (r, c), v in change.items():
        d[r, c] = v
    n = int(np.count_nonzero(d != golden.pyramids[0][0].dog[i]))
    diff = LayerDiff(0, i + 1, dog=n)
    return DogRaw(0, "done", 100, False, True, False, 0, 0, (diff,), {(0, 0, i + 1): d.ravel()})


def test_keypoint_level(golden: GoldenLayers) -> None:
    """The detector on the faulty DoG layers names what the upset did to the keypoints:
    one destroyed is lost, a spike is an extra one, a neighbour raised past it moves it,
    a changed extremum keeps its place with other attributes, a change outside every
    window changes nothing (REQ-FI-9, REQ-KP-1..3)."""
    kp = golden.keypoints(0, 0)
    assert len(kp) == 60
    # A maximum of layer 1 at (12, 44), value 8 (the contrast threshold).
    key = (0, 1, 12, 44, 0)
    assert kp[key][2] == 8
    d1 = golden.pyramids[0][0].dog[1]
    cases = [
        # Below the contrast threshold: no keypoint there (REQ-KP-2), none elsewhere.
        (1, {(12, 44): 0}, "lost", (1, 0, 0)),
        # Its right neighbour now the maximum: the keypoint moves one column.
        (1, {(12, 45): 9}, "lost_extra", (1, 1, 0)),
        # Larger by one: still the maximum, its value (and rank) differs.
        (1, {(12, 44): 9}, "changed", (0, 0, 1)),
        # A lone spike inside layer 2's window: a new blob.
        (2, {(40, 80): 2000}, "extra", (0, 1, 0)),
        # Row 0 is inside no layer's margin (REQ-KP-1).
        (1, {(0, 0): int(d1[0, 0]) + 5}, "same", (0, 0, 0)),
    ]
    for i, change, name, (lost, extra, changed) in cases:
        k = keypoint_effect(_changed(golden, i, change), golden)
        assert (k.name, k.lost, k.extra, k.changed) == (name, lost, extra, changed), change
        assert (k.golden, k.judged, k.unusable) == (60, 1, 0)


def test_keypoints_of_a_broken_frame_are_unusable(golden: GoldenLayers) -> None:
    """A DoG frame cut short or out of order cannot be detected on; a crash or hang is
    not judged; G-only differences leave detection alone (REQ-FI-9)."""
    cut = DogRaw(0, "done", 100, diffs=(LayerDiff(0, 3, cut=1, dog=500),))
    assert keypoint_effect(cut, golden).name == "unusable"
    assert keypoint_effect(cut, golden).unusable == 1
    assert keypoint_effect(DogRaw(0, "hang", 0), golden).name == "unknown"
    g_only = DogRaw(0, "done", 100, diffs=(LayerDiff(0, 0, gauss=9), LayerDiff(0, 3, gauss=1)))
    k = keypoint_effect(g_only, golden)
    assert (k.name, k.judged) == ("same", 0)
    assert KP_EFFECTS[0] == "unknown" and KP_EFFECTS[-1] == "same"


def test_summary_counts() -> None:
    """The summary's ``dog`` key counts layer effects, keypoint effects of the corrupting
    runs, first layers and octaves (REQ-FI-6, REQ-FI-9)."""
    base = {
        "first_layer": "",
        "layers": 0,
        "octaves": 0,
        "frames": 0,
        "layer_frames": 0,
        "n_values": 0,
        "marks": 0,
        "kp_golden": 0,
        "kp_lost": 0,
        "kp_extra": 0,
        "kp_changed": 0,
        "kp_unusable": 0,
        "kp_judged": 0,
        "site": "x",
        "site_class": "memory",
    }
    rows = [
        {**base, "effect": "none", "kp_effect": "same", "outcome": "masked", "structure": "a"},
        {
            **base,
            "effect": "layers",
            "kp_effect": "lost",
            "outcome": "sdc",
            "structure": "a",
            "first_layer": "G[0][1]",
            "octaves": 0b11,
            "n_values": 40,
            "kp_golden": 58,
            "kp_lost": 1,
            "kp_judged": 2,
        },
        {
            **base,
            "effect": "layers",
            "kp_effect": "same",
            "outcome": "sdc",
            "structure": "b",
            "first_layer": "G[0][1]",
            "octaves": 0b1,
            "n_values": 4,
        },
    ]
    s = plugin("dog").summarise_effects(rows)
    assert s["effects"]["layers"] == 2 and s["effects"]["none"] == 1
    assert sum(s["keypoints"].values()) == 2 and s["keypoints"]["lost"] == 1
    assert s["first_layer"] == {"G[0][1]": 2} and s["octaves"] == {"0": 2, "1": 1, "2": 0, "3": 0}
    assert s["values"] == {"median": 40, "max": 40}
    assert s["keypoint_totals"]["golden"] == 58 and s["keypoint_totals"]["lost"] == 1
    assert s["outcome_of"] == {"layers": ["sdc"], "none": ["masked"]}
    assert s["by_structure"] == {"a": {"none": 1, "layers": 1}, "b": {"layers": 1}}
