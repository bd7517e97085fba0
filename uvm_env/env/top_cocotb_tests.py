"""cocotb entry points of the pipeline top's pyuvm tests; the cocotb testcase name selects one.

Made by :func:`~.dv_base_cocotb.entry_points` (its environment variables; the
build's parameters in ``SIFTQUAL_BUILD_PARAMS``)."""

from __future__ import annotations

from .dv_base_cocotb import entry_points
from .top_tests import TESTS

globals().update(entry_points(__name__, TESTS))
