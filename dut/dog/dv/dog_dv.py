"""dog_pyramid's cocotb bench: the stimulus, the monitor of the 24 layer streams, the images.

REQ-DOG-1..5, REQ-SYS-2.  The bench is the pixel bench of dut/dv/pixel_bench.py,
as bayer_demosaic's: at the falling edge of period ``p`` it samples the
outputs of period ``p`` and drives the inputs of period ``p``.  A stimulus is a
list of items (:class:`Frame`, and the pixel bench's ``Idle``, ``Reset`` and
``Stray``) turned into per-period inputs by :func:`schedule`, which also classifies every frame:
complete, abandoned by an early ``s_sof_i`` (cut, or silent when cut within
its first ``R_INIT`` rows: nothing was computed) or the last before a reset.
The monitor (:func:`run`) works at transaction level: it reads the packed
``m_valid_o`` once per period and the four data vectors only in a period
where a valid is set; dog_check.py decodes and checks the records.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from cocotb.triggers import FallingEdge

from siftqual.dut.dv.pixel_bench import INPUTS as INPUTS
from siftqual.dut.dv.pixel_bench import Idle, LaneDriver, Lanes, PhotoCache, Reset, Stray
from siftqual.dut.dv.pixel_bench import gaps as gaps

N_OCT, N_GAUSS = 4, 6
STREAMS = [(k, i) for k in range(N_OCT) for i in range(N_GAUSS)]
GW, DW = 12, 13
#: K_init's radius: a frame cut within its first R_INIT rows computes nothing.
R_INIT = 3
#: Frame kinds (the module docstring; dog_check.assign says what each may deliver).
COMPLETE, CUT, SILENT, RESET = "complete", "cut", "silent", "reset"


@dataclass
class Frame:
    """A grey frame: ``n`` pixels of ``grey`` (None: all), ``gaps[j]`` idle periods before j."""

    grey: np.ndarray
    label: str
    gaps: np.ndarray | None = None
    n: int | None = None


@dataclass
class Sent:
    """One frame as scheduled."""

    frame: Frame
    n: int  #: pixels sent
    first: int  #: period of its first pixel
    last: int  #: period of its last pixel
    epoch: int  #: resets before it
    kind: str = COMPLETE
    gapless: bool = True


@dataclass
class Schedule(Lanes):
    """Per-period inputs, the frames sent, the reset periods, the periods err_sof_o is due."""

    sent: list[Sent]
    resets: list[int]  #: the last period sampled before each reset
    err_periods: list[int]


def schedule(
    items: list[Any], W: int, H: int, lead: int = 2, settle: int | None = None
) -> Schedule:
    """The per-period inputs of ``items`` after ``lead`` idle periods, every frame classified.

    A reset may cut only the last frame before it: an earlier frame of the
    same epoch must have had ``settle`` periods after its last pixel (its
    output is out by then), or the segments could not be assigned.
    """
    settle = 32 * W + 1000 if settle is None else settle
    sch = Schedule(*Lanes.lead(lead), [], [], [])
    open_frame: Sent | None = None  # its last pixel has not come
    for it in items:
        if isinstance(it, Frame):
            n = W * H if it.n is None else it.n
            idle = np.zeros(n, np.int64) if it.gaps is None else np.asarray(it.gaps)[:n]
            per = sch.periods_of(idle)
            if open_frame is not None:
                open_frame.kind = SILENT if open_frame.n <= R_INIT * W else CUT
                sch.err_periods.append(int(per[0]) + 1)
            sch.frame(per, it.grey.ravel()[:n].tolist())
            s = Sent(it, n, int(per[0]), int(per[-1]), len(sch.resets), gapless=not idle.any())
            sch.sent.append(s)
            open_frame = s if n < W * H else None
        elif isinstance(it, Idle):
            sch.pad(it.periods)
        elif isinstance(it, Reset):
            at = len(sch.valid)
            epoch = [s for s in sch.sent if s.epoch == len(sch.resets)]
            if epoch and epoch[-1].kind == COMPLETE:
                epoch[-1].kind = RESET
            for s in epoch[:-1]:
                if s.kind in (COMPLETE, CUT) and at - s.last < settle:
                    raise ValueError(f"{s.frame.label}: its output may be cut by the reset")
            sch.resets.append(at)
            sch.pad(it.periods, rst=0)
            open_frame = None
        elif isinstance(it, Stray):
            if open_frame is not None:
                raise ValueError("stray pixels while a frame is open would be its pixels")
            sch.stray(it.data)
        else:
            raise TypeError(f"unknown stimulus item {it!r}")
    if open_frame is not None:
        open_frame.kind = SILENT if open_frame.n <= R_INIT * W else CUT
    for a, b in itertools.pairwise(sch.sent):
        if a.epoch == b.epoch and a.kind in (CUT, RESET) and b.kind in (CUT, RESET):
            raise ValueError(f"{a.frame.label}, {b.frame.label}: two cut frames in a row")
    return sch


@dataclass
class Raw:
    """What the monitor read: per period with a valid set, the packed ports as read."""

    periods: list[int] = field(default_factory=list)
    valid: list[int] = field(default_factory=list)
    gauss: list[str] = field(default_factory=list)
    dog: list[str] = field(default_factory=list)
    row: list[str] = field(default_factory=list)
    col: list[str] = field(default_factory=list)
    err_periods: list[int] = field(default_factory=list)
    end: int = 0  #: periods run


async def run(dut: Any, sch: Schedule, quiet: int) -> Raw:
    """Drive ``sch``, then run until no valid for ``quiet`` periods; the monitor's records."""
    edge = FallingEdge(dut.clk_i)
    # Through the GPI handles: the public ``.value`` builds a LogicArray on
    # every read (see bayer_dv.run); the wide vectors are read as bit strings.
    mv, err = dut.m_valid_o._handle, dut.err_sof_o._handle
    mg, md = dut.m_gauss_o._handle, dut.m_dog_o._handle
    mr, mc = dut.m_row_o._handle, dut.m_col_o._handle
    driver = LaneDriver(dut, sch)
    raw = Raw()
    n = len(sch.valid)
    p = idle = 0
    while p < n or idle < quiet:
        await edge
        v = mv.get_signal_val_long()
        if v:
            raw.periods.append(p)
            raw.valid.append(v)
            raw.gauss.append(mg.get_signal_val_binstr())
            raw.dog.append(md.get_signal_val_binstr())
            raw.row.append(mr.get_signal_val_binstr())
            raw.col.append(mc.get_signal_val_binstr())
            idle = 0
        else:
            idle += 1
        if err.get_signal_val_long():
            raw.err_periods.append(p)
        driver.drive(p)
        p += 1
    raw.end = p
    return raw


