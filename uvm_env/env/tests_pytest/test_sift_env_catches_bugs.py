"""The keypoint core's environment reports bugs as failures naming them, so its check
cannot pass silently: a flipped descriptor bit, a moved keypoint, a dropped keypoint,
a slip of the model itself, each by frame and keypoint (column, row, octave, layer,
orientation) and, for a descriptor, the first differing value and both values.

In simulation, faults are injected through ConfigDB (``fault``, ``fault_frame``)
in the monitor's inject hook (what the DUT delivered) and in the predictor (what
the model expects); the fault-free runs pass in test_sift_env.py.  Without a
simulator, the scoreboard's comparison (:func:`compare_epoch`) is fed the model's
own beats with one discrepancy each, including those the RTL cannot be made to
show (an EOF after a reset, a cut frame's EOF without KP_OVERFLOW), and the
coverage's labels are checked against hand-made positions.  REQ-KP-1..7,
REQ-DESC-4, REQ-REC-1, REQ-KPS-1/3.
"""

from __future__ import annotations

import functools

import pytest

from siftqual.dut.sift.dv import sift_dv
from siftqual.dut.sift.dv.sift_fcov import margins, octant, row_bin
from siftqual.model.constants import MARGIN
from siftqual.uvm_env.agents.sift_items import EARLY, RESET, ExpectedFrame, ExpectedFrameItem
from siftqual.uvm_env.agents.sift_items import KpBeatItem as Item
from siftqual.uvm_env.agents.sift_monitors import FAULT_VALUE, X_BIT
from siftqual.uvm_env.env.dog_stimulus import photo
from siftqual.uvm_env.env.runner import Result, run
from siftqual.uvm_env.env.sift_predictor import expected_frame
from siftqual.uvm_env.env.sift_scoreboard import compare_epoch
from siftqual.uvm_env.env.sift_tests import SMALL as PARAMS

W, H = PARAMS["W"], PARAMS["H"]
ENGINES = tuple(PARAMS[f"NE{k}"] for k in range(4))
#: The keypoint every fault hits: the first of frame 1 (photographs in turn: coffee).
WHERE = "frame 1 ('coffee'): keypoint 0 (column X "


def _run(fault: str) -> Result:
    env = {"SIFTQUAL_UVM_FAULT": fault, "SIFTQUAL_UVM_FAULT_FRAME": "1"}
    return run("sift", ["SiftQuickTest"], PARAMS, seed=3, env=env, tag=f"fault-{fault}")


@pytest.mark.sim
@pytest.mark.parametrize(
    ("fault", "expected"),
    [
        # All four build sift_core_tb (about three minutes): the nightly set's.  make
        # test checks the scoreboard's messages on constructed beats below.
        pytest.param(
            "flip_desc",
            [WHERE, f"first differing descriptor value q[{FAULT_VALUE}]: RTL"],
            marks=pytest.mark.slow,
        ),
        pytest.param("move_kp", [WHERE, "x RTL"], marks=pytest.mark.slow),
        pytest.param("drop_kp", [WHERE, "missing"], marks=pytest.mark.slow),
        pytest.param(
            "corrupt_model",
            [WHERE, f"first differing descriptor value q[{FAULT_VALUE}]: RTL"],
            marks=pytest.mark.slow,
        ),
    ],
)
def test_fault_is_reported(fault: str, expected: list[str]) -> None:
    """REQ-DESC-4, REQ-REC-1, REQ-KP-6: each injected discrepancy fails the test with its
    first mismatch, naming the keypoint (its layer and orientation too)."""
    res = _run(fault)
    res.assert_reported("SiftQuickTest", fault, "SiftScoreboard: first mismatch: ", expected)
    msg = res.failures["SiftQuickTest"]
    assert "octave 0, layer " in msg and "orientation " in msg, msg[:800]


# ---- the comparison alone, on the model's own beats -------------------------------


@functools.cache
def _frame(name: str, count: int) -> ExpectedFrame:
    return expected_frame(photo(name, W, H), count, 0x11, 8, ENGINES)


def _beats(frame: ExpectedFrame, start: int = 0) -> list[Item]:
    return [Item("b", b.kind, b.data, b.score, 0, 0, start + i) for i, b in enumerate(frame.beats)]


def _renumber(items: list[Item]) -> list[Item]:
    return [Item("b", b.kind, b.data, b.score, 0, 0, i) for i, b in enumerate(items)]


def _compare(fate: str, items: list[Item]) -> str | None:
    f = _frame("astronaut", 0)
    exp = ExpectedFrame(f.beats, f.facts, fate, "astronaut", f.dropped)
    return compare_epoch([ExpectedFrameItem("e", exp, 0, 0)], items)[0]


