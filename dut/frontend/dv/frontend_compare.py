"""The first difference between the model's front end and the RTL's.

One comparison for every consumer of ``frontend_top``'s frames: `siftqual
sim` on a capture, the block tests and the pyuvm scoreboard.  Frames are
compared in order, each stage in pipeline order (the receiver's metadata and
mosaic, then the demosaic's metadata, RGB and grey), then the frame counts,
then the counters in SPEC order; the report names the frame, the stage, the
row and column or the counter.
"""

from __future__ import annotations

import numpy as np

from siftqual.dut.frontend.dv.frontend_harness import Result
from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey
from siftqual.model.types import RxFrame


def _first_pixel(expected: np.ndarray, actual: np.ndarray, w: int, what: str) -> str | None:
    """The first differing pixel of a stage, by row and column."""
    exp = expected.reshape(-1, *expected.shape[2:]) if expected.ndim > 1 else expected
    act = actual.reshape(exp.shape) if actual.size == exp.size else None
    if act is None:
        return f"{what}: {actual.size} values, expected {exp.size}"
    bad = np.nonzero((exp != act).reshape(exp.shape[0], -1).any(axis=1))[0]
    if not bad.size:
        return None
    i = int(bad[0])
    where = f"{what} pixel (row {i // w}, col {i % w})"
    return f"{where}: expected {exp[i].tolist()}, got {act[i].tolist()}"


def compare(model: list[RxFrame], counters: dict[str, int], rtl: Result, w: int) -> str | None:
    """The first difference between the model's frames and counters and the RTL's, or None.

    Frames are compared in order, each stage in pipeline order (the
    receiver's metadata and mosaic, then the demosaic's metadata, RGB and
    grey), then the frame counts, then the counters in SPEC order.
    """
    for n, (m, b) in enumerate(zip(model, rtl.bayer, strict=False)):
        meta_m = (m.frame_count, m.block_id, m.flags)
        if (b.frame_count, b.block_id, b.flags) != meta_m:
            return (
                f"frame {n}: receiver (frame_count, block_id, flags) "
                f"{(b.frame_count, b.block_id, b.flags)}, expected {meta_m}"
            )
        d = _first_pixel(m.bayer.reshape(-1), b.pixels, w, f"frame {n} mosaic")
        if d:
            return d
        if n >= len(rtl.rgb):
            break
        f = rtl.rgb[n]
        if (f.frame_count, f.block_id, f.flags) != meta_m:
            got = (f.frame_count, f.block_id, f.flags)
            return f"frame {n}: demosaic metadata {got}, expected {meta_m}"
        rgb = demosaic_rggb(m.bayer)
        want = np.concatenate([rgb, rgb_to_grey(rgb)[..., None]], axis=2)
        d = _first_pixel(want, f.pixels, w, f"frame {n} RGB+grey")
        if d:
            return d
    if len(rtl.bayer) != len(model) or len(rtl.rgb) != len(model):
        return (
            f"frames: the model delivers {len(model)}, the RTL receiver {len(rtl.bayer)} "
            f"and the demosaic {len(rtl.rgb)}"
        )
    for k, v in counters.items():
        if rtl.counters.get(k) != v:
            return f"counter {k}: expected {v}, got {rtl.counters.get(k)}"
    return None
