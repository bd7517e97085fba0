"""REQ-KP-7: the engine budget's credit rule: costs, order, refill, and the pipeline's flag."""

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
    """REQ-KP-7: c(i, t) = orientation samples + twice the descriptor samples + the fixed cycles."""
    for (i, t), (radius, *_rest) in WINDOW_GEOMETRY.items():
        d = np.arange(-radius, radius + 1)
        n_d = int(((d[:, None] ** 2 + d[None, :] ** 2) <= radius * radius).sum())
        ro = ORI_RADIUS[(i, t)]
        e = np.arange(-ro, ro + 1)
        n_o = int(((e[:, None] ** 2 + e[None, :] ** 2) <= ro * ro).sum())
        assert keypoint_cost(i, t) == n_o + 2 * n_d + ENGINE_FIXED_CYCLES
    assert keypoint_cost(3, 1) == max(keypoint_cost(*k) for k in WINDOW_GEOMETRY)


def test_a_burst_beyond_the_depth_drops_the_last_in_stream_order() -> None:
    """REQ-KP-7: keypoints on one row spend the credit in order; the first that misses goes."""
    width = 128
    b = depth(0, width, DEFAULT_ENGINES[0])
    n_fit = b // keypoint_cost(1, 0)
    keep = admit(_det([20] * (n_fit + 3)), width)
    assert keep[:n_fit].all() and not keep[n_fit:].any()


def test_refill_per_row_restores_the_credit() -> None:
    """REQ-KP-7: a row's refill pays for a later row's keypoints; empty rows count too."""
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


def test_pipeline_flags_a_frame_that_dropped_keypoints() -> None:
    """REQ-KP-7, REQ-KPS-4: with engines, the pipeline drops what the rule drops, sets
    KP_OVERFLOW in the EOF and the transmitted flags; without, it keeps everything."""
    from siftqual.model.config import PipelineConfig
    from siftqual.model.constants import KP_OVERFLOW
    from siftqual.model.pipeline import FramePipeline
    from siftqual.model.types import RxFrame

    rng = np.random.default_rng(2)
    bayer = rng.integers(0, 256, (64, 128), dtype=np.uint8)
    rx = RxFrame(frame_count=0, block_id=1, flags=0, bayer=bayer)
    free = FramePipeline(PipelineConfig(width=128, height=64)).process(rx)
    tight = FramePipeline(PipelineConfig(width=128, height=64, engines=(1, 1, 1, 1))).process(rx)
    assert sum(free.kp_dropped) == 0 and free.tx.flags == 0
    assert sum(tight.kp_dropped) > 0
    assert len(tight.det) < len(free.det)
    assert tight.beats()[-1].flags == KP_OVERFLOW and tight.tx.flags == KP_OVERFLOW
    assert free.beats()[-1].flags == 0
