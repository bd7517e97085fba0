"""The pyuvm tests of match_top pass on the LimitMax 64, P 1 build, on both transports
(``signal``: match_top's pins from Python; ``fast``: the fast path's match_tb_top).

REQ-KPS-1..4, REQ-MATCH-1..8, REQ-TX-1..9, REQ-STAT-1, REQ-REG-1, REQ-REG-2: every output
Ethernet frame bit-exact against MatchCore and every status counter equal."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from siftqual.uvm_env.env.runner import Result, build_dir_for, run_once

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

PARAMS = {"LimitMax": 64, "P": 1}
TESTS = [
    "SmokeRealImagesTest",
    "RandomStreamTest",
    "CornerCasesTest",
    "BackpressureTest",
    "MalformedStreamTest",
    "LateFlagsTest",
    "RegisterChangeTest",
    "ConfigExtremesTest",
    "RegisterReadbackTest",
    "KeypointFloodTest",
    "FifoFullTest",
]
#: Tests that time the input cycle by cycle: the signal transport only.
SIGNAL_ONLY = ["SparseStreamTest"]
#: SIFTQUAL_UVM_TRANSPORTS=signal skips the fast path (e.g. while it is being changed).
TRANSPORTS = os.environ.get("SIFTQUAL_UVM_TRANSPORTS", "signal,fast").split(",")
#: The signal transport's run is the nightly set's: the smoke regression of make
#: qualify (entry uvm_smoke, dut/match/dv/testlist.yaml) runs these tests on the
#: same build and transport on every commit, so make test keeps the fast path.
NIGHTLY_TRANSPORTS = ("signal",)


@pytest.fixture(
    scope="module",
    params=[
        pytest.param(t, marks=pytest.mark.slow) if t in NIGHTLY_TRANSPORTS else t
        for t in TRANSPORTS
    ],
)
def results(request: pytest.FixtureRequest) -> tuple[Result, Path, str]:
    """One simulator run of every test per transport (one build, one start-up)."""
    transport = str(request.param)
    cov = build_dir_for("match", PARAMS) / f"coverage-{transport}-{{test}}.json"
    env = {"SIFTQUAL_UVM_COVERAGE": str(cov)}
    tests = TESTS + (SIGNAL_ONLY if transport == "signal" else [])
    return run_once("match", tests, PARAMS, seed=7, env=env, transport=transport), cov, transport


@pytest.mark.parametrize("test", TESTS + SIGNAL_ONLY)
def test_pyuvm_test_passes(results: tuple[Result, Path, str], test: str) -> None:
    res, _, transport = results
    if test in SIGNAL_ONLY and transport != "signal":
        pytest.skip(f"{test} times the input cycle by cycle: signal transport only")
    res.assert_passed(test, len(TESTS) + (len(SIGNAL_ONLY) if transport == "signal" else 0))


def test_coverage_summary(results: tuple[Result, Path, str]) -> None:
    """The coverage subscriber wrote its JSON, and the corner test hit the SPEC corners."""
    _, cov, transport = results
    bins = json.loads(Path(str(cov).replace("{test}", "CornerCasesTest")).read_text())["bins"]
    for name in (
        "features_0",
        "features_1",
        "features_limit_minus_1",
        "features_limit",
        "features_over_limit",
        "suppressed",
        "search_at_threshold",
        "search_threshold_minus_1",
        "search_threshold_plus_1",
        "ties",
    ):
        assert bins[name] > 0, f"CornerCasesTest never hit {name}: {bins}"
    assert bins["bank_swaps"] >= 20
    flags = json.loads(Path(str(cov).replace("{test}", "LateFlagsTest")).read_text())["bins"]
    for name in ("flags_none", "flags_sof_only", "flags_eof_only", "flags_sof_and_eof"):
        assert flags[name] > 0, f"LateFlagsTest never hit {name}: {flags}"
    back = json.loads(Path(str(cov).replace("{test}", "BackpressureTest")).read_text())
    if transport == "signal":  # the fast sink counts no stall cycles
        assert back["bins"]["eth_stall_cycles"] > 0
