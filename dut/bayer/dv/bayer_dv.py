"""bayer_demosaic's bench: stimulus, the model's expectation, the cycle model, the checks.

REQ-BAYER-1..3, REQ-GREY-1: every output pixel is compared with the model
(``siftqual.model.demosaic``); REQ-SYS-2: every output pixel's clock
period is compared with the block's cycle model (:func:`out_periods`,
dut/bayer/README.md), which also fixes the latency and shows that the output
of back-to-back frames is one pixel per clock without a gap.

The bench is lockstep: one coroutine, one iteration per clock period; at the
falling edge of period ``p`` it samples the outputs of period ``p`` and drives
the inputs of period ``p`` (sampled at the next rising edge).  A stimulus is
a list of items (:class:`Frame`, and the pixel bench's ``Idle``, ``Reset`` and
``Stray``, dut/dv/pixel_bench.py) turned into per-period input lists by
:func:`schedule`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from cocotb.triggers import FallingEdge

from siftqual.camera.capture import builtin_image
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.dv import diff
from siftqual.dut.dv.pixel_bench import INPUTS as INPUTS
from siftqual.dut.dv.pixel_bench import Idle, LaneDriver, Lanes, PhotoCache, Reset, Stray
from siftqual.dut.dv.pixel_bench import gaps as gaps
from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey

#: Cycle model (README "Timing"): output (j, 0) is on the ports this many
#: periods after input (j+2, 2), output (j, k) for 1 <= k <= W-2 one more
#: after input (j+2, k+1), (j, W-1) two more after input (j+2, W-1); rows
#: H-2 and H-1 follow the frame's last input pixel at one pixel per period.
LAT_COL0 = 6
#: Output fields of a record, after its period.
FIELDS = ("r", "g", "b", "grey", "sof", "eol", "eof")


@dataclass
class Frame:
    """One frame: ``n`` pixels of ``mosaic`` (None: all), ``gaps[i]`` idle periods before pixel i.

    A frame with ``n < W*H`` is cut by the next item: a frame (early
    ``s_sof_i``) or a reset.
    """

    mosaic: np.ndarray
    label: str
    gaps: np.ndarray | None = None
    n: int | None = None


@dataclass
class Schedule(Lanes):
    """Per-period inputs and, per frame, its input periods and where it was cut."""

    frames: list[Frame]
    in_periods: list[np.ndarray]  #: (H, W) float, inf for a pixel not sent
    cut: list[float]  #: outputs after this period are not due (inf: none)
    err_periods: list[int]  #: periods in which err_sof_o is due


def schedule(items: list[Any], W: int, H: int, lead: int = 2) -> Schedule:
    """The per-period inputs of ``items``, after ``lead`` idle periods."""
    sch = Schedule(*Lanes.lead(lead), [], [], [], [])
    open_frame: int | None = None  # a frame cut short that the next item ends
    for it in items:
        if isinstance(it, Frame):
            n = W * H if it.n is None else it.n
            idle = np.zeros(n, np.int64) if it.gaps is None else np.asarray(it.gaps)[:n]
            per = sch.periods_of(idle)
            if open_frame is not None:
                sch.cut[open_frame] = float(per[0])
                sch.err_periods.append(int(per[0]) + 1)
            sch.frame(per, it.mosaic.ravel()[:n].tolist())
            full = np.full(W * H, np.inf)
            full[:n] = per
            sch.frames.append(it)
            sch.in_periods.append(full.reshape(H, W))
            sch.cut.append(np.inf)
            open_frame = len(sch.frames) - 1 if n < W * H else None
        elif isinstance(it, Idle):
            sch.pad(it.periods)
        elif isinstance(it, Reset):
            at = len(sch.valid)
            for f in range(len(sch.frames)):  # outputs of period `at` are sampled before it
                sch.cut[f] = min(sch.cut[f], float(at))
            sch.pad(it.periods, rst=0)
            open_frame = None
        elif isinstance(it, Stray):
            sch.stray(it.data)
        else:
            raise TypeError(f"unknown stimulus item {it!r}")
    return sch


def out_periods(inp: np.ndarray) -> np.ndarray:
    """(H, W) input periods (inf: not sent) to the periods of the output pixels (README)."""
    H, W = inp.shape
    out = np.full((H, W), np.inf)
    out[: H - 2, 0] = inp[2:, 2] + LAT_COL0
    out[: H - 2, 1 : W - 1] = inp[2:, 2:] + LAT_COL0 + 1
    out[: H - 2, W - 1] = inp[2:, W - 1] + LAT_COL0 + 2
    last = inp[H - 1, W - 1]
    out[H - 2] = last + LAT_COL0 + 3 + np.arange(W)
    out[H - 1] = last + LAT_COL0 + 3 + W + np.arange(W)
    return out


def expected(frame: Frame) -> np.ndarray:
    """(H, W, 4) uint8: the model's R, G, B and grey of the frame's whole mosaic."""
    rgb = demosaic_rggb(frame.mosaic)
    return np.concatenate([rgb, rgb_to_grey(rgb)[..., None]], axis=2)


@dataclass
class Result:
    """What the outputs showed: one record (period, r, g, b, grey, sof, eol, eof) per pixel."""

    records: np.ndarray
    err_periods: list[int] = field(default_factory=list)


async def run(dut: Any, sch: Schedule, drain: int) -> Result:
    """Drive ``sch`` and ``drain`` idle periods after it; every output pixel recorded."""
    clk = dut.clk_i
    mv, err = dut.m_valid_o, dut.err_sof_o
    outs = (dut.m_r_o, dut.m_g_o, dut.m_b_o, dut.m_grey_o, dut.m_sof_o, dut.m_eol_o, dut.m_eof_o)
    recs: list[tuple[int, ...]] = []
    # Reads through the GPI handle as an int: the public ``.value`` builds a
    # LogicArray from a binary string on every read, which makes the loop
    # three times slower (the block's ports are two-state in Verilator).
    mvh, errh = mv._handle, err._handle
    outh = [o._handle for o in outs]
    errs: list[int] = []
    driver = LaneDriver(dut, sch)
    for p in range(len(sch.valid) + drain):
        await FallingEdge(clk)
        if mvh.get_signal_val_long():
            recs.append((p, *(o.get_signal_val_long() for o in outh)))
        if errh.get_signal_val_long():
            errs.append(p)
        driver.drive(p)
    return Result(np.array(recs, dtype=np.int64).reshape(-1, 1 + len(FIELDS)), errs)


def check(sch: Schedule, res: Result, W: int, H: int) -> list[int]:
    """:func:`check_frames` on a schedule's frames, and ``err_sof_o`` in the periods due."""
    counts = check_frames(sch.frames, sch.in_periods, sch.cut, res.records, W, H)
    assert res.err_periods == sch.err_periods, (
        f"err_sof_o in periods {res.err_periods[:8]}, due in {sch.err_periods[:8]}"
    )
    return counts


