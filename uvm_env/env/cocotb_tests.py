"""cocotb entry points of match_top's pyuvm tests; the cocotb testcase name selects one.

The module keeps its name from before the ``<block>_cocotb_tests`` rule
(``runner.ENTRY_MODULES``): the regression's testlist names it, and cocotb
seeds each test from the test's module and name, so another name would give
every test other random streams.  Made by :func:`~.dv_base_cocotb.entry_points`
(its environment variables);
match_top's own (:meth:`.match_tests.MatchBaseTest.prepare`):
``SIFTQUAL_UVM_TRANSPORT`` ``signal`` or ``fast``, ``SIFTQUAL_UVM_STALL``
(percent, overrides the test's), ``SIFTQUAL_UVM_COVERAGE`` (JSON path),
``SIFTQUAL_BUILD_PARAMS`` LimitMax, P, Tmr, Ecc."""

from __future__ import annotations

from . import match_register_tests as reg
from . import match_tests as t
from .dv_base_cocotb import entry_points

#: match_top's pyuvm tests, in the order they run.
TESTS = [
    t.SmokeRealImagesTest,
    t.RandomStreamTest,
    t.CornerCasesTest,
    t.BackpressureTest,
    t.MalformedStreamTest,
    t.LateFlagsTest,
    reg.RegisterChangeTest,
    reg.ConfigExtremesTest,
    reg.RegisterReadbackTest,
    t.SparseStreamTest,
    t.KeypointFloodTest,
    t.FifoFullTest,
]

globals().update(entry_points(__name__, TESTS))
