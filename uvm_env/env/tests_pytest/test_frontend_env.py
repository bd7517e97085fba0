"""The pyuvm tests of frontend_top pass at 128 x 64 on the signal transport.

REQ-RX-1..18, REQ-KPS-3, REQ-BAYER-1..4, REQ-GREY-1: every frame of the receiver's and
the demosaic's stage bit-exact against the model and every REQ-RX counter equal, for
clean captures, every error class of SPEC section 2, a seeded fuzz, line rate, every
end-of-stream position and resets in mid-packet.  One simulator run of them all.
"""

from __future__ import annotations

import pytest

from siftqual.uvm_env.env.runner import SMALL, run_once

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

TESTS = [
    "FrontendSmokeTest",
    "FrontendErrorClassesTest",
    "FrontendFuzzTest",
    "FrontendLineRateTest",
    "FrontendEosTest",
    "FrontendResetTest",
    "FrontendPayloadDropTest",
]


@pytest.mark.parametrize("test", TESTS)
def test_pyuvm_test_passes(test: str) -> None:
    """REQ-RX-1..19, REQ-BAYER-1..5, REQ-GREY-1: the pyuvm test passes, every frame of
    both stages and every counter equal to the model's."""
    # One simulator run of every test (one build, one start-up), the first time.
    run_once("frontend", TESTS, SMALL, seed=5).assert_passed(test, len(TESTS))
