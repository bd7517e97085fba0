"""bayer_demosaic: RGGB demosaic and grey, bit-exact with the model, at one pixel per clock.

REQ-BAYER-1..3, REQ-GREY-1: every output pixel of every frame equals the
model's (``siftqual/model/demosaic.py``) in R, G, B and grey; REQ-SYS-2: every
output pixel is on the ports in the period the cycle model of
``bayer_dv.out_periods`` says (a fixed latency after the input pixel that
completes it; rows H-2 and H-1 at one per clock after the frame's last input
pixel), so back-to-back frames come out without a gap, and frame n is out
before frame n+1's first pixel.  Robustness: an early ``s_sof_i`` abandons
the frame (its output stops, ``err_sof_o`` pulses), a reset in mid-frame
leaves nothing behind, and in both cases the next frame is bit-exact.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from siftqual.dut.bayer.dv import bayer_dv as bdv
from siftqual.dut.bayer.dv.bayer_dv import Frame, Idle, Reset, Stray
from siftqual.dut.dv import build, clock, watchdog
from siftqual.ground import sources as manifest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "bayer_demosaic"
SRCS = manifest.sources("siftqual:bayer:demosaic")
#: The smallest frame of REQ-SYS-1 and a size that is no power of two.
SMALL = ({"W": 128, "H": 64}, {"W": 144, "H": 80})
#: A mid size for the photographs.
MID = {"W": 320, "H": 240}


async def _run(dut, items: list, drain: int | None = None) -> tuple[bdv.Schedule, bdv.Result]:  # noqa: ANN001
    """Schedule ``items``, bound the run by the watchdog, drive it and check every output."""
    p = build.params()
    W, H = p["W"], p["H"]
    sch = bdv.schedule(items, W, H)
    drain = 2 * W + 64 if drain is None else drain
    watchdog.expect(watchdog.bound(len(sch.valid) + drain), f"{len(sch.frames)} frames")
    await clock.start(dut, clock.PULSE, bdv.INPUTS)
    res = await bdv.run(dut, sch, drain)
    counts = bdv.check(sch, res, W, H)
    dut._log.info("output pixels per frame: %s", counts)
    return sch, res


def _wh() -> tuple[int, int]:
    p = build.params()
    return p["W"], p["H"]


@watchdog.test()
async def photos_back_to_back(dut) -> None:  # noqa: ANN001
    """REQ-BAYER-1..3, REQ-GREY-1, REQ-SYS-2: three photographs with no gap in or between them.

    Every pixel is compared; the output is one pixel per clock from the
    first frame's first output to the last frame's last, the latency from a
    frame's first input pixel to its first output pixel is 2*W + 8.
    """
    W, H = _wh()
    frames = [Frame(bdv.photo(n, W, H), n) for n in bdv.PHOTOS[:3]]
    sch, res = await _run(dut, frames)
    per = res.records[:, 0]
    assert len(per) == 3 * W * H
    assert np.all(np.diff(per) == 1), "the output of back-to-back frames has a gap"
    for f in range(3):
        first_in = int(sch.in_periods[f][0, 0])
        first_out = int(res.records[f * W * H, 0])
        assert first_out - first_in == 2 * W + 8, f"frame {f}: latency {first_out - first_in}"
    # Frame n+1's first output right after frame n's last: its eof, then its sof.
    for f in range(2):
        assert res.records[(f + 1) * W * H - 1, 7] == 1 and res.records[(f + 1) * W * H, 5] == 1


@watchdog.test()
async def corners(dut) -> None:  # noqa: ANN001
    """REQ-BAYER-2, REQ-BAYER-3: flat, maximum contrast, impulses on every border, random bytes.

    Back-to-back, so each frame also shows that no value of the previous
    frame leaks into the next (a frame never depends on a previous frame).
    """
    W, H = _wh()
    frames = bdv.corner_frames(W, H, np.random.default_rng(3))
    await _run(dut, frames)


@watchdog.test()
async def random_idle(dut) -> None:  # noqa: ANN001
    """REQ-SYS-2: idle periods between pixels (seeded), long gaps, frames back to back.

    The output of each pixel comes at its fixed latency after the input
    pixel that completes it whatever the gaps, and rows H-2 and H-1 without
    further input; the frames' outputs never overlap.
    """
    W, H = _wh()
    rng = np.random.default_rng(7)
    n = W * H
    items: list = []
    for k, (p_idle, long_every) in enumerate([(0.3, 0), (0.0, 0), (0.6, 500), (0.05, 2000)]):
        m = rng.integers(0, 256, (H, W)).astype(np.uint8)
        items.append(Frame(m, f"random p_idle {p_idle}", bdv.gaps(n, rng, p_idle, long_every)))
        if k == 1:
            items.append(Idle(5 * W + 17))  # a long gap between frames
    # A gap right after the last pixel, and a frame starting while the tail runs.
    items.append(Frame(bdv.photo("coffee", W, H), "coffee", bdv.gaps(n, rng, 0.1)))
    items.append(Frame(bdv.photo("rocket", W, H), "rocket"))
    sch, res = await _run(dut, items)
    ends = [int(res.records[(f + 1) * n - 1, 0]) for f in range(len(sch.frames))]
    starts = [int(res.records[f * n, 0]) for f in range(len(sch.frames))]
    assert all(s > e for e, s in zip(ends, starts[1:], strict=False))


@watchdog.test()
async def early_sof(dut) -> None:  # noqa: ANN001
    """Early ``s_sof_i``: the cut frame's output stops at once, ``err_sof_o`` pulses, next is exact.

    Cuts: at once after a complete frame and right after pixel (2, 2), both
    while the previous frame's last pixels are still in the pipeline (they
    must all come out), in row 0 (nothing output),
    in mid-frame with idle input, one pixel before the end (the tail never
    starts), and two cuts in a row.
    """
    W, H = _wh()
    rng = np.random.default_rng(11)
    ph = [bdv.photo(n, W, H) for n in bdv.PHOTOS]
    rnd = rng.integers(0, 256, (H, W)).astype(np.uint8)
    items = [
        Frame(ph[0], "complete before a cut"),
        Frame(rnd, "cut at its second pixel, in the previous frame's tail", n=2),
        Frame(ph[1], "complete before a cut after (2, 2)"),
        Frame(rnd, "cut after (2, 2)", n=2 * W + 3),
        Frame(ph[1], "after the cut after (2, 2)"),
        Frame(rnd, "cut in row 0", n=W // 2),
        Frame(ph[2], "cut mid-frame", bdv.gaps(W * H, rng, 0.2), n=W * (H // 2) + 37),
        Frame(rnd, "cut one pixel before the end", n=W * H - 1),
        Frame(ph[3], "cut at its first pixel", n=1),
        Frame(ph[4], "clean after the cuts"),
    ]
    _, res = await _run(dut, items)
    assert len(res.err_periods) == 6


@watchdog.test()
async def reset_mid_frame(dut) -> None:  # noqa: ANN001
    """A reset in mid-frame and during rows H-2/H-1: nothing of the old frame after it, next exact.

    After the reset the rest of the interrupted frame arrives without
    ``s_sof_i``: the block drops it (no frame open) and the next frame is
    bit-exact and on time.
    """
    W, H = _wh()
    rng = np.random.default_rng(13)
    ph = [bdv.photo(n, W, H) for n in bdv.PHOTOS[:3]]
    cut = W * (H // 3) + 11
    items = [
        Frame(ph[0], "reset mid-frame", n=cut),
        Reset(3),
        Stray(ph[0].ravel()[cut : cut + 3 * W]),
        Frame(ph[1], "reset during rows H-2, H-1", bdv.gaps(W * H, rng, 0.2)),
        Idle(W + 5),
        Reset(1),
        Frame(ph[2], "clean after the resets"),
    ]
    await _run(dut, items)


@watchdog.test()
async def no_frame_open(dut) -> None:  # noqa: ANN001
    """Pixels without ``s_sof_i`` after reset and after a frame's last pixel are dropped."""
    W, H = _wh()
    rng = np.random.default_rng(17)
    junk = rng.integers(0, 256, 3 * W + 5)
    items = [
        Stray(junk),
        Frame(bdv.photo("astronaut", W, H), "after stray pixels"),
        Stray(junk),
        Frame(rng.integers(0, 256, (H, W)).astype(np.uint8), "random after stray pixels"),
    ]
    await _run(dut, items)


