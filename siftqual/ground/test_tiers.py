"""Test tiers: which tests build or run RTL, in one place.

``make test-fast`` runs the tests that build no RTL (the model, the codecs,
the statistics, the report, the tooling's own logic) and one small RTL
build; ``make test`` adds every test marked ``sim`` (conftest.py marks them
from :data:`SIM_FILES`); ``make test-slow`` runs the ``slow`` ones (full
2048x1088 frames, long streams), which a test marks itself.  A test is
``sim`` when its file is listed below: it builds a Verilator model, runs a
simulation or runs Yosys.  A new test file that builds RTL belongs in this
list (the tiers of the README say why).

The same list tells the coverage closure where a pytest test verifies a
requirement (:func:`is_rtl_test`): a ``sim`` test produced its evidence from
the RTL (a cocotb test, a C++ harness, a synthesis or lint of it), any other
from the reference model or the tools alone.
"""

from __future__ import annotations

from fnmatch import fnmatch

#: Test files (or ``file::test`` nodes) that build or simulate RTL, or synthesize
#: it: repository-relative globs.
SIM_FILES = (
    "dut/*",
    "uvm_env/env/tests_pytest/test_env.py",
    "uvm_env/env/tests_pytest/test_env_catches_bugs.py",
    "uvm_env/env/tests_pytest/test_frontend_env.py",
    "uvm_env/env/tests_pytest/test_frontend_env_catches_bugs.py",
    "uvm_env/env/tests_pytest/test_dog_env.py",
    "uvm_env/env/tests_pytest/test_dog_env_catches_bugs.py::test_fault_is_reported",
    "uvm_env/fastpath/tests/*",
    "uvm_env/regress/tests/*",
    "fault_injection/tests/test_campaign.py",
    "fault_injection/tests/test_injection.py",
    "fault_injection/tests/test_known_outcomes.py",
    "fault_injection/tests/test_sites.py",
    "fault_injection/tests/test_frontend_sites.py",
    "fault_injection/tests/test_frontend_campaign.py",
    "fault_injection/tests/test_dog_sites.py",
    "fault_injection/tests/test_dog_campaign.py",
    "siftqual/coverage/tests/test_code.py",
    "siftqual/coverage/tests/test_closure.py::test_real_regression_junit_is_read",
    "siftqual/tests/test_synth.py",
    "siftqual/tests/test_sim.py",
    "siftqual/tests/test_sim_capture.py",
    "siftqual/tests/test_full_size.py",
    "siftqual/tests/test_toolchain.py",
    "siftqual/bench/tests/*",
    "siftqual/coverage/tests/test_functional.py::test_a_real_pyuvm_run_writes_its_database",
)
#: The one small RTL build of ``make test-fast``: the toolchain works end to end.
FAST_RTL = ("dut/prim/dv/test_prim_tmr_reg.py",)


def is_rtl_test(path: str, name: str = "") -> bool:
    """True when the test ``path::name`` (repository-relative path, test name without
    parameters) is in :data:`SIM_FILES`: it builds, simulates or synthesizes RTL."""
    node = f"{path}::{name.split('[')[0]}" if name else path
    return any(fnmatch(path, g) or fnmatch(node, g) for g in SIM_FILES)
