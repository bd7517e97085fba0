"""Two-bank nearest-neighbour matcher (REQ-MATCH-1..8)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .budget import OVER_LIMIT, STORED, SUPPRESSED, admissions, select
from .config import PipelineConfig

__all__ = ["OVER_LIMIT", "STORED", "SUPPRESSED", "FrameMatch", "Matcher", "search", "select"]


@dataclass
class FrameMatch:
    """The matcher's view of one frame."""

    fate: np.ndarray  #: per input keypoint: STORED, SUPPRESSED or OVER_LIMIT
    slot: np.ndarray  #: per input keypoint: its slot at EOF, -1 when not stored
    stored_idx: np.ndarray  #: input indices of the stored keypoints, slot order
    matches: np.ndarray  #: (M, 7) int64, columns types.MATCH_COLUMNS
    d1: np.ndarray  #: per stored keypoint: best distance (-1 when no previous frame)
    j1: np.ndarray  #: per stored keypoint: best previous slot (-1 when none)
    d2: np.ndarray  #: per stored keypoint: second distance (-1 when none)
    prev_stored: int
    #: (input index, slot) of each admission in stream order: the bank writes
    admitted: list[tuple[int, int]] = field(default_factory=list)


def search(cur: np.ndarray, prev: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(d1, j1, d2) of each current descriptor over the previous bank (REQ-MATCH-4, -5).

    d2 is -1 where the bank holds a single keypoint.  ``cdist`` works in
    float64, exact for these integer sums (< 2^21).
    """
    # Imported here: scipy.spatial costs most of a second to import, and every DV
    # process imports the model while most never search a bank in Python.
    from scipy.spatial.distance import cdist

    n = cur.shape[0]
    if n == 0 or prev.shape[0] == 0:
        empty = np.full(n, -1, np.int64)
        return empty, empty.copy(), empty.copy()
    dist = np.rint(cdist(cur.astype(np.float64), prev.astype(np.float64), "cityblock"))
    dist = dist.astype(np.int64)
    rows = np.arange(n)
    j1 = np.argmin(dist, axis=1)  # first minimum: the lowest slot wins a tie
    d1 = dist[rows, j1]
    if prev.shape[0] == 1:
        return d1, j1, np.full(n, -1, np.int64)
    dist[rows, j1] = np.iinfo(np.int64).max
    d2 = dist.min(axis=1)
    return d1, j1, d2


class Matcher:
    """Stateful two-bank matcher; one call per frame (SOF .. EOF)."""

    def __init__(self, cfg: PipelineConfig) -> None:
        self.cfg = cfg
        self.banks: list[dict[str, np.ndarray] | None] = [None, None]
        self.frames = 0
        self.prev_valid = False

    def frame(
        self,
        x: np.ndarray,
        y: np.ndarray,
        score: np.ndarray,
        rows: int,
        desc: np.ndarray,
        second: np.ndarray | None = None,
    ) -> FrameMatch:
        """Process the keypoints of one frame (stream order) of ``rows`` rows.

        ``second`` marks second orientations (record bit 1799, REQ-MATCH-2).
        """
        cfg = self.cfg
        fate, slot, admitted = admissions(
            x, y, score, rows, cfg.feature_limit, cfg.suppress_radius, second
        )
        held = np.nonzero(slot >= 0)[0]
        stored_idx = held[np.argsort(slot[held])]
        cur = {"x": x[stored_idx], "y": y[stored_idx], "desc": desc[stored_idx]}
        prev = self.banks[(self.frames - 1) % 2] if self.prev_valid else None
        n = stored_idx.shape[0]
        if prev is None:
            d1 = j1 = d2 = np.full(n, -1, np.int64)
            matches = np.zeros((0, 7), np.int64)
            prev_stored = 0
        else:
            prev_stored = int(prev["x"].shape[0])
            d1, j1, d2 = search(cur["desc"], prev["desc"])
            ok = (j1 >= 0) & (d1 <= cfg.match_threshold)
            if cfg.ratio_enable:
                ok &= (d2 < 0) | (d1 * 256 < d2 * cfg.ratio_q8)
            s = np.nonzero(ok)[0]
            js = j1[s]
            matches = np.stack(
                [s, js, cur["x"][s], cur["y"][s], prev["x"][js], prev["y"][js], d1[s]], axis=1
            ).astype(np.int64)
        self.banks[self.frames % 2] = cur  # frame n overwrites frame n-2
        self.frames += 1
        self.prev_valid = True
        return FrameMatch(fate, slot, stored_idx, matches, d1, j1, d2, prev_stored, admitted)