# ---- Images ---------------------------------------------------------------

#: Photographs (scikit-image, bundled) as the front end makes them grey.
PHOTOS = ("astronaut", "coffee", "chelsea", "rocket", "motorcycle_left")


def photos_file(W: int, H: int) -> Path:
    """Where :func:`prepare_photos` keeps the grey photographs at W x H."""
    return _CACHE.file(W, H)


def grey_photo(name: str, W: int, H: int) -> np.ndarray:
    """Photograph ``name`` fitted to W x H, mosaicked, demosaicked and grey (the front end's)."""
    from siftqual.camera.capture import builtin_image
    from siftqual.camera.fit import fit_image
    from siftqual.camera.mosaic import mosaic_rggb
    from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey

    img = np.asarray(builtin_image(name))
    if img.ndim == 2:
        img = np.stack([img] * 3, axis=-1)
    rgb = fit_image(np.ascontiguousarray(img[..., :3]), W, H)
    return rgb_to_grey(demosaic_rggb(mosaic_rggb(rgb)))


#: The grey photographs of :data:`PHOTOS`, prepared once per size on the pytest side.
_CACHE = PhotoCache("dog_dv", PHOTOS, grey_photo)


def prepare_photos(W: int, H: int) -> None:
    """Make :data:`PHOTOS` grey once, on the pytest side (slow in the simulator's interpreter)."""
    _CACHE.prepare(W, H)


def photo(name: str, W: int, H: int) -> np.ndarray:
    """Grey photograph ``name`` at W x H, from :func:`prepare_photos`'s file when there."""
    return _CACHE.photo(name, W, H)


def border_rows(n: int) -> list[int]:
    """Rows (or columns) 0..6 and n-7..n-1 of an octave: each kernel's clamped border."""
    return sorted({*range(min(7, n)), *range(max(0, n - 7), n)})


def impulse_frames(W: int, H: int) -> list[Frame]:
    """Single bright pixels on the clamped border rows and columns of each octave.

    Octave k's pixel (y, x) is the input pixel (2^k y, 2^k x) (REQ-DOG-5), so
    an impulse there is a blob centred on it in octave k: one frame per
    octave puts one on each of its first and last 7 rows (at spread columns)
    and on each of its first and last 7 columns (at spread rows).
    """
    out = []
    for k in range(N_OCT):
        s, wk, hk = 1 << k, W >> k, H >> k
        img = np.zeros((H, W), np.uint8)
        for j, y in enumerate(border_rows(hk)):
            img[s * y, s * ((wk // 5 + 5 * j) % wk)] = 255
        for j, x in enumerate(border_rows(wk)):
            img[s * ((hk // 5 + 3 * j) % hk), s * x] = 255
        out.append(Frame(img, f"impulses on octave {k}'s border rows and columns"))
    return out


def pattern_frames(W: int, H: int, rng: np.random.Generator) -> list[Frame]:
    """Flat, maximum contrast, corner and border impulses, random bytes (REQ-DOG-2, -4)."""
    y, x = np.mgrid[0:H, 0:W]
    out: list[Frame] = []

    def add(m: np.ndarray, label: str) -> None:
        out.append(Frame(np.asarray(m, np.uint8), label))

    add(np.zeros((H, W)), "flat 0")
    add(np.full((H, W), 255), "flat 255")
    add(((x + y) % 2) * 255, "checkerboard 0/255")
    add((x % 2) * 255, "columns alternating 0/255")
    add((y % 2) * 255, "rows alternating 0/255")
    add(((x // 8 + y // 8) % 2) * 255, "8x8 checkerboard (1x1 in octave 3)")
    corners = np.zeros((H, W))
    corners[[0, 0, H - 1, H - 1], [0, W - 1, 0, W - 1]] = 255
    add(corners, "impulses at the four corners")
    add(255 - corners, "dark impulses at the four corners on 255")
    out += impulse_frames(W, H)
    add(rng.integers(0, 256, (H, W)), "random bytes")
    return out