def test_predictor_is_the_block_tests_model() -> None:
    """REQ-KPS-1/4: the predictor's beats are the DV library's model_beats (frame count,
    block id one more, EOF flags with KP_OVERFLOW when the credit rule drops)."""
    grey = photo("coffee", W, H)
    want, dropped = sift_dv.model_beats(grey, 3, 4, 0x11, 8, ENGINES)
    got = expected_frame(grey, 3, 0x11, 8, ENGINES)
    assert [(b.kind, b.data, b.score) for b in got.beats] == [
        (b.kind, b.data, b.score) for b in want
    ]
    assert got.dropped == dropped and len(got.facts) == len(got.records) > 0


@pytest.mark.parametrize(
    ("case", "expected"),
    [
        ("equal", None),
        ("desc", f"first differing descriptor value q[{FAULT_VALUE}]: RTL"),
        ("moved", "x RTL"),
        ("dropped", "keypoint 3 (column X"),
        ("extra", "an extra keypoint before keypoint 3"),
        ("no_eof", "EOF never came"),
        ("beyond", "1 beat(s) beyond the model's 1 frame(s)"),
        ("score", "score RTL"),
    ],
)
def test_discrepancy_is_reported(case: str, expected: str | None) -> None:
    """REQ-KPS-1, REQ-REC-1: each kind of discrepancy of a complete frame is the first
    mismatch reported, naming the keypoint; the model's own beats pass."""
    items = _beats(_frame("astronaut", 0))
    b = items[4]  # keypoint 3
    if case == "desc":
        items[4] = Item("b", b.kind, b.data ^ (1 << 13 * FAULT_VALUE), b.score, 0, 0, 4)
    elif case == "moved":
        items[4] = Item("b", b.kind, b.data ^ (1 << X_BIT), b.score, 0, 0, 4)
    elif case == "dropped":
        items = _renumber(items[:4] + items[5:])
    elif case == "extra":
        items = _renumber([*items[:4], items[6], *items[4:]])
    elif case == "no_eof":
        items = items[:-1]
    elif case == "beyond":
        items = _renumber(items + _beats(_frame("coffee", 1)))[: len(items) + 1]
    elif case == "score":
        items[4] = Item("b", b.kind, b.data, b.score + 1, 0, 0, 4)
    got = _compare("complete", items)
    if expected is None:
        assert got is None, got
    else:
        assert got is not None and expected in got, got
    if case == "dropped":
        assert "missing" in got  # type: ignore[operator]


def test_cut_frames() -> None:
    """REQ-KPS-3, REQ-KP-7: a cut frame passes with the model's SOF and records in order;
    an early start's without a KP_OVERFLOW EOF fails, a reset's with an EOF fails, and a
    record out of the model's order fails by its fields."""
    items = _beats(_frame("astronaut", 0))
    some = _renumber([items[0], items[2], items[5], items[6]])
    overflow = Item("b", sift_dv.EOF, sift_dv.KP_OVERFLOW, 0, 0, 0, len(some))
    assert _compare(EARLY, [*some, overflow]) is None
    assert _compare(RESET, some) is None and _compare(RESET, []) is None
    flags = Item("b", sift_dv.EOF, 0x11, 0, 0, 0, len(some))
    assert "no EOF flagged KP_OVERFLOW" in str(_compare(EARLY, [*some, flags]))
    assert "cut by a reset: an EOF came" in str(_compare(RESET, [*some, overflow]))
    back = _renumber([items[0], items[5], items[2]])
    assert "a record at column X" in str(_compare(RESET, back))


def test_coverage_labels_come_from_positions() -> None:
    """REQ-KP-1, REQ-ORI-4, REQ-KP-6: the margin, octant and row labels follow from the
    data: the first and last row and column of each layer's margin, 1/8 turns, the
    most detections on one octave row."""
    for layer, m in MARGIN.items():
        assert margins(0, layer, m, m + 1, W, H) == ["top"]
        assert margins(1, layer, (H >> 1) - 1 - m, (W >> 1) - 1 - m, W, H) == ["bottom", "right"]
        assert margins(0, layer, m + 1, m, W, H) == ["left"]
        assert margins(0, layer, m + 1, m + 1, W, H) == ["inside"]
    assert [octant(t) for t in (0, 31, 32, 255)] == ["0", "0", "1", "7"]
    assert row_bin([]) == "none" and row_bin([(0, 4), (1, 4)]) == "one"
    assert row_bin([(0, 4), (1, 4), (0, 4)]) == "several"
