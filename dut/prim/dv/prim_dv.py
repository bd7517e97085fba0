"""What the primitive tests (dut/prim/dv) share: their sources and their builder.

The primitives' internals (the three TMR copies, the RAM array under the
ECC wrapper) are opened to VPI by the DV library's control file on every
build (``build.run(..., internals=True)``), so a test can strike a copy or a
stored bit the way an upset would.
"""

from __future__ import annotations

from pathlib import Path

from siftqual.dut.dv import build
from siftqual.ground import sources as manifest

DV = Path(__file__).resolve().parent


def sources(*_modules: str) -> list[Path]:
    """The primitives' files in compile order (dut/prim/prim.core); the build's
    toplevel picks its module."""
    return manifest.sources("siftqual:prim:all")


def run(toplevel: str, srcs: list[Path], test_module: str, parameters: dict[str, int]) -> None:
    """Build ``toplevel`` with its internals open and run ``test_module``'s cocotb tests."""
    build.run(toplevel, srcs, test_module, DV, parameters, internals=True)
