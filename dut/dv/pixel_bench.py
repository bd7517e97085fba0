"""The lockstep bench of the pixel-stream blocks (``s_valid_i``, ``s_data_i``, ``s_sof_i``).

bayer_demosaic and dog_pyramid take one pixel per clock without back-pressure
(dut/SPEC.md REQ-SYS-2) and are tested the same way: a stimulus is a list of
items (the block's own ``Frame``, and :class:`Idle`, :class:`Reset`,
:class:`Stray` from here) that the block's ``schedule`` turns into per-period
inputs (:class:`Lanes`); one coroutine, one iteration per clock period, at
the falling edge of period ``p`` samples the outputs of period ``p`` and
drives the inputs of period ``p`` (:class:`LaneDriver`; sampled at the next
rising edge).  What a block's bench adds is its frame classification, its
output monitor and its checks.

Also here: seeded idle gaps between pixels (:func:`gaps`) and the cache of
the photographs a bench shows the block (:class:`PhotoCache`: decoding them
inside the simulator's embedded interpreter takes ten times as long as in
pytest's, so the pytest side prepares a file the cocotb side reads).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from siftqual.ground.paths import REPO_ROOT

#: The inputs of a pixel-stream block; idle (0) between pixels.
INPUTS = ("s_valid_i", "s_data_i", "s_sof_i")


@dataclass
class Idle:
    """``periods`` periods without input."""

    periods: int


@dataclass
class Reset:
    """``rst_ni`` low for ``periods`` periods (asserted after a falling edge's sample)."""

    periods: int


@dataclass
class Stray:
    """Pixels without ``s_sof_i`` while no frame is open: the block drops them."""

    data: np.ndarray


@dataclass
class Lanes:
    """Per-period inputs: ``valid``, ``data``, ``sof`` and ``rst`` (active low) of each
    period, from period 0.  A block's ``Schedule`` extends it with what it knows
    of the frames."""

    valid: list[int]
    data: list[int]
    sof: list[int]
    rst: list[int]

    @staticmethod
    def lead(periods: int) -> tuple[list[int], list[int], list[int], list[int]]:
        """The lanes of ``periods`` idle periods out of reset (a Schedule's first fields)."""
        return [0] * periods, [0] * periods, [0] * periods, [1] * periods

    def pad(self, periods: int, rst: int = 1) -> None:
        """``periods`` idle periods, in reset when ``rst`` is 0."""
        self.valid.extend([0] * periods)
        self.data.extend([0] * periods)
        self.sof.extend([0] * periods)
        self.rst.extend([rst] * periods)

    def periods_of(self, gaps: np.ndarray) -> np.ndarray:
        """The periods of pixels sent from now with ``gaps[j]`` idle periods before pixel j."""
        return len(self.valid) + np.cumsum(gaps + 1) - 1

    def frame(self, per: np.ndarray, pixels: Sequence[int]) -> None:
        """``pixels`` in periods ``per`` (from :meth:`periods_of`), ``s_sof_i`` with the first."""
        self.pad(int(per[-1]) + 1 - len(self.valid))
        for p, v in zip(per.tolist(), pixels, strict=True):
            self.valid[p], self.data[p] = 1, int(v)
        self.sof[int(per[0])] = 1

    def stray(self, data: np.ndarray) -> None:
        """Pixels without ``s_sof_i``, one per period."""
        for v in np.asarray(data).tolist():
            self.valid.append(1)
            self.data.append(int(v))
            self.sof.append(0)
            self.rst.append(1)


class LaneDriver:
    """Drives a :class:`Lanes` schedule period by period, idle after its end.

    The pixel inputs are deposited at once through their GPI handles (the
    public ``.value`` builds a LogicArray per write, and nothing reads the
    inputs before the next rising edge); every input is written only when it
    changes.
    """

    def __init__(self, dut: Any, lanes: Lanes) -> None:
        self.lanes, self.n = lanes, len(lanes.valid)
        self.rst = dut.rst_ni
        self.sv, self.sd = dut.s_valid_i._handle, dut.s_data_i._handle
        self.ss = dut.s_sof_i._handle
        self.last_v = self.last_s = 0
        self.last_r = 1

    def drive(self, p: int) -> None:
        """The inputs of period ``p`` (sampled at the next rising edge)."""
        ln = self.lanes
        v, s, r = (ln.valid[p], ln.sof[p], ln.rst[p]) if p < self.n else (0, 0, 1)
        if r != self.last_r:
            self.rst.value = self.last_r = r
        if v != self.last_v:
            self.sv.set_signal_val_int(0, v)
            self.last_v = v
        if v:
            self.sd.set_signal_val_int(0, ln.data[p])
        if s != self.last_s:
            self.ss.set_signal_val_int(0, s)
            self.last_s = s


def gaps(n: int, rng: np.random.Generator, p_idle: float, long_every: int = 0) -> np.ndarray:
    """Idle periods before each of ``n`` pixels: geometric (a share ``p_idle`` idle), and bursts.

    ``long_every``: about every that many pixels a long gap (up to 3 rows of
    pixels' worth, so a gap may span a row end or the tail of a frame).
    """
    g = rng.geometric(1 - p_idle, n) - 1 if p_idle > 0 else np.zeros(n, np.int64)
    if long_every:
        hits = rng.random(n) < 1 / long_every
        g[hits] += rng.integers(50, 400, int(hits.sum()))
    g[0] = 0
    return g.astype(np.int64)


@dataclass(frozen=True)
class PhotoCache:
    """The photographs ``names`` as ``make(name, W, H)`` makes them, kept in one file per
    size under ``build/<folder>/`` (see the module doc)."""

    folder: str
    names: tuple[str, ...]
    make: Callable[[str, int, int], np.ndarray]

    def file(self, W: int, H: int) -> Path:
        """Where :meth:`prepare` keeps the photographs at W x H."""
        return REPO_ROOT / "build" / self.folder / f"photos-{W}x{H}.npz"

    def prepare(self, W: int, H: int) -> None:
        """Make every photograph once, on the pytest side (written atomically: pytest
        workers may prepare one size at once)."""
        path = self.file(W, H)
        if path.is_file():
            return
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.npz")
        np.savez(tmp, **{n: self.make(n, W, H) for n in self.names})
        tmp.replace(path)

    def photo(self, name: str, W: int, H: int) -> np.ndarray:
        """Photograph ``name`` at W x H, from :meth:`prepare`'s file when there."""
        path = self.file(W, H)
        if path.is_file():
            with np.load(path) as z:
                if name in z:
                    return z[name]
        return self.make(name, W, H)
