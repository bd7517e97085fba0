"""bayer_border: the border columns and the frame flags (REQ-BAYER-3, REQ-SYS-2).

Rows of W-2 interior values with random gaps (the two idle cycles a row
needs kept, sometimes exactly) go in; each row comes out as W pixels,
column 0 a copy of column 1 and column W-1 of column W-2, at the cycles of
the block's contract: column 0 one clock after S(1), column k two after
S(k), column W-1 three after S(W-2), with sof, eol, eof and the tail flag.
A kill drops every pixel of a row that is not a tail's and not yet out,
and none of a tail's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.ground import sources as manifest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "bayer_border"
SRCS = manifest.sources("siftqual:bayer:demosaic")
PARAMS = {"W": 128}
INPUTS = ("s_valid_i", "s_rgb_i", "s_k_i", "s_first_i", "s_last_i", "s_tail_i", "kill_i")
ROWS = 60


def _stimulus(W: int, rng: np.random.Generator) -> tuple[dict[int, tuple], set[int], list]:
    """Per-period S inputs, the kill periods, and the expected output pixels.

    An output pixel is (period, rgb, sof, eol, eof, tail).  A row starts when
    the contract allows (S(1) three clocks after the previous S(W-2), or one
    after a kill), sometimes exactly then; a non-tail row may be killed
    anywhere up to its last output (its S stops there, as the abandoned
    frame's input does); a kill may also come while a tail row is out.
    """
    s_in: dict[int, tuple] = {}
    kills: set[int] = set()
    out: list[tuple[int, ...]] = []
    free = 4  # the first period the next row's S(1) may take
    for row in range(ROWS):
        first, last, tail = int(row % 7 == 0), int(row % 7 == 6), int(rng.random() < 0.3)
        mode = row % 4  # 0: tight and gapless, 1: gapless, 2 and 3: random gaps
        t = free + (0 if mode == 0 else int(rng.integers(0, 40)))
        vals = rng.integers(0, 1 << 24, W - 2).tolist()
        per = []
        for _ in range(W - 2):
            per.append(t)
            t += 1 + (0 if mode < 2 else int(rng.geometric(0.6) - 1))
        cols = [per[0] + 1, *(p + 2 for p in per), per[-1] + 3]
        pix = [vals[0], *vals, vals[-1]]
        cut = None
        if not tail and rng.random() < 0.3:
            cut = int(rng.integers(per[0], cols[-1] + 1))
            kills.add(cut)
        elif tail and rng.random() < 0.5:  # before the next row may start
            kills.add(int(rng.integers(per[0], cols[-1])))
        for k, p in enumerate(per, start=1):
            if cut is None or p <= cut:
                s_in[p] = (vals[k - 1], k, first, last, tail)
        for c, (p, v) in enumerate(zip(cols, pix, strict=True)):
            if cut is None or p <= cut:
                eol = int(c == W - 1)
                out.append((p, v, int(first and c == 0), eol, int(last and eol), tail))
        free = per[-1] + 3 if cut is None else min(cut + 1, per[-1] + 3)
    return s_in, kills, out


@watchdog.test()
async def rows_and_kills(dut) -> None:  # noqa: ANN001
    """REQ-BAYER-3: columns 0 and W-1 copied, every pixel on its cycle; kill as specified."""
    W = build.params()["W"]
    rng = np.random.default_rng(29)
    s_in, kills, exp = _stimulus(W, rng)
    end = max(p for p, *_ in exp) + 8
    watchdog.expect(watchdog.bound(end), f"{ROWS} rows")
    await clock.start(dut, clock.PULSE, INPUTS)
    outs = (dut.o_rgb_o, dut.o_sof_o, dut.o_eol_o, dut.o_eof_o, dut.o_tail_o)
    got = []
    for p in range(end):
        await FallingEdge(dut.clk_i)
        if int(dut.o_valid_o.value):
            got.append((p, *(int(o.value) for o in outs)))
        if p in s_in:
            v, k, first, last, tail = s_in[p]
            dut.s_valid_i.value, dut.s_rgb_i.value, dut.s_k_i.value = 1, v, k
            dut.s_first_i.value, dut.s_last_i.value, dut.s_tail_i.value = first, last, tail
        else:
            dut.s_valid_i.value = 0
        dut.kill_i.value = int(p in kills)
    for i, (g, e) in enumerate(zip(got, exp, strict=False)):
        assert g == e, f"output pixel {i} (period, rgb, sof, eol, eof, tail): got {g}, expected {e}"
    assert len(got) == len(exp), f"{len(got)} output pixels, expected {len(exp)}"
    assert len(exp) < W * ROWS and len(kills) > 5 and any(e[5] for e in exp)


def test_bayer_border() -> None:
    """REQ-BAYER-3: the border columns at the smallest width."""
    build.run(TOP, SRCS, "test_bayer_border", DV, PARAMS, n_tests=1)


def test_lint() -> None:
    """Verilator -Wall clean at the smallest, an odd and the largest width."""
    for w in (128, 144, 2048):
        build.lint(TOP, SRCS, {"W": w})
