"""The pyramid's environment reports bugs as failures naming them, so its check cannot
pass silently: a changed G or D value by frame, layer, row, column and both values;
a lost, an extra, a cut frame; a value off its raster position; a missing
err_sof_o pulse; a slip of the model itself.

In simulation, faults are injected through ConfigDB (``fault``, ``fault_frame``)
in the monitors' path (what the DUT delivered) and in the predictor (what the
model expects); the fault-free runs pass in test_dog_env.py.  Without a
simulator, the scoreboard's comparison (:func:`compare_epoch`) is fed layer
frames made from the model with one discrepancy each, including the cases the
RTL cannot be made to show (an abandoned frame completing, a frame cut where it
must be whole).  REQ-DOG-1..6, REQ-KPS-3.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from siftqual.dut.dog.dv.dog_harness import N_GAUSS, N_OCTAVES, LayerFrame, OrderError
from siftqual.model.pyramid import build_pyramid
from siftqual.uvm_env.agents.dog_items import ErrSofItem, ExpectedPyramidItem, LayerFrameItem
from siftqual.uvm_env.env.dog_predictor import ABANDONED, COMPLETE, MAY_CUT, EpochInputs
from siftqual.uvm_env.env.dog_scoreboard import compare_epoch
from siftqual.uvm_env.env.runner import SMALL, Result, run

W, H = SMALL["W"], SMALL["H"]


def _run(test: str, fault: str) -> Result:
    env = {"SIFTQUAL_UVM_FAULT": fault, "SIFTQUAL_UVM_FAULT_FRAME": "1"}
    return run("dog", [test], SMALL, seed=3, env=env, tag=f"fault-{fault}")


@pytest.mark.sim
@pytest.mark.parametrize(
    ("test", "fault", "expected"),
    [
        # photographs in turn: frame 1 is coffee
        ("DogBackToBackTest", "flip_gauss", ["frame 1 ('coffee') G[1][2] row 3 col 5: RTL"]),
        # D values and extra frames: also by test_discrepancy_is_reported, without a simulator
        pytest.param(
            "DogBackToBackTest",
            "flip_dog",
            ["frame 1 ('coffee') D[2][2] row 3 col 5: RTL"],
            marks=pytest.mark.slow,
        ),
        ("DogBackToBackTest", "corrupt_model", ["frame 1 ('coffee') G[2][4] row 3 col 5: RTL"]),
        # frame 1 of G[3][5] lost: frame 2's takes its place, frame 2 has none
        ("DogBackToBackTest", "drop_frame", ["frame 2 G[3][5] (with D[3][4]): missing"]),
        pytest.param(
            "DogBackToBackTest",
            "extra_frame",
            ["G[0][4] (with D[0][3]): 1 frame(s) more than"],
            marks=pytest.mark.slow,
        ),
        # (3, 5) taken as (3, 6): off its position, and so is every later value
        ("DogBackToBackTest", "misorder", ["G[1][1] (with D[1][0]): a value at row 3 col 6"]),
        ("DogEarlySofTest", "drop_err_sof", ["err_sof_o high in 6 cycle(s)", "7 frame(s)"]),
    ],
)
def test_fault_is_reported(test: str, fault: str, expected: list[str]) -> None:
    """REQ-DOG-1..6: each injected discrepancy fails the test with its first mismatch."""
    _run(test, fault).assert_reported(test, fault, "DogScoreboard: first mismatch: ", expected)


# ---- the comparison alone, on layer frames made from the model ---------------------


@functools.cache
def _pyramids() -> tuple[list, ...]:
    rng = np.random.default_rng(2)
    return tuple(build_pyramid(rng.integers(0, 256, (H, W), dtype=np.uint8)) for _ in range(3))


def _frames(n: int, index: int, cut: int = 0) -> list[LayerFrameItem]:
    """Every stream's frame of model pyramid ``n`` as stream frame ``index``; ``cut``
    > 0 keeps only that many values (an abandoned frame's prefix)."""
    octaves = _pyramids()[n]
    out = []
    for k in range(N_OCTAVES):
        for i in range(N_GAUSS):
            g = octaves[k].gauss[i].reshape(-1)
            d = octaves[k].dog[i - 1].reshape(-1) if i else None
            if cut:
                g, d = g[:cut], None if d is None else d[:cut]
            f = LayerFrame(k, i, 0, 0, g.copy(), None if d is None else d.copy())
            out.append(LayerFrameItem("f", f, not cut, [], 0, index))
    return out


def _expected(ns: list[int]) -> list[ExpectedPyramidItem]:
    return [ExpectedPyramidItem("e", _pyramids()[n], 0, j, f"p{n}") for j, n in enumerate(ns)]


def _compare(fates: list[str], frames: list[LayerFrameItem], errs: int = 0) -> str | None:
    ns = list(range(sum(f != ABANDONED for f in fates)))
    inputs = EpochInputs(fates, [""] * len(fates), sof_abandoned=fates.count(ABANDONED))
    err_items = [ErrSofItem("e", 0, c) for c in range(errs)]
    return compare_epoch(inputs, _expected(ns), frames, err_items, W, H)[0]


def _without(frames: list[LayerFrameItem], stream: tuple[int, int], index: int) -> list:
    return [f for f in frames if not (f.stream == stream and f.index == index)]


def test_equal_layers_pass() -> None:
    """REQ-DOG-1..6: the model's own layers, with an abandoned frame's prefix between
    two complete frames and an err_sof_o pulse for it, compare equal."""
    frames = _frames(0, 0) + _frames(2, 1, cut=40) + _frames(1, 2)
    assert _compare([COMPLETE, ABANDONED, COMPLETE], frames, errs=1) is None


@pytest.mark.parametrize(
    ("case", "expected"),
    [
        ("value", "frame 1 ('p1') D[1][2] row 2 col 9: RTL"),
        ("missing", "frame 1 G[2][5] (with D[2][4]): missing"),
        ("extra", "G[0][0]: 1 frame(s) more than the 2 input frame(s)"),
        ("cut", "frame 1 G[3][1] (with D[3][0]): cut after 30 of 128 values"),
        ("abandoned_complete", "frame(s) more than the 2 input frame(s) (1 complete)"),
        ("order", "G[1][4] (with D[1][3]): a value at row 7 col 7 in cycle 99"),
        ("err_count", "err_sof_o high in 1 cycle(s) [0], 0 frame(s) abandoned"),
    ],
)
def test_discrepancy_is_reported(case: str, expected: str) -> None:
    """REQ-DOG-1..6, REQ-KPS-3: each kind of discrepancy is the reported first mismatch."""
    fates, errs = [COMPLETE, COMPLETE], 0
    frames = _frames(0, 0) + _frames(1, 1)
    if case == "value":
        f = next(f for f in frames if f.stream == (1, 3) and f.index == 1).frame
        assert f.dog is not None
        f.dog[2 * (W >> 1) + 9] += 2
    elif case == "missing":
        frames = _without(frames, (2, 5), 1)
    elif case == "extra":
        frames += [f for f in _frames(2, 2) if f.stream == (0, 0)]
    elif case == "cut":
        frames = _without(frames, (3, 1), 1)
        frames += [f for f in _frames(1, 1, cut=30) if f.stream == (3, 1)]
    elif case == "abandoned_complete":
        fates = [COMPLETE, ABANDONED]
        errs = 1
    elif case == "order":
        f = next(f for f in frames if f.stream == (1, 4) and f.index == 0)
        f.order_errors.append(OrderError(1, 4, 99, 7, 7, 7, 6))
    elif case == "err_count":
        errs = 1
    got = _compare(fates, frames, errs)
    assert got is not None and expected in got, got


def test_unsettled_reset_may_cut_the_last_frame() -> None:
    """REQ-KPS-3: a frame whose outputs a reset at once may cut passes cut or absent; the
    frame before it must still be complete."""
    whole = _frames(0, 0)
    cut = [f for f in _frames(1, 1, cut=25) if f.stream[0] == 0]
    assert _compare([COMPLETE, MAY_CUT], whole + cut) is None
    assert _compare([COMPLETE, MAY_CUT], whole) is None
    got = _compare([COMPLETE, MAY_CUT], [f for f in whole if f.stream != (0, 0)])
    assert got is not None and "frame 0 G[0][0]: missing" in got, got
