"""The keypoint core's build and golden run, shared by the test_sift_* modules.

One build pair (the read-only one and the one that makes the core's output
counters writable) and one golden run of the campaign default: 3 frames of
224x224 of ``astronaut``, panning, 2, 1, 1, 1 engines, the pyramid's layer
streams from its own harness (built and run once, cached under
build/fault_injection/).  A test module wraps :func:`sift_built` in a
session fixture of its own.
"""

from __future__ import annotations

import pytest

from siftqual.fault_injection.blocks.sift import SiftWorkload
from siftqual.fault_injection.blocks.sift_results import SiftGolden
from siftqual.fault_injection.plugin import plugin
from siftqual.fault_injection.sites import SiteTable, enumerate_sites

from .ring_fixtures import RingBuilt, ring_built

#: The keypoint core's campaign plugin.
SIFT = plugin("sift")
#: The campaign default.
SIFT_WORKLOAD = SiftWorkload()


def sift_table() -> SiteTable:
    """The site table of the campaign default's build."""
    return enumerate_sites(SIFT.block, SIFT.parameters("base", SIFT_WORKLOAD, {}))


#: The keypoint core's build pair and golden run (nothing beyond a ring block's).
SiftBuilt = RingBuilt


_SIFT: list[SiftBuilt] = []


def sift_built(factory: pytest.TempPathFactory) -> SiftBuilt:
    """The cached build pair and golden run (one per test process)."""
    if not _SIFT:
        gfile = factory.mktemp("fi-sift") / "golden.bin"
        _SIFT.append(SiftBuilt(**vars(ring_built(SIFT, SIFT_WORKLOAD, gfile, SiftGolden))))
    return _SIFT[0]
