"""The environment reports bugs as failures: a corrupted output byte, a dropped
output frame and a wrong model are each caught by the frame scoreboard in
check_phase with the frame, packet, byte offset and field; the clean run passes.

Faults are injected through ConfigDB (``fault``, ``fault_frame``) in the eth
monitor's path (what the DUT delivered) or in the predictor (the model).
REQ-TX-1..9 (bytes), REQ-MATCH-6 (the threshold the model is given)."""

from __future__ import annotations

import pytest

from siftqual.uvm_env.env.runner import Result, run

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

PARAMS = {"LimitMax": 64, "P": 1}
TEST = "RandomStreamTest"


def _run(fault: str = "", test: str = TEST) -> Result:
    env = {"SIFTQUAL_UVM_FAULT": fault, "SIFTQUAL_UVM_FAULT_FRAME": "2"}
    return run("match", [test], PARAMS, seed=3, env=env, tag=f"fault-{fault or 'none'}")


def test_clean_run_passes() -> None:
    res = _run()
    assert (res.tests, res.failed) == (1, 0), res.failures


@pytest.mark.parametrize(
    ("fault", "expected"),
    [
        # byte 60 of Ethernet frame 2 (a keypoint record byte) flipped by the monitor path
        ("corrupt_byte", ["first mismatch: Ethernet frame 2", "byte 60 (keypoint record 0"]),
        # frame 2 never reaches the scoreboard: everything after it shifts, one is missing
        ("drop_frame", ["first mismatch: Ethernet frame 2", "missing Ethernet frames: 1 of"]),
        # the predictor's match_threshold is one below the programmed one: the corner
        # stream's query at exactly the threshold matches in the DUT only
        ("wrong_threshold", ["first mismatch: Ethernet frame", "expected 0x", "actual 0x"]),
    ],
)
def test_fault_is_reported(fault: str, expected: list[str]) -> None:
    test = "CornerCasesTest" if fault == "wrong_threshold" else TEST
    _run(fault, test).assert_reported(test, fault, "FrameScoreboard", expected)
