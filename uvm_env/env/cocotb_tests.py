"""cocotb entry points of the pyuvm tests; the cocotb testcase name selects one.

Environment: ``SIFTQUAL_UVM_TRANSPORT`` (``signal``, default, or ``fast``),
``SIFTQUAL_UVM_STALL`` (percent, overrides the test's), ``SIFTQUAL_UVM_FAULT``
and ``SIFTQUAL_UVM_FAULT_FRAME`` (bug-injection for the environment's own
tests), ``SIFTQUAL_UVM_COVERAGE`` (JSON path), ``SIFTQUAL_BUILD_PARAMS`` (the build's
parameters, for LimitMax and P).  The seed is cocotb's RANDOM_SEED.  Every entry point
runs under the DV library's simulated-time watchdog; the test states its bound from
its stimulus (tests.MatchBaseTest.send)."""

from __future__ import annotations

import os
from typing import Any

import cocotb
from pyuvm import uvm_root

from siftqual.dut.dv import watchdog
from siftqual.ground.cocotb_build import build_params
from siftqual.uvm_env.agents.transport import open_transports

from . import tests as uvm_tests


async def _run(dut: Any, test: type) -> None:
    params = build_params()
    env = os.environ.get
    ctx = uvm_tests.CONTEXT
    ctx.clear()
    ctx["transports"] = await open_transports(dut, env("SIFTQUAL_UVM_TRANSPORT", "signal"))
    ctx["seed"] = int(cocotb.RANDOM_SEED)
    ctx["limit_max"] = int(params.get("LimitMax", 4096))
    ctx["ways"] = int(params.get("P", 1))
    ctx["hw_variant"] = int(bool(params.get("Tmr", 0))) | int(bool(params.get("Ecc", 0))) << 1
    ctx["stall"] = int(env("SIFTQUAL_UVM_STALL")) if env("SIFTQUAL_UVM_STALL") else None
    ctx["fault"] = env("SIFTQUAL_UVM_FAULT") or None
    ctx["fault_frame"] = int(env("SIFTQUAL_UVM_FAULT_FRAME", "1"))
    cov = env("SIFTQUAL_UVM_COVERAGE")
    ctx["coverage_json"] = cov.replace("{test}", test.__name__) if cov else None
    await uvm_root().run_test(test)


@watchdog.test()
async def SmokeRealImagesTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.SmokeRealImagesTest`."""
    await _run(dut, uvm_tests.SmokeRealImagesTest)


@watchdog.test()
async def RandomStreamTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.RandomStreamTest`."""
    await _run(dut, uvm_tests.RandomStreamTest)


@watchdog.test()
async def CornerCasesTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.CornerCasesTest`."""
    await _run(dut, uvm_tests.CornerCasesTest)


@watchdog.test()
async def BackpressureTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.BackpressureTest`."""
    await _run(dut, uvm_tests.BackpressureTest)


@watchdog.test()
async def MalformedStreamTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.MalformedStreamTest`."""
    await _run(dut, uvm_tests.MalformedStreamTest)


@watchdog.test()
async def RegisterChangeTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.RegisterChangeTest`."""
    await _run(dut, uvm_tests.RegisterChangeTest)


@watchdog.test()
async def ConfigExtremesTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.ConfigExtremesTest`."""
    await _run(dut, uvm_tests.ConfigExtremesTest)


@watchdog.test()
async def RegisterReadbackTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.RegisterReadbackTest`."""
    await _run(dut, uvm_tests.RegisterReadbackTest)


@watchdog.test()
async def SparseStreamTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.SparseStreamTest`."""
    await _run(dut, uvm_tests.SparseStreamTest)


@watchdog.test()
async def KeypointFloodTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.KeypointFloodTest`."""
    await _run(dut, uvm_tests.KeypointFloodTest)


@watchdog.test()
async def FifoFullTest(dut: Any) -> None:  # noqa: N802
    """See :class:`tests.FifoFullTest`."""
    await _run(dut, uvm_tests.FifoFullTest)
