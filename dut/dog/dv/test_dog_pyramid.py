"""dog_pyramid: every Gaussian and DoG layer of every octave, bit-exact with the model.

REQ-DOG-1..6: all 24 layer streams (G[k][0..5], D[k][0..4] with G[k][1..5],
row and column of each value) against ``build_pyramid``, value by value, at
the smallest legal size 128x64 and at 144x80 (no power of two): flat,
maximum contrast, impulses at the corners and on every kernel's clamped
border rows and columns of every octave, random bytes and photographs.
REQ-SYS-2: back-to-back frames without a gap come out back to back, every
value of a stream at a fixed latency from its frame's first pixel; random
idle cycles and long gaps change nothing but the timing.  Robustness: an
early ``s_sof_i`` abandons a frame (never a complete frame of any layer,
``err_sof_o`` once), a reset in mid-frame or in the tail after the last
pixel, pixels outside a frame; the next frame is bit-exact each time.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from siftqual.dut.dog.dv import dog_check as dck
from siftqual.dut.dog.dv import dog_dv as ddv
from siftqual.dut.dog.dv.dog_dv import Frame, Idle, Reset, Stray
from siftqual.dut.dv import build, clock, watchdog
from siftqual.ground import sources as manifest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "dog_pyramid"
SRCS = manifest.sources("siftqual:dog:pyramid")
#: The smallest frame of REQ-SYS-1 and a size that is no power of two.
SMALL = ({"W": 128, "H": 64}, {"W": 144, "H": 80})
#: The cocotb tests, in file order (the first runs at both sizes in every suite).
TESTS = ("patterns_back_to_back", "random_idle", "early_sof", "reset_mid_frame", "no_frame_open")
#: Periods without a valid that end a run: the pipeline never pauses this long mid-frame.
QUIET_ROWS = 4


def _wh() -> tuple[int, int]:
    p = build.params()
    return p["W"], p["H"]


async def _run(dut: Any, items: list[Any]) -> tuple[ddv.Schedule, dck.Checked]:
    """Schedule ``items``, bound the run by the watchdog, drive it and check every stream."""
    W, H = _wh()
    sch = ddv.schedule(items, W, H)
    quiet = QUIET_ROWS * W + 200
    # The deepest stream, G[3][5], ends some 21 rows of octave 0 after the last pixel.
    drain = 40 * W + quiet
    watchdog.expect(watchdog.bound(len(sch.valid) + drain), f"{len(sch.sent)} frames")
    await clock.start(dut, clock.PULSE, ddv.INPUTS)
    raw = await ddv.run(dut, sch, quiet)
    res = dck.check(sch, raw, W, H)
    dut._log.info(
        "%d periods, values per stream %s",
        raw.end,
        {s: len(v.period) for s, v in res.streams.items() if s[1] == 5},
    )
    return sch, res


@watchdog.test()
async def patterns_back_to_back(dut) -> None:  # noqa: ANN001
    """REQ-DOG-1..6, REQ-SYS-2: patterns and a photograph back to back, no gap; fixed latency.

    Flat 0 and 255, checkerboards and stripes of 0/255, impulses at the four
    corners and on the first and last 7 rows and columns of each octave,
    random bytes, a photograph.  Every stream's frame n+1 starts after its
    frame n ends, and every value is out at the same offset from its frame's
    first pixel in every frame.
    """
    W, H = _wh()
    frames = [*ddv.pattern_frames(W, H, np.random.default_rng(3))]
    frames.append(Frame(ddv.photo("astronaut", W, H), "astronaut"))
    sch, res = await _run(dut, frames)
    lat = dck.latencies(sch, res, list(range(len(frames))))
    dut._log.info("latency to the first value per stream: %s", lat)


@watchdog.test()
async def random_idle(dut) -> None:  # noqa: ANN001
    """REQ-DOG-1..6, REQ-SYS-2: 30 % idle cycles, a long frame gap, idle bursts, then no gap.

    Idle input changes only the timing: every value exact, and in every
    stream each frame's output after the previous frame's.
    """
    W, H = _wh()
    rng = np.random.default_rng(7)
    n = W * H
    items = [
        Frame(
            rng.integers(0, 256, (H, W)).astype(np.uint8),
            "random, 30 % idle",
            ddv.gaps(n, rng, 0.3),
        ),
        Frame(ddv.photo("coffee", W, H), "coffee, 30 % idle", ddv.gaps(n, rng, 0.3)),
        Idle(40 * W),  # longer than the deepest latency: the pipeline runs empty
        Frame(ddv.photo("chelsea", W, H), "chelsea, idle bursts", ddv.gaps(n, rng, 0.05, 800)),
        Frame(ddv.photo("rocket", W, H), "rocket, no gap after idle frames"),
    ]
    _, res = await _run(dut, items)
    dck.no_overlap(res)


@watchdog.test()
async def early_sof(dut) -> None:  # noqa: ANN001
    """REQ-DOG-1..6 robustness: an early ``s_sof_i`` abandons a frame; the next one is exact.

    Cuts at a frame's second pixel (in the previous frame's tail, which
    must complete), in row 0, a few pixels into row 3 (the first values in
    flight), in mid-frame with idle input, one pixel before the end, at the
    first pixel.  An abandoned frame delivers no complete frame of any layer,
    of G[0][0] exactly the values computed before the cut (a raster prefix
    equal to the model's), ``err_sof_o`` pulses once per cut.
    """
    W, H = _wh()
    rng = np.random.default_rng(11)
    n = W * H
    ph = [ddv.photo(name, W, H) for name in ddv.PHOTOS]
    rnd = rng.integers(0, 256, (H, W)).astype(np.uint8)
    r = ddv.R_INIT
    items = [
        Frame(ph[0], "complete, cut in its tail"),
        Frame(rnd, "cut at its second pixel", n=2),
        Frame(ph[1], "complete after a cut in the tail"),
        Frame(rnd, "cut 5 pixels into row 3", n=r * W + 5),
        Frame(ph[2], "complete after the cut in row 3"),
        Frame(rnd, "cut in row 0", n=W // 2),
        Frame(ph[3], "cut mid-frame, idle input", ddv.gaps(n, rng, 0.2), n=W * (H // 2) + 37),
        Frame(ph[4], "complete after the cut mid-frame"),
        Frame(rnd, "cut one pixel before its end", n=n - 1),
        Frame(ph[1], "cut at its first pixel", n=1),
        Frame(ph[0], "clean after the cuts"),
    ]
    sch, res = await _run(dut, items)
    assert len(sch.err_periods) == 6
    for f, s in enumerate(sch.sent):
        got = res.segs[(0, 0)].get(f)
        if s.kind in (ddv.CUT, ddv.SILENT):
            want = dck.init_prefix(s.n, W)
            assert (got.n if got else 0) == want, (
                f"frame {f} ({s.frame.label}): G[0][0] {got}, {want} due"
            )


@watchdog.test()
async def reset_mid_frame(dut) -> None:  # noqa: ANN001
    """REQ-DOG-1..6 robustness: resets in mid-frame and after a frame's last pixel; next exact.

    A reset in mid-frame, the rest of that frame then arriving without
    ``s_sof_i`` (dropped); a reset W + 5 periods after a frame's last pixel
    (K_init's bottom rows running) and one 20.5 rows after it (octave 3's
    last layers coming out: at 128x64 and 144x80 G[3][5] is out from 20.2
    and 19.8 rows after the last pixel to 21.2 and 21.0).  What came out
    before a reset is a raster prefix equal to the model's, nothing of it
    after; the last frame is exact.
    """
    W, H = _wh()
    rng = np.random.default_rng(13)
    ph = [ddv.photo(name, W, H) for name in ddv.PHOTOS[:4]]
    cut = W * (H // 3) + 11
    items = [
        Frame(ph[0], "reset mid-frame", n=cut),
        Reset(3),
        Stray(ph[0].ravel()[cut : cut + 3 * W]),
        Frame(ph[1], "reset in K_init's bottom rows", ddv.gaps(W * H, rng, 0.2)),
        Idle(W + 5),
        Reset(1),
        Frame(ph[2], "reset in octave 3's last rows"),
        Idle(20 * W + W // 2),
        Reset(2),
        Frame(ph[3], "clean after the resets"),
    ]
    _, res = await _run(dut, items)
    # Each reset cut what it was aimed at (a stream between its first and last value).
    for f, streams in ((0, [(0, 0)]), (1, [(0, 0)]), (2, [(3, i) for i in range(6)])):
        cut_streams = [
            s
            for s in streams
            if 0 < res.segs[s].get(f, dck.Segment(0, 0, 0, 0)).n < (W >> s[0]) * (H >> s[0])
        ]
        assert cut_streams, f"frame {f}: the reset cut none of {streams}"


@watchdog.test()
async def no_frame_open(dut) -> None:  # noqa: ANN001
    """REQ-DOG-1..6 robustness: pixels without ``s_sof_i`` outside a frame are dropped.

    After reset, right after a frame's last pixel (its tail running) and
    after the last frame: nothing comes of them, the frames are exact.
    """
    W, H = _wh()
    rng = np.random.default_rng(17)
    junk = rng.integers(0, 256, 3 * W + 5)
    items = [
        Stray(junk),
        Frame(ddv.photo("astronaut", W, H), "after stray pixels"),
        Stray(junk),
        Frame(rng.integers(0, 256, (H, W)).astype(np.uint8), "random after stray pixels"),
        Stray(junk),
    ]
    await _run(dut, items)


def test_dog_pyramid_small() -> None:
    """REQ-DOG-1..6, REQ-SYS-1, REQ-SYS-2: every test at 128x64, the smallest legal size."""
    p128 = SMALL[0]
    ddv.prepare_photos(p128["W"], p128["H"])
    build.run(TOP, SRCS, "test_dog_pyramid", DV, p128, n_tests=len(TESTS))


@pytest.mark.slow  # a second build: the nightly set
def test_dog_pyramid_144x80_robustness() -> None:
    """REQ-DOG-1..6, REQ-SYS-2: every test at 144x80 too (widths and heights not powers of two)."""
    p = SMALL[1]
    ddv.prepare_photos(p["W"], p["H"])
    build.run(TOP, SRCS, "test_dog_pyramid", DV, p, n_tests=len(TESTS))
