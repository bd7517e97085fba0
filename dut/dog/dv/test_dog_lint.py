"""dog_pyramid's lint and its size checks (REQ-SYS-1, REQ-SYS-2).

Verilator ``--lint-only -Wall`` is clean at the smallest size, at a size
that is no power of two, at the default 2048x1088 and at the two extremes
of the aspect ratio (each dimension at its largest: 11-bit positions); a
size off the grid of REQ-SYS-1 or out of its range stops elaboration with a
message naming REQ-SYS-1.  The submodules are linted at their unit tests' parameters in
test_dog_blur.py, test_dog_mac.py and test_dog_ring.py.
"""

from __future__ import annotations

import pytest

from siftqual.dut.dv import build
from siftqual.ground import sources as manifest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

TOP = "dog_pyramid"
SRCS = manifest.sources("siftqual:dog:pyramid")
#: The smallest, no power of two, the default, and each dimension at its largest.
LEGAL = [(128, 64), (144, 80), (2048, 1088), (2048, 64), (128, 2048)]
#: Off the grid of 16, below and above the range, in W and in H.
ILLEGAL = [(136, 64, "W 136"), (112, 64, "W 112"), (2064, 64, "W 2064"),
           (128, 72, "H 72"), (128, 48, "H 48"), (128, 2064, "H 2064")]  # fmt: skip


@pytest.mark.parametrize(("w", "h"), LEGAL)
def test_lint(w: int, h: int) -> None:
    """REQ-SYS-1, REQ-SYS-2: Verilator -Wall clean at the legal sizes (the extremes included)."""
    build.lint(TOP, SRCS, {"W": w, "H": h})


@pytest.mark.parametrize(("w", "h", "named"), ILLEGAL)
def test_illegal_size_is_an_error(w: int, h: int, named: str) -> None:
    """REQ-SYS-1: a width or height off the grid of 16 or out of range fails elaboration."""
    with pytest.raises(AssertionError) as e:
        build.lint(TOP, SRCS, {"W": w, "H": h})
    assert "REQ-SYS-1" in str(e.value), str(e.value)
    assert f"{named} is not a multiple of 16" in str(e.value), str(e.value)
