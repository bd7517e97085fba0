"""cocotb entry points of the front end's pyuvm tests; the cocotb testcase name selects one.

Environment: ``SIFTQUAL_BUILD_PARAMS`` (the build's parameters: ``W``, ``H``; the RTL's
defaults 2048 x 1088 otherwise), ``SIFTQUAL_UVM_TRANSPORT`` (``signal``, the only
one of the front end), ``SIFTQUAL_UVM_FAULT`` and ``SIFTQUAL_UVM_FAULT_FRAME``
(bug injection in the monitors, for the environment's own tests).  The seed is
cocotb's RANDOM_SEED.  Every entry point runs under the DV library's simulated-time
watchdog; the test states its bounds from its stimulus (frontend_tests.FrontendBaseTest.send).
"""

from __future__ import annotations

import os
from typing import Any

import cocotb
from pyuvm import uvm_root

from siftqual.dut.dv import watchdog
from siftqual.ground.cocotb_build import build_params
from siftqual.model.config import PipelineConfig
from siftqual.uvm_env.agents.frontend_transport import open_frontend_transport

from . import frontend_tests as ft


async def _run(dut: Any, test: type) -> None:
    params = build_params()
    env = os.environ.get
    cfg = PipelineConfig(width=int(params.get("W", 2048)), height=int(params.get("H", 1088)))
    ctx = ft.CONTEXT
    ctx.clear()
    ctx["cfg"] = cfg
    ctx["transports"] = await open_frontend_transport(
        dut, cfg, env("SIFTQUAL_UVM_TRANSPORT", "signal")
    )
    ctx["seed"] = int(cocotb.RANDOM_SEED)
    ctx["fault"] = env("SIFTQUAL_UVM_FAULT") or None
    ctx["fault_frame"] = int(env("SIFTQUAL_UVM_FAULT_FRAME", "1"))
    await uvm_root().run_test(test)


@watchdog.test()
async def FrontendSmokeTest(dut: Any) -> None:  # noqa: N802
    """See :class:`frontend_tests.FrontendSmokeTest`."""
    await _run(dut, ft.FrontendSmokeTest)


@watchdog.test()
async def FrontendErrorClassesTest(dut: Any) -> None:  # noqa: N802
    """See :class:`frontend_tests.FrontendErrorClassesTest`."""
    await _run(dut, ft.FrontendErrorClassesTest)


@watchdog.test()
async def FrontendFuzzTest(dut: Any) -> None:  # noqa: N802
    """See :class:`frontend_tests.FrontendFuzzTest`."""
    await _run(dut, ft.FrontendFuzzTest)


@watchdog.test()
async def FrontendFuzzLongTest(dut: Any) -> None:  # noqa: N802
    """See :class:`frontend_tests.FrontendFuzzLongTest`."""
    await _run(dut, ft.FrontendFuzzLongTest)


@watchdog.test()
async def FrontendLineRateTest(dut: Any) -> None:  # noqa: N802
    """See :class:`frontend_tests.FrontendLineRateTest`."""
    await _run(dut, ft.FrontendLineRateTest)


@watchdog.test()
async def FrontendPayloadDropTest(dut: Any) -> None:  # noqa: N802
    """See :class:`frontend_tests.FrontendPayloadDropTest`."""
    await _run(dut, ft.FrontendPayloadDropTest)


@watchdog.test()
async def FrontendEosTest(dut: Any) -> None:  # noqa: N802
    """See :class:`frontend_tests.FrontendEosTest`."""
    await _run(dut, ft.FrontendEosTest)


@watchdog.test()
async def FrontendResetTest(dut: Any) -> None:  # noqa: N802
    """See :class:`frontend_tests.FrontendResetTest`."""
    await _run(dut, ft.FrontendResetTest)
