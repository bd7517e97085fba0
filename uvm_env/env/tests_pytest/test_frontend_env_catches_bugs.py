"""The front end's environment reports bugs as failures naming them: a flipped RGB
pixel and a flipped mosaic byte by frame, stage, row and column, a lost RGB frame by
the metadata that no longer lines up, a wrong counter by name.

Faults are injected through ConfigDB (``fault``, ``fault_frame``) in the monitors'
path (what the DUT delivered), in FrontendSmokeTest; the fault-free run passes in
test_frontend_env.py.  REQ-RX-13..15, REQ-BAYER-2, REQ-GREY-1."""

from __future__ import annotations

import pytest

from siftqual.uvm_env.env.runner import SMALL, Result, run

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

TEST = "FrontendSmokeTest"


def _run(fault: str) -> Result:
    env = {"SIFTQUAL_UVM_FAULT": fault, "SIFTQUAL_UVM_FAULT_FRAME": "2"}
    return run("frontend", [TEST], SMALL, seed=3, env=env, tag=f"fault-{fault}")


@pytest.mark.parametrize(
    ("fault", "expected"),
    [
        # G of pixel (5, 7) of frame 2 flipped by the RGB monitor path
        ("flip_rgb_pixel", ["first mismatch: frame 2 RGB+grey pixel (row 5, col 7)", "got ["]),
        ("flip_bayer_pixel", ["first mismatch: frame 2 mosaic pixel (row 5, col 7)"]),
        # frame 2 never reaches the scoreboard from the demosaic: frame 3 is compared in its place
        ("drop_rgb_frame", ["first mismatch: frame 2: demosaic metadata"]),
        ("bump_counter", ["first mismatch: counter rx_accepted: expected"]),
    ],
)
def test_fault_is_reported(fault: str, expected: list[str]) -> None:
    _run(fault).assert_reported(TEST, fault, "FrontendScoreboard", expected)
