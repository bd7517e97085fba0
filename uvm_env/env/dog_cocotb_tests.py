"""cocotb entry points of the pyramid's pyuvm tests; the cocotb testcase name selects one.

Environment: ``SIFTQUAL_BUILD_PARAMS`` (the build's parameters: ``W``, ``H``; the RTL's
defaults 2048 x 1088 otherwise), ``SIFTQUAL_UVM_TRANSPORT`` (``signal``, the only
one of the pyramid), ``SIFTQUAL_UVM_FAULT`` and ``SIFTQUAL_UVM_FAULT_FRAME`` (bug
injection in the monitors and the predictor, for the environment's own tests).
The seed is cocotb's RANDOM_SEED.  Every entry point runs under the DV library's
simulated-time watchdog; the test states its bounds from its stimulus
(dog_tests.DogBaseTest.send).
"""

from __future__ import annotations

import os
from typing import Any

import cocotb
from pyuvm import uvm_root

from siftqual.dut.dv import watchdog
from siftqual.ground.cocotb_build import build_params
from siftqual.uvm_env.agents.dog_transport import open_dog_transport

from . import dog_tests as dt


async def _run(dut: Any, test: type) -> None:
    params = build_params()
    env = os.environ.get
    w, h = int(params.get("W", 2048)), int(params.get("H", 1088))
    seed = int(cocotb.RANDOM_SEED)
    ctx = dt.CONTEXT
    ctx.clear()
    ctx["transports"] = await open_dog_transport(
        dut, w, h, seed, env("SIFTQUAL_UVM_TRANSPORT", "signal")
    )
    ctx["seed"] = seed
    ctx["fault"] = env("SIFTQUAL_UVM_FAULT") or None
    ctx["fault_frame"] = int(env("SIFTQUAL_UVM_FAULT_FRAME", "1"))
    await uvm_root().run_test(test)


@watchdog.test()
async def DogSmokeTest(dut: Any) -> None:  # noqa: N802
    """See :class:`dog_tests.DogSmokeTest`."""
    await _run(dut, dt.DogSmokeTest)


@watchdog.test()
async def DogBackToBackTest(dut: Any) -> None:  # noqa: N802
    """See :class:`dog_tests.DogBackToBackTest`."""
    await _run(dut, dt.DogBackToBackTest)


@watchdog.test()
async def DogLongGapTest(dut: Any) -> None:  # noqa: N802
    """See :class:`dog_tests.DogLongGapTest`."""
    await _run(dut, dt.DogLongGapTest)


@watchdog.test()
async def DogRandomIdleTest(dut: Any) -> None:  # noqa: N802
    """See :class:`dog_tests.DogRandomIdleTest`."""
    await _run(dut, dt.DogRandomIdleTest)


@watchdog.test()
async def DogRandomIdleLongTest(dut: Any) -> None:  # noqa: N802
    """See :class:`dog_tests.DogRandomIdleLongTest`."""
    await _run(dut, dt.DogRandomIdleLongTest)


@watchdog.test()
async def DogEarlySofTest(dut: Any) -> None:  # noqa: N802
    """See :class:`dog_tests.DogEarlySofTest`."""
    await _run(dut, dt.DogEarlySofTest)


@watchdog.test()
async def DogResetTest(dut: Any) -> None:  # noqa: N802
    """See :class:`dog_tests.DogResetTest`."""
    await _run(dut, dt.DogResetTest)


@watchdog.test()
async def DogMixTest(dut: Any) -> None:  # noqa: N802
    """See :class:`dog_tests.DogMixTest`."""
    await _run(dut, dt.DogMixTest)
