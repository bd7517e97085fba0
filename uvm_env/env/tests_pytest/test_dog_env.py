"""The pyuvm tests of dog_pyramid pass at 128 x 64 on the signal transport.

REQ-DOG-1..6, REQ-SYS-2, REQ-KPS-3: every layer (G[k][0..5], D[k][0..4] of four
octaves) of every complete frame bit-exact against the model's build_pyramid, in
raster order, nothing missing, cut or extra, for photographs and patterns,
frames back to back (one frame every W*H cycles), long gaps, random idle
cycles, frames abandoned by an early s_sof_i and resets in mid-frame.  One
simulator run of them all.
"""

from __future__ import annotations

import pytest

from siftqual.uvm_env.env.runner import SMALL, run_once

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).  The
#: nightly set's: make qualify's smoke regression runs the same tests on the same
#: build (entry uvm_dog_smoke, dut/dog/dv/testlist.yaml) on every commit, and
#: make test builds this environment in test_dog_env_catches_bugs.
pytestmark = [pytest.mark.sim, pytest.mark.slow]

TESTS = [
    "DogSmokeTest",
    "DogBackToBackTest",
    "DogLongGapTest",
    "DogRandomIdleTest",
    "DogEarlySofTest",
    "DogResetTest",
]


@pytest.mark.parametrize("test", TESTS)
def test_pyuvm_test_passes(test: str) -> None:
    """REQ-DOG-1..6, REQ-SYS-2, REQ-KPS-3: the pyuvm test passes, every layer of every
    complete frame equal to the model's and nothing else delivered."""
    # One simulator run of every test (one build, one start-up), the first time.
    run_once("dog", TESTS, SMALL, seed=5).assert_passed(test, len(TESTS))
