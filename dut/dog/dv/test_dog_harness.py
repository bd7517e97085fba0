"""dog_pyramid at full size in the plain Verilator C++ harness (REQ-DOG-1..6, REQ-SYS-1, -2).

Three photographs, the first two back to back at one pixel per clock, the
third after a gap with 25 % idle cycles; every value of all 24 layer
streams against the model (``dog_compare.first_mismatch``: frame, octave,
layer, row, col).  The back-to-back frames also show REQ-SYS-2's timing:
in every stream frame 1 starts after frame 0 ends and at the same latency
from its first input pixel.  128x64 runs in every suite, so the harness
cannot rot unseen; 640x480, 2048x1088 and the two extremes of REQ-SYS-1's
aspect ratio (2048x64, 128x2048: a harness build of its own each, some
40 s, and up to a million cycles) are ``slow``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from siftqual.dut.dog.dv import dog_compare, dog_dv
from siftqual.dut.dog.dv import dog_harness as harness
from siftqual.model.pyramid import build_pyramid

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

NAMES = ("astronaut", "coffee", "rocket")
IDLE = 25


def _check(W: int, H: int, work: Path) -> None:
    """Run the three photographs at W x H and require every layer exact and the timing."""
    greys = [dog_dv.grey_photo(n, W, H) for n in NAMES]
    stim = harness.Stimulus(seed=31)
    stim.frame(greys[0])
    stim.frame(greys[1])
    stim.idle(5 * W)
    stim.frame(greys[2], idle_percent=IDLE)
    exe = harness.build(W, H)
    res = harness.run(exe, stim, work, harness.max_cycles_for(W, H, 3, IDLE))
    msg = dog_compare.first_mismatch([build_pyramid(g) for g in greys], res)
    assert msg is None, f"{W}x{H}: {msg}"
    (a0, a1), (b0, _), _ = res.inputs
    assert b0 == a1 + 1, f"frames 0 and 1 not back to back: {res.inputs}"
    for (k, i), frames in res.streams.items():
        f0, f1 = frames[0], frames[1]
        assert f1.first > f0.last, f"G[{k}][{i}]: frame 1 from {f1.first}, frame 0 to {f0.last}"
        lat0, lat1 = f0.first - a0, f1.first - b0
        assert lat0 == lat1, f"G[{k}][{i}]: latency {lat0} in frame 0, {lat1} in frame 1"
        assert f0.last - f0.first == f1.last - f1.first, f"G[{k}][{i}]: frames of other lengths"
    assert res.err_periods == [], f"err_sof_o in periods {res.err_periods[:4]}"


def test_harness_small(tmp_path: Path) -> None:
    """REQ-DOG-1..6, REQ-SYS-2: the harness at 128x64, photographs back to back and idle."""
    _check(128, 64, tmp_path)


@pytest.mark.slow
def test_vga(tmp_path: Path) -> None:
    """REQ-DOG-1..6, REQ-SYS-1, REQ-SYS-2 at 640x480."""
    _check(640, 480, tmp_path)


@pytest.mark.slow
def test_full_size(tmp_path: Path) -> None:
    """REQ-DOG-1..6, REQ-SYS-1, REQ-SYS-2 at 2048x1088, the default sensor."""
    _check(2048, 1088, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize(("W", "H"), [(2048, 64), (128, 2048)])
def test_aspect_extremes(tmp_path: Path, W: int, H: int) -> None:
    """REQ-DOG-1..6, REQ-SYS-1: the widest-and-lowest and narrowest-and-highest legal frames."""
    _check(W, H, tmp_path)
