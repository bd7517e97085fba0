"""The pyuvm tests of the pipeline top pass at 256 x 128 (engines 4, 2, 1, 1), and its
scoreboards report a bug by name.

siftqual_top_dv (the whole pipeline with its observation ports) takes camera
captures of real photographs through the front end's Ethernet source after its
registers are written through the one register port; every front-end frame,
every keypoint-stream beat the matching core takes, every output packet and
every register must equal ``top_compare.predict`` on what was sent.  The build
is the smoke entry's (uvm_top_smoke, dut/top/dv/testlist.yaml); one simulator
run of the suite (runner.run_once), and one of a short test per fault made in a
monitor's path.
"""

from __future__ import annotations

import pytest

from siftqual.uvm_env.agents.frontend_monitors import FAULT_COL, FAULT_ROW
from siftqual.uvm_env.agents.sift_monitors import FAULT_VALUE
from siftqual.uvm_env.env.runner import Result, run, run_once
from siftqual.uvm_env.env.top_tests import SMALL

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).  Slow: a
#: second build of the whole pipeline (cocotb's, minutes) that make test cannot
#: spare; make test runs the same checks through the C++ harness
#: (dut/top/dv/test_siftqual_top.py), the nightly profile runs uvm_top_smoke.
pytestmark = [pytest.mark.sim, pytest.mark.slow]

#: What the scoreboards name (top_compare's messages) of the monitors' faults.
DESC = "record descriptor value "
PIXEL = f"pixel (x {FAULT_COL}, y {FAULT_ROW})"
#: The smoke suite: three frames or so each.
SMOKE = ["TopSmokeTest", "TopFaultClassesTest", "TopResetTest"]


def _suite() -> Result:
    return run_once("top", SMOKE, SMALL, seed=5)


def test_photographs_equal_the_model() -> None:
    """REQ-TOP-2, REQ-TOP-3, REQ-KPS-1, REQ-TX-1: the registers written through the one
    port, three photographs at line rate with the output stalled a third of the cycles:
    every frame, beat, packet and register as the model's, the input never waiting."""
    _suite().assert_passed("TopSmokeTest", len(SMOKE))


def test_every_fault_class_equals_the_model() -> None:
    """REQ-TOP-2, REQ-TOP-4, REQ-RX-1..15: every GVSP fault class of section 2 in one
    stream: the flagged frames' keypoints and packets, every receiver counter and the
    pipeline summary as the model's."""
    _suite().assert_passed("TopFaultClassesTest", len(SMOKE))


def test_reset_in_mid_frame_then_a_fresh_stream() -> None:
    """REQ-KPS-3, REQ-TOP-3: a reset while frames are in every stage: what left the
    pipeline before it is the model's beginning; the registers written again, the new
    stream runs exactly as the model on it alone."""
    _suite().assert_passed("TopResetTest", len(SMOKE))


@pytest.mark.parametrize(
    ("fault", "where", "expected"),
    [
        # bit 0 of descriptor value q[FAULT_VALUE] of frame 1's first keypoint
        ("flip_desc", "KeypointsScoreboard", [f"(KP of frame 1): {DESC}q_{FAULT_VALUE} "]),
        # the green of one pixel of the second front-end frame
        ("flip_rgb_pixel", "FramesScoreboard", [f"front-end frame 1 RGB {PIXEL}"]),
        # a payload byte of the second output packet
        ("corrupt_byte", "TxPacketsScoreboard", ["packet 1 byte 60 ("]),
    ],
)
def test_a_fault_in_a_monitor_is_named(fault: str, where: str, expected: list[str]) -> None:
    """REQ-TOP-2: a bug in what the DUT delivered (made in a monitor's path, the DUT's
    last word) fails the run, the scoreboard of its stage naming the first difference:
    the beat, its frame and the descriptor value; the frame and the pixel; the packet
    and the byte."""
    env = {"SIFTQUAL_UVM_FAULT": fault, "SIFTQUAL_UVM_FAULT_FRAME": "1"}
    res = run("top", ["TopQuickTest"], SMALL, seed=3, env=env, tag=f"fault-{fault}")
    res.assert_reported("TopQuickTest", fault, f"{where}: first mismatch: ", expected)
