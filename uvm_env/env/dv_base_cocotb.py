"""The cocotb entry points of a block's pyuvm tests, made in one place.

cocotb runs the module named by ``COCOTB_TEST_MODULES`` (``<block>_cocotb_tests``,
which the runner and the regression's testlist name) and discovers the tests
among its globals; :func:`entry_points` makes one ``@watchdog.test()`` per
pyuvm test class, named as the class, so the cocotb testcase name selects a
pyuvm test and a block's entry module is three lines::

    from .dv_base_cocotb import entry_points
    from .dog_tests import TESTS

    globals().update(entry_points(__name__, TESTS))

Every entry point runs under the DV library's simulated-time watchdog (the
test states its bounds from its stimulus) and does the same before
``run_test``: :data:`~.dv_base_test.CONTEXT` filled from the environment,
then the test class's :meth:`~.dv_base_test.BlockTest.prepare` (clock, reset,
transports).  Environment: ``SIFTQUAL_BUILD_PARAMS`` (the build's
parameters, ``siftqual.ground.cocotb_build.PARAMS_ENV``),
``SIFTQUAL_UVM_TRANSPORT`` (``signal``, the default, or a block's other
transport), ``SIFTQUAL_UVM_FAULT`` and ``SIFTQUAL_UVM_FAULT_FRAME`` (the
environment's own bug-catching tests), and a block's own variables (its
``prepare`` reads them).  The seed is cocotb's RANDOM_SEED.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import cocotb
from pyuvm import uvm_root

from siftqual.dut.dv import watchdog
from siftqual.ground.cocotb_build import build_params

from .dv_base_test import CONTEXT, BlockTest


async def run_block_test(dut: Any, test: type[BlockTest]) -> None:
    """One pyuvm test on ``dut``: the context, the block's reset and transports, the test."""
    env = os.environ.get
    ctx = CONTEXT
    ctx.clear()
    ctx["params"] = build_params()
    ctx["seed"] = int(cocotb.RANDOM_SEED)
    ctx["transport"] = env("SIFTQUAL_UVM_TRANSPORT", "signal")
    ctx["fault"] = env("SIFTQUAL_UVM_FAULT") or None
    ctx["fault_frame"] = int(env("SIFTQUAL_UVM_FAULT_FRAME", "1"))
    await test.prepare(dut, ctx)
    await uvm_root().run_test(test)


def _entry(module: str, test: type[BlockTest]) -> Any:
    async def entry(dut: Any) -> None:
        await run_block_test(dut, test)

    # cocotb names a test by its function's qualified name and module: the class's.
    entry.__name__ = entry.__qualname__ = test.__name__
    entry.__module__ = module
    entry.__doc__ = f"See :class:`{test.__module__}.{test.__qualname__}`."
    return watchdog.test()(entry)


def entry_points(module: str, tests: Sequence[type[BlockTest]]) -> dict[str, Any]:
    """One cocotb test per class of ``tests``, in order, for the entry module ``module``."""
    return {t.__name__: _entry(module, t) for t in tests}
