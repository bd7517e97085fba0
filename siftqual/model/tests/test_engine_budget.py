"""The engine budget's credit rule (dut/sift/README.md, "Sizing"): costs, order and refill."""

from __future__ import annotations

import numpy as np

from siftqual.model.constants import (
    DEFAULT_ENGINES,
    ENGINE_FIXED_CYCLES,
    ORI_RADIUS,
    WINDOW_GEOMETRY,
)
from siftqual.model.engine_budget import admit, depth, keypoint_cost, peak_use, refill
from siftqual.model.keypoints import Detections


def _det(rows: list[int], layer: int = 1, step: int = 0, octave: int = 0) -> Detections:
    n = len(rows)
    z = np.zeros(n, np.int64)
    return Detections(
        octave=np.full(n, octave, np.int64),
        layer=np.full(n, layer, np.int64),
        r=np.asarray(rows, np.int64),
        c=np.arange(n, dtype=np.int64),
        x=z, y=z, value=z + 20, polarity=z,
        step=np.full(n, step, np.int64),
        second=z,
    )  # fmt: skip


def test_cost_counts_both_discs() -> None:
    """c(i, t) = orientation samples + twice the descriptor samples + the fixed cycles."""
    for (i, t), (radius, *_rest) in WINDOW_GEOMETRY.items():
        d = np.arange(-radius, radius + 1)
        n_d = int(((d[:, None] ** 2 + d[None, :] ** 2) <= radius * radius).sum())
        ro = ORI_RADIUS[(i, t)]
        e = np.arange(-ro, ro + 1)
        n_o = int(((e[:, None] ** 2 + e[None, :] ** 2) <= ro * ro).sum())
        assert keypoint_cost(i, t) == n_o + 2 * n_d + ENGINE_FIXED_CYCLES
    assert keypoint_cost(3, 1) == max(keypoint_cost(*k) for k in WINDOW_GEOMETRY)


def test_a_burst_beyond_the_depth_drops_the_last_in_stream_order() -> None:
    """Keypoints on one row spend the credit in order; the first that does not fit goes."""
    width = 128
    b = depth(0, width, DEFAULT_ENGINES[0])
    n_fit = b // keypoint_cost(1, 0)
    keep = admit(_det([20] * (n_fit + 3)), width)
    assert keep[:n_fit].all() and not keep[n_fit:].any()


def test_refill_per_row_restores_the_credit() -> None:
    """A row's refill pays for the keypoints of a later row; rows without any count too."""
    width = 128
    c = keypoint_cost(1, 0)
    b = depth(0, width, DEFAULT_ENGINES[0])
    n_fit = b // c
    # What is left after the burst, plus one refill, pays for this many more.
    more = min(b, b - n_fit * c + refill(0, width, DEFAULT_ENGINES[0])) // c
    rows = [20] * n_fit + [21] * (more + 1)
    keep = admit(_det(rows), width)
    assert keep[: n_fit + more].all() and not keep[-1]
    # Ten rows later the counter is full again.
    keep = admit(_det([20] * n_fit + [30] * n_fit), width)
    assert keep.all()
    assert peak_use(_det([20] * n_fit), width)[0] == n_fit * c / b
