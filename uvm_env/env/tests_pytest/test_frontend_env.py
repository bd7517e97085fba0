"""The pyuvm tests of frontend_top pass at 128 x 64 on the signal transport.

REQ-RX-1..18, REQ-KPS-3, REQ-BAYER-1..4, REQ-GREY-1: every frame of the receiver's and
the demosaic's stage bit-exact against the model and every REQ-RX counter equal, for
clean captures, every error class of SPEC section 2, a seeded fuzz, line rate, every
end-of-stream position and resets in mid-packet.  One simulator run of them all.
"""

from __future__ import annotations

import functools

import pytest

from siftqual.uvm_env.env.frontend_runner import SMALL, Result, run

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


# Cached per process: an xdist worker may set module fixtures up more than once.
@functools.cache
def _run_all() -> Result:
    return run(TESTS, SMALL, seed=5, tag="env")


@pytest.fixture(scope="module")
def results() -> Result:
    """One simulator run of every test (one build, one start-up)."""
    return _run_all()


@pytest.mark.parametrize("test", TESTS)
def test_pyuvm_test_passes(results: Result, test: str) -> None:
    """REQ-RX-1..19, REQ-BAYER-1..5, REQ-GREY-1: the pyuvm test passes, every frame of
    both stages and every counter equal to the model's."""
    assert results.tests == len(TESTS), results.log[-3000:]
    assert test not in results.failures, results.failures[test]