def test_bayer_demosaic_small() -> None:
    """REQ-BAYER-1..3, REQ-BAYER-5, REQ-GREY-1, REQ-SYS-1, REQ-SYS-2 at 128x64 and 144x80."""
    for p in SMALL:
        bdv.prepare_photos(p["W"], p["H"])
        build.run(TOP, SRCS, "test_bayer_demosaic", DV, p, n_tests=6)


def test_bayer_demosaic_mid() -> None:
    """REQ-BAYER-1..3, REQ-BAYER-5, REQ-GREY-1, REQ-SYS-2: photographs back to back at 320x240."""
    bdv.prepare_photos(MID["W"], MID["H"])
    build.run(TOP, SRCS, "test_bayer_demosaic", DV, MID, testcase="photos_back_to_back", n_tests=1)


def test_lint() -> None:
    """Verilator -Wall clean: the smallest, odd, mid, 2048x1088 and largest sizes (REQ-SYS-1)."""
    for p in [*SMALL, {"W": 2048, "H": 1088}, {"W": 2048, "H": 2048}, MID]:
        build.lint(TOP, SRCS, p)


def test_illegal_size_is_an_error() -> None:
    """REQ-SYS-1: a size off the grid or out of range fails elaboration."""
    for p in [{"W": 136, "H": 64}, {"W": 112, "H": 64}, {"W": 2064, "H": 64}, {"W": 128, "H": 72},
              {"W": 128, "H": 48}, {"W": 128, "H": 2064}]:  # fmt: skip
        try:
            build.lint(TOP, SRCS, p)
        except AssertionError as e:
            assert "REQ-SYS-1" in str(e), str(e)
        else:
            raise AssertionError(f"{p} elaborated")