def check_frames(
    frames: list[Frame],
    in_periods: list[np.ndarray],
    cuts: list[float],
    records: np.ndarray,
    W: int,
    H: int,
) -> list[int]:
    """Every due output pixel with the model's value, flags and period; nothing else.

    The outputs of frame f are those of its cycle model due by its cut (a
    raster prefix; all W*H for a frame neither cut nor reset).  Returns the
    number of output pixels of each frame.  A difference names the frame,
    the row, the column and the channel.
    """
    pos, counts = 0, []
    for f, (fr, inp, cut) in enumerate(zip(frames, in_periods, cuts, strict=True)):
        flat = out_periods(inp).ravel()
        assert np.all(np.diff(flat[np.isfinite(flat)]) > 0), "cycle model not in raster order"
        n = int(np.count_nonzero(flat <= cut))
        assert np.all(flat[:n] <= cut), f"frame {f}: the due outputs are not a raster prefix"
        got = records[pos : pos + n]
        what = f"frame {f} ({fr.label})"
        assert len(got) == n, f"{what}: {len(got)} output pixels, {n} due ({W}x{H})"
        idx = np.arange(n)
        flags = np.stack([idx == 0, idx % W == W - 1, idx == W * H - 1], axis=1)
        for name, exp, cols in (
            ("r/g/b/grey", expected(fr).reshape(-1, 4)[:n], slice(1, 5)),
            ("sof/eol/eof", flags, slice(5, 8)),
            ("output period", flat[:n, None], slice(0, 1)),
        ):
            # Both padded with -1 past the due prefix, so the report names (row, col).
            e = np.full((H * W, exp.shape[1]), -1, np.int64)
            a = e.copy()
            e[:n], a[:n] = exp, got[:, cols]
            msg = diff.arrays(
                e.reshape(H, W, -1), a.reshape(H, W, -1), f"{what} [row, col, {name}]"
            )
            assert msg is None, msg
        pos += n
        counts.append(n)
    assert pos == len(records), (
        f"{len(records) - pos} output pixels beyond the frames', first {records[pos].tolist()}"
    )
    return counts


