"""bayer_demosaic at full size in the plain Verilator C++ harness.

REQ-BAYER-1..3, REQ-GREY-1, REQ-SYS-1, REQ-SYS-2 at 2048x1088 (``slow``):
photographs back to back at one pixel per clock and one with random idle
cycles, every pixel against the model and on the cycle model's period, the
output of the back-to-back frames one pixel per clock without a gap.  The
same harness at 128x64 runs in every suite, so it cannot rot unseen.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from siftqual.dut.bayer.dv import bayer_dv as bdv
from siftqual.dut.bayer.dv import bayer_harness as harness

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim


def _run(W: int, H: int, work: Path) -> tuple[harness.Result, list[bdv.Frame]]:
    names = bdv.PHOTOS[:3]
    frames = [bdv.Frame(bdv.photo(n, W, H), n) for n in names]
    stim = harness.Stimulus(seed=31)
    stim.frame(frames[0].mosaic)
    stim.frame(frames[1].mosaic)
    stim.idle(3 * W)
    stim.frame(frames[2].mosaic, idle_percent=25)
    exe = harness.build(W, H)
    res = harness.run(exe, stim, work, max_cycles=8 * W * H + 100_000)
    return res, frames


def _check(W: int, H: int, work: Path) -> None:
    res, frames = _run(W, H, work)
    counts = harness.check(frames, res)
    assert counts == [W * H] * 3
    # The first two frames came back to back: their output is one pixel per
    # clock from the first output to the second frame's last, and the latency
    # from a frame's first input pixel to its first output pixel is 2*W + 8.
    per = res.records[: 2 * W * H, 0]
    assert np.all(np.diff(per) == 1), "the output of back-to-back frames has a gap"
    for f in range(2):
        lat = res.records[f * W * H, 0] - res.in_periods[f * W * H]
        assert lat == 2 * W + 8, f"frame {f}: latency {lat}"


def test_harness_small(tmp_path: Path) -> None:
    """The harness itself at 128x64 (REQ-BAYER-1..3, REQ-GREY-1, REQ-SYS-2)."""
    _check(128, 64, tmp_path)


@pytest.mark.slow
def test_full_size(tmp_path: Path) -> None:
    """REQ-BAYER-1..3, REQ-BAYER-5, REQ-GREY-1, REQ-SYS-1, REQ-SYS-2 at 2048x1088."""
    bdv.prepare_photos(2048, 1088)
    _check(2048, 1088, tmp_path)
