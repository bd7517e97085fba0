"""bayer_interp: one interior pixel from its 3x3 window (REQ-BAYER-1, REQ-BAYER-2).

Windows cut from 4x4 mosaics, whose four interior pixels are the four sites
(B, G on a B row, G on an R row, R): the module's R, G, B equal the model's
(``demosaic_rggb``) at that pixel.  Random bytes cover the rounding residues;
the extremes (0 and 255 everywhere, and 255 against 0 on every neighbour
class) cover the carries of the sums.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from cocotb.triggers import Timer

from siftqual.dut.dv import build, watchdog
from siftqual.ground import sources as manifest
from siftqual.model.demosaic import demosaic_rggb

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "bayer_interp"
SRCS = manifest.sources("siftqual:bayer:demosaic")
N_RANDOM = 2500


def _row(v: np.ndarray) -> int:
    """Three bytes west..east as the packed [2:0][7:0] port ([0] west)."""
    return int(v[0]) | int(v[1]) << 8 | int(v[2]) << 16


def _mosaics() -> list[np.ndarray]:
    rng = np.random.default_rng(19)
    out = [np.zeros((4, 4), np.uint8), np.full((4, 4), 255, np.uint8)]
    y, x = np.mgrid[0:4, 0:4]
    # 255 on one site class against 0, and the inverse: every neighbour class high alone.
    for py, px in ((0, 0), (0, 1), (1, 0), (1, 1)):
        m = (((y % 2) == py) & ((x % 2) == px)).astype(np.uint8) * 255
        out += [m, 255 - m]
    out += [((x + y) % 2 * 255).astype(np.uint8), ((x + y + 1) % 2 * 255).astype(np.uint8)]
    out += list(rng.integers(0, 256, (N_RANDOM, 4, 4), dtype=np.uint8))
    # Near the top: sums of four values around 1020 (the widest the adders get).
    out += list(rng.integers(250, 256, (200, 4, 4), dtype=np.uint8))
    return out


@watchdog.test(cycles=watchdog.bound(4 * (N_RANDOM + 220)))
async def windows_match_the_model(dut) -> None:  # noqa: ANN001
    """REQ-BAYER-2: each site's R, G, B from its window equal the model's, bit for bit."""
    n = 0
    for m in _mosaics():
        rgb = demosaic_rggb(m)
        for r in (1, 2):
            for c in (1, 2):
                w = m[r - 1 : r + 2, c - 1 : c + 2]
                dut.n_i.value, dut.m_i.value, dut.s_i.value = _row(w[0]), _row(w[1]), _row(w[2])
                dut.odd_row_i.value, dut.odd_col_i.value = r & 1, c & 1
                await Timer(1, unit="ns")
                got = (int(dut.r_o.value), int(dut.g_o.value), int(dut.b_o.value))
                exp = tuple(int(v) for v in rgb[r, c])
                assert got == exp, f"site ({r}, {c}) of {m.tolist()}: RGB {got}, model {exp}"
                n += 1
    assert n == 4 * len(_mosaics())


def test_bayer_interp() -> None:
    """REQ-BAYER-1, REQ-BAYER-2: the interpolation table on every site."""
    build.run(TOP, SRCS, "test_bayer_interp", DV, n_tests=1)


def test_lint() -> None:
    """Verilator -Wall clean."""
    build.lint(TOP, SRCS)
