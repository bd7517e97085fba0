"""Stimulus of the pyramid's pyuvm tests: grey frames as grey source operations.

Real photographs (the demosaic's grey of the bundled captures, as the front end
delivers them) and the patterns that stress the blurs' borders and ranges:
flat black and white (the U8.4 extremes, REQ-DOG-2), a checkerboard (maximum
contrast at every pixel: the largest DoG magnitudes), impulses on every corner
and border and in the middle (each blur's taps and border replication,
REQ-DOG-3/4), seeded noise.  :func:`cycles` is the watchdog's estimate of a list
of operations.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np

from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey
from siftqual.uvm_env.agents.dog_items import GreyOp

from .frontend_stimulus import PHOTOS, photo_mosaic


@functools.cache
def photo(name: str, width: int, height: int) -> np.ndarray:
    """The grey of photograph ``name`` fitted to ``width`` x ``height`` (cached)."""
    return rgb_to_grey(demosaic_rggb(photo_mosaic(name, width, height)))


def flat(width: int, height: int, value: int) -> np.ndarray:
    """Every pixel ``value``."""
    return np.full((height, width), value, np.uint8)


def checkerboard(width: int, height: int) -> np.ndarray:
    """0 and 255 alternating in both directions."""
    y, x = np.indices((height, width))
    return (((x + y) & 1) * 255).astype(np.uint8)


def impulses(width: int, height: int) -> np.ndarray:
    """255 on black: the four corners, the middle of every border, the centre, and a
    pixel 6 away from each border (the widest kernel's radius, REQ-DOG-3)."""
    g = np.zeros((height, width), np.uint8)
    h1, w1, hm, wm = height - 1, width - 1, height // 2, width // 2
    for y, x in [(0, 0), (0, w1), (h1, 0), (h1, w1), (0, wm), (h1, wm), (hm, 0), (hm, w1)]:
        g[y, x] = 255
    g[hm, wm] = 255
    for y, x in [(6, wm + 9), (h1 - 6, wm - 9), (hm + 3, 6), (hm - 3, w1 - 6)]:
        g[y, x] = 255
    return g


def patterns(width: int, height: int, rng: np.random.Generator) -> list[tuple[str, np.ndarray]]:
    """(label, grey) of the patterns of the module doc."""
    return [
        ("flat 0", flat(width, height, 0)),
        ("flat 255", flat(width, height, 255)),
        ("checkerboard", checkerboard(width, height)),
        ("impulses", impulses(width, height)),
        ("noise", rng.integers(0, 256, (height, width), dtype=np.uint8)),
    ]


def tail_cycles(width: int) -> int:
    """Cycles the outputs may still run after a frame's last pixel: the deepest
    latency, octave 3's, is some 40 of its rows of 8 input rows each (as the C++
    harness's quiet limit)."""
    return 64 * width + 4096


class DogStimulus:
    """Frames of one test: photographs in turn, seeded noise."""

    def __init__(self, width: int, height: int, seed: int) -> None:
        self.w, self.h = width, height
        self.rng = np.random.default_rng(seed)
        self.image = 0

    def photo(self) -> tuple[str, np.ndarray]:
        """(name, grey) of the next photograph."""
        name = PHOTOS[self.image % len(PHOTOS)]
        self.image += 1
        return name, photo(name, self.w, self.h)

    def noise(self) -> np.ndarray:
        """A random frame (every grey level likely)."""
        return self.rng.integers(0, 256, (self.h, self.w), dtype=np.uint8)

    def photo_op(self, **kw: int) -> GreyOp:
        """The next photograph as a frame op (``pixels``, ``gap``, ``idle_percent``)."""
        name, grey = self.photo()
        return GreyOp.frame(grey, name, **kw)


def cycles(ops: Sequence[GreyOp], width: int) -> int:
    """Cycles ``ops`` should take at most, for the watchdog: a cycle per pixel scaled
    by its idle setting, every gap and idle op, each reset with the wait for the
    outputs before it, and one tail at the end."""
    tail = tail_cycles(width)
    n = tail
    for op in ops:
        if op.kind in ("frame", "pixels"):
            n += op.gap + op.pixels * 100 // (100 - min(95, op.idle_percent))
        elif op.kind == "idle":
            n += op.cycles
        else:
            n += op.cycles + op.settle + tail
    return n
