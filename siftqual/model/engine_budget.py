"""The detector's engine budget: which keypoints a burst beyond the engines drops (REQ-KP-7).

The rule of dut/SPEC.md REQ-KP-7, which the keypoint core (dut/sift)
implements.  Each octave has a credit counter in engine cycles, refilled once per octave
row and spent in stream order (REQ-KP-6): a rule of counts, not of time, so
the model and the RTL drop the same keypoints whatever the input's idle
cycles.
"""

from __future__ import annotations

import numpy as np

from .constants import (
    BUDGET_DEPTH_ROWS,
    COPY_SHARE_Q3,
    DEFAULT_ENGINES,
    ENGINE_FIXED_CYCLES,
    ORI_RADIUS,
    WINDOW_GEOMETRY,
    disc_offsets,
)
from .keypoints import Detections


def keypoint_cost(layer: int, t: int) -> int:
    """``c(i, t)``: an engine's cycles for one keypoint at most, a second orientation included."""
    n_d = int(disc_offsets(WINDOW_GEOMETRY[(layer, t)][0])[0].shape[0])
    n_o = int(disc_offsets(ORI_RADIUS[(layer, t)])[0].shape[0])
    return n_o + 2 * n_d + ENGINE_FIXED_CYCLES


def refill(octave: int, width: int, engines: int) -> int:
    """``R_k``: the octave's engine cycles per octave row, less the copies' share."""
    return (engines * (width << octave) * COPY_SHARE_Q3) >> 3


def depth(octave: int, width: int, engines: int) -> int:
    """``B_k``: the credit an octave may save for a burst."""
    return BUDGET_DEPTH_ROWS * refill(octave, width, engines)


def admit(det: Detections, width: int, engines: tuple[int, ...] = DEFAULT_ENGINES) -> np.ndarray:
    """Keep mask of the detections, ``det`` in REQ-KP-6 order."""
    keep = np.ones(len(det), bool)
    cost = {key: keypoint_cost(*key) for key in WINDOW_GEOMETRY}
    for k, n_eng in enumerate(engines):
        idx = np.nonzero(det.octave == k)[0]
        if idx.size == 0:
            continue
        r_k, b_k = refill(k, width, n_eng), depth(k, width, n_eng)
        credit, row = b_k, 0
        for j, r, i, t in zip(
            idx.tolist(),
            det.r[idx].tolist(),
            det.layer[idx].tolist(),
            det.step[idx].tolist(),
            strict=True,
        ):
            # One refill per octave row passed, none for row 0: the counter
            # starts full.
            credit = min(b_k, credit + (r - row) * r_k)
            row = r
            c = cost[(i, t)]
            if c <= credit:
                credit -= c
            else:
                keep[j] = False
    return keep


def peak_use(
    det: Detections, width: int, engines: tuple[int, ...] = DEFAULT_ENGINES
) -> list[float]:
    """Per octave, the largest share of the depth the kept keypoints ever spent (0..1)."""
    out = []
    cost = {key: keypoint_cost(*key) for key in WINDOW_GEOMETRY}
    for k, n_eng in enumerate(engines):
        idx = np.nonzero(det.octave == k)[0]
        r_k, b_k = refill(k, width, n_eng), depth(k, width, n_eng)
        credit, row, low = b_k, 0, b_k
        for r, i, t in zip(
            det.r[idx].tolist(), det.layer[idx].tolist(), det.step[idx].tolist(), strict=True
        ):
            credit = min(b_k, credit + (r - row) * r_k)
            row = r
            c = cost[(i, t)]
            if c <= credit:
                credit -= c
            low = min(low, credit)
        out.append(1.0 - low / b_k)
    return out
