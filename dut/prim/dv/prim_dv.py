"""Shared helpers of the primitive tests (dut/prim/dv): sources, build, lint.

The primitives' internals (the three TMR copies, the RAM array under the
ECC wrapper) are opened to VPI by an extra Verilator control file, so a
test can strike a copy or a stored bit the way an upset would.  That control
file and the lint check are dut/match/dv/match_dv.py's (imported by path, as
the match tests do: the dv folders are not packages); the build parameters
travel in this folder's own environment variable.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

from siftqual.ground import sources as manifest
from siftqual.ground.cocotb_build import build_and_test

DV = Path(__file__).resolve().parent
REPO = DV.parents[2]
PARAMS_ENV = "PRIM_DV_PARAMS"

MATCH_DV = REPO / "dut" / "match" / "dv"
if str(MATCH_DV) not in sys.path:
    sys.path.insert(0, str(MATCH_DV))
from match_dv import internals_vlt, lint  # noqa: E402

# re-exported for the primitive tests
__all__ = ["internals_vlt", "lint", "params", "run", "sources"]


def sources(*_modules: str) -> list[Path]:
    """The primitives' files in compile order (dut/prim/prim.core); the build's
    toplevel picks its module."""
    return manifest.sources("siftqual:prim:all")


def run(toplevel: str, srcs: list[Path], test_module: str, parameters: dict[str, int]) -> None:
    """Build ``toplevel`` and run ``test_module``'s cocotb tests; fails on any failure."""
    params = dict(parameters)
    n, failed = build_and_test(
        toplevel,
        [internals_vlt(toplevel, params), *srcs],
        test_module,
        DV,
        parameters=params,
        extra_env={PARAMS_ENV: json.dumps(params)},
        results_name=f"results-{test_module}.xml",
    )
    assert n > 0, f"no cocotb test ran for {toplevel}"
    assert failed == 0, f"{failed} of {n} cocotb tests failed for {toplevel} {params}"


def params() -> dict[str, int]:
    """The build parameters, inside a cocotb test: run()'s, or the regression runner's
    (``siftqual regress`` hands every job its parameters in MATCH_DV_PARAMS)."""
    text = os.environ.get(PARAMS_ENV) or os.environ.get("MATCH_DV_PARAMS") or "{}"
    return json.loads(text)
