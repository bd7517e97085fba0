"""cocotb entry points of dog_pyramid's pyuvm tests; the cocotb testcase name selects one.

Made by :func:`~.dv_base_cocotb.entry_points` (its environment variables; the
build's ``W`` and ``H`` in ``SIFTQUAL_BUILD_PARAMS``)."""

from __future__ import annotations

from .dog_tests import TESTS
from .dv_base_cocotb import entry_points

globals().update(entry_points(__name__, TESTS))