# ---- Images ---------------------------------------------------------------

#: Real photographs (scikit-image, bundled): colour, texture, large flat areas.
PHOTOS = ("astronaut", "coffee", "motorcycle_left", "chelsea", "rocket")


def _photo(name: str, W: int, H: int) -> np.ndarray:
    return mosaic_rggb(fit_image(builtin_image(name), W, H))


#: The mosaics of :data:`PHOTOS`, prepared once per size on the pytest side.
_CACHE = PhotoCache("bayer_dv", PHOTOS, _photo)


def photos_file(W: int, H: int) -> Path:
    """Where :func:`prepare_photos` keeps the mosaics of :data:`PHOTOS` at W x H."""
    return _CACHE.file(W, H)


def prepare_photos(W: int, H: int) -> None:
    """Fit and mosaic :data:`PHOTOS` once, on the pytest side.

    Decoding the pictures inside the simulator's embedded interpreter takes
    ten times as long as in pytest's; the cocotb side reads this file.
    """
    _CACHE.prepare(W, H)


def photo(name: str, W: int, H: int) -> np.ndarray:
    """The RGGB mosaic of photograph ``name`` fitted to W x H (REQ-CAM-1, REQ-CAM-2)."""
    return _CACHE.photo(name, W, H)


def corner_frames(W: int, H: int, rng: np.random.Generator) -> list[Frame]:
    """Flat, maximum-contrast, impulse, border-line and random mosaics (REQ-BAYER-2, -3)."""
    y, x = np.mgrid[0:H, 0:W]
    out: list[Frame] = []

    def add(m: np.ndarray, label: str) -> None:
        out.append(Frame(np.asarray(m, np.uint8), label))

    add(np.zeros((H, W)), "flat 0")
    add(np.full((H, W), 255), "flat 255")
    for name, (py, px) in {"R": (0, 0), "Gr": (0, 1), "Gb": (1, 0), "B": (1, 1)}.items():
        add(((y % 2 == py) & (x % 2 == px)) * 255, f"255 on {name} sites only")
    add(((x + y) % 2 == 0) * 255, "checker in phase (R, B 255)")
    add(((x + y) % 2 == 1) * 255, "checker in phase (G 255)")
    add(((x // 2 + y // 2) % 2) * 255, "2x2 checker against the phase")
    add((((x + 1) // 2 + (y + 1) // 2) % 2) * 255, "2x2 checker shifted by one")
    add((x % 2) * 255, "columns alternating")
    add((y % 2) * 255, "rows alternating")
    spots = [(0, 0), (0, W - 1), (H - 1, 0), (H - 1, W - 1), (0, W // 2), (H // 2, 0),
             (H - 1, W // 2 + 7), (H // 2 + 5, W - 1), (1, 1), (H - 2, W - 2), (1, W - 2),
             (H - 2, 1), (0, 5), (5, 0), (1, 9), (9, 1), (H // 2, W // 2)]  # fmt: skip
    imp = np.zeros((H, W))
    for r, c in spots:
        imp[r, c] = 255
    add(imp, "impulses 255 on 0 at corners and edges")
    add(255 - imp, "impulses 0 on 255 at corners and edges")
    lines = rng.integers(0, 256, (H, W))
    for r, v in zip((0, 1, H - 2, H - 1), (20, 250, 0, 180), strict=True):
        lines[r] = v
    for c, v in zip((0, 1, W - 2, W - 1), (90, 255, 5, 140), strict=True):
        lines[:, c] = v
    add(lines, "rows 0/1/H-2/H-1 and columns 0/1/W-2/W-1 distinct")
    add((x * 7 + y * 13) % 256, "diagonal ramp")
    for k in range(2):
        add(rng.integers(0, 256, (H, W)), f"random bytes {k}")
    return out
