"""Spatially fair feature budget (REQ-MATCH-2, REQ-MATCH-3)."""

from __future__ import annotations

import numpy as np

from .constants import BUDGET_BANDS, GUARANTEE_SHIFT, SUPP_DEPTH

#: Fate of each keypoint entering the matcher.
STORED, SUPPRESSED, OVER_LIMIT = 0, 1, 2


def guarantee(limit: int) -> int:
    """G, the slots each band is guaranteed: feature_limit / 16 rounded up (REQ-MATCH-3)."""
    step = 1 << GUARANTEE_SHIFT
    return (limit + step - 1) >> GUARANTEE_SHIFT


def band_edges(rows: int) -> np.ndarray:
    """First row of bands 1..7: ``(k * rows) >> 3`` (REQ-MATCH-3)."""
    return (np.arange(1, BUDGET_BANDS, dtype=np.int64) * rows) >> 3


def band_of(y: np.ndarray, rows: int) -> np.ndarray:
    """Band of each full-resolution row ``y``: how many band edges it has reached."""
    y = np.asarray(y, np.int64)
    return (y[:, None] >= band_edges(rows)[None, :]).sum(axis=1)


def suppressed(
    x: np.ndarray, y: np.ndarray, radius: int, second: np.ndarray | None = None
) -> np.ndarray:
    """REQ-MATCH-2: each keypoint against the last SUPP_DEPTH keypoints not suppressed.

    A second orientation (``second`` set) that follows a keypoint takes that
    keypoint's decision and does not enter the history.
    """
    n = int(x.shape[0])
    out = np.zeros(n, bool)
    if radius == 0:
        return out
    sec = np.zeros(n, bool) if second is None else np.asarray(second, bool)
    r2 = radius * radius
    hx: list[int] = []
    hy: list[int] = []
    for i, (xi, yi) in enumerate(zip(x.tolist(), y.tolist(), strict=True)):
        if i > 0 and sec[i]:
            out[i] = out[i - 1]
            continue
        if any(
            (xi - a) * (xi - a) + (yi - b) * (yi - b) <= r2 for a, b in zip(hx, hy, strict=True)
        ):
            out[i] = True
            continue
        hx.append(xi)
        hy.append(yi)
        if len(hx) > SUPP_DEPTH:
            del hx[0], hy[0]
    return out


def select(
    x: np.ndarray,
    y: np.ndarray,
    score: np.ndarray,
    rows: int,
    limit: int,
    radius: int,
    second: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(fate, slot) per keypoint in stream order (REQ-MATCH-2, REQ-MATCH-3).

    ``slot`` is the keypoint's slot at the end of the frame, -1 when it is not
    stored.
    """
    fate, slot, _ = admissions(x, y, score, rows, limit, radius, second)
    return fate, slot


def admissions(
    x: np.ndarray,
    y: np.ndarray,
    score: np.ndarray,
    rows: int,
    limit: int,
    radius: int,
    second: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, list[tuple[int, int]]]:
    """``select`` and the writes it makes: (keypoint, slot) per admission, in order.

    Before the bank is full this is one step per keypoint; after, one vector
    step over the ``limit`` slots per candidate (the victim search).
    """
    n = int(x.shape[0])
    fate = np.where(suppressed(x, y, radius, second), SUPPRESSED, OVER_LIMIT).astype(np.int64)
    band = band_of(y, rows)
    score = np.asarray(score, np.int64)
    quota = guarantee(limit)
    owner = np.full(limit, -1, np.int64)  # keypoint index held by each slot
    s_score = np.zeros(limit, np.int64)
    s_band = np.zeros(limit, np.int64)
    count = np.zeros(BUDGET_BANDS, np.int64)
    stored = 0
    log: list[tuple[int, int]] = []
    for i in np.nonzero(fate == OVER_LIMIT)[0].tolist():
        b = int(band[i])
        if stored < limit:
            slot = stored
            stored += 1
        else:
            eligible = (count > quota)[s_band]
            if count[b] >= quota:
                eligible |= s_band == b
            cand = np.nonzero(eligible)[0]
            if cand.size == 0:
                continue  # no victim (only with limit < 8): dropped
            low = s_score[cand].min()
            slot = int(cand[s_score[cand] == low].max())  # lowest score, highest slot
            if count[b] >= quota and score[i] <= low:
                continue  # the candidate is the weakest: dropped
            count[s_band[slot]] -= 1
        owner[slot] = i
        log.append((i, slot))
        s_score[slot] = score[i]
        s_band[slot] = b
        count[b] += 1
    slot_of = np.full(n, -1, np.int64)
    held = owner[:stored]
    slot_of[held] = np.arange(stored)
    fate[held] = STORED
    return fate, slot_of, log
