"""REQ-MATCH-2, REQ-MATCH-3: the spatially fair feature budget.

The model's ``select`` is compared with the SPEC's consequence (each band's
strongest, then the strongest of the rest) on random streams, and with
hand-worked cases for the bands, the victim and the suppression history.
"""

from __future__ import annotations

import numpy as np
import pytest

from siftqual.model.budget import (
    OVER_LIMIT,
    STORED,
    SUPPRESSED,
    band_edges,
    band_of,
    select,
)


def test_band_edges_are_eighths_of_the_rows():
    """REQ-MATCH-3: band k starts at row (k * rows) >> 3."""
    assert band_edges(1088).tolist() == [136, 272, 408, 544, 680, 816, 952]
    y = np.array([0, 135, 136, 951, 952, 1087, 2047])
    assert band_of(y, 1088).tolist() == [0, 0, 1, 6, 7, 7, 7]
    assert band_of(y, 0).tolist() == [7] * 7  # rows unknown: one band


def _expected_set(band: np.ndarray, score: np.ndarray, limit: int) -> set[int]:
    """The SPEC's consequence for distinct scores: each band's G strongest, then the rest's."""
    g = (limit + 15) >> 4
    strongest = np.argsort(-score, kind="stable")
    keep: list[int] = []
    for b in range(8):
        keep += [int(i) for i in strongest if band[i] == b][:g]
    rest = [int(i) for i in strongest if int(i) not in set(keep)]
    return set(keep) | set(rest[: max(0, limit - len(keep))])


@pytest.mark.parametrize("seed", range(8))
def test_held_set_is_each_bands_strongest_then_the_rest(seed):
    """REQ-MATCH-3: with distinct scores the held set does not depend on the arrival order."""
    rng = np.random.default_rng(seed)
    n, rows = int(rng.integers(50, 400)), 480
    limit = int(rng.integers(16, 120))
    # a skewed spread: most keypoints at the top, some bands nearly empty
    y = np.minimum((rng.random(n) ** 3 * rows).astype(np.int64), rows - 1)
    x = rng.integers(0, 640, n)
    score = rng.permutation(4000)[:n] + 1
    fate, slot = select(x, y, score, rows, limit, radius=0)
    held = set(np.nonzero(fate == STORED)[0].tolist())
    assert held == _expected_set(band_of(y, rows), score, limit)
    assert sorted(slot[list(held)].tolist()) == list(range(min(n, limit)))
    assert ((fate == OVER_LIMIT) == (slot < 0)).all()
    # another arrival order, the same set
    order = rng.permutation(n)
    fate2, _ = select(x[order], y[order], score[order], rows, limit, radius=0)
    assert set(order[fate2 == STORED].tolist()) == held


def test_every_band_keeps_its_guarantee():
    """REQ-MATCH-3: a band arriving last, with weaker keypoints, still keeps G of them."""
    rows, limit = 1088, 490
    top = 2000
    y = np.concatenate([np.arange(top) % 900, np.full(100, 1000)])
    x = np.arange(top + 100) * 3
    score = np.concatenate([np.full(top, 3000), np.full(100, 20)])
    fate, _ = select(x, y, score, rows, limit, radius=0)
    last = band_of(y, rows) == 7
    assert (fate[last] == STORED).sum() == (limit + 15) >> 4 == 31
    assert (fate == STORED).sum() == limit


def test_victim_is_the_lowest_score_at_the_highest_slot():
    """REQ-MATCH-3 step 2: equal lowest scores give up the higher slot; a tie keeps the held."""
    rows, limit = 0, 4  # one band (G = 1, always met): a plain ranking
    x = np.array([0, 10, 20, 30, 40, 50])
    y = np.zeros(6, np.int64)
    score = np.array([5, 1, 1, 9, 1, 2])
    fate, slot = select(x, y, score, rows, limit, radius=0)
    # kp 4 (score 1) ties the lowest held: dropped; kp 5 (score 2) evicts kp 2 (slot 2)
    assert fate.tolist() == [STORED, STORED, OVER_LIMIT, STORED, OVER_LIMIT, STORED]
    assert slot.tolist() == [0, 1, -1, 3, -1, 2]


def test_a_band_under_its_guarantee_evicts_whatever_its_score():
    """REQ-MATCH-3 step 2: n_c < G takes the victim's slot even with a lower score."""
    rows, limit = 800, 16  # G = 1
    y = np.array([0] * 16 + [790])
    x = np.arange(17) * 10
    score = np.array([*range(100, 116), 1])
    fate, slot = select(x, y, score, rows, limit, radius=0)
    assert fate[16] == STORED and slot[16] == 0  # the weakest of band 0 was slot 0
    assert fate[0] == OVER_LIMIT


def test_a_full_bank_with_no_victim_drops_the_candidate():
    """REQ-MATCH-3: limit 5 < 8 bands (G = 1); five bands at G, a sixth band's candidate
    finds no victim and is dropped, whatever its score."""
    rows, limit = 800, 5
    y = np.array([0, 100, 200, 300, 400, 500, 100])
    x = np.arange(7) * 10
    score = np.array([10, 20, 30, 40, 50, 999, 60])
    fate, slot = select(x, y, score, rows, limit, radius=0)
    # kp 5 (band 5) finds no victim; kp 6 joins band 1 (n = G) and evicts its
    # weaker keypoint, kp 1, from slot 1
    assert fate.tolist() == [STORED, OVER_LIMIT, STORED, STORED, STORED, OVER_LIMIT, STORED]
    assert slot.tolist() == [0, -1, 2, 3, 4, -1, 1]


def test_suppression_history_includes_dropped_candidates():
    """REQ-MATCH-2: a candidate the budget drops still suppresses its neighbours."""
    rows, limit = 0, 1
    x = np.array([0, 100, 101])
    y = np.array([0, 0, 0])
    score = np.array([50, 10, 90])
    fate, _ = select(x, y, score, rows, limit, radius=2)
    # kp 1 is dropped (weaker than kp 0) but is in the history: kp 2 is suppressed
    assert fate.tolist() == [STORED, OVER_LIMIT, SUPPRESSED]


def test_second_orientation_shares_its_firsts_fate():
    """REQ-MATCH-2: a second orientation takes the decision of the KP before it."""
    rows, limit, r = 0, 64, 3
    # kp 1 is kp 0's second orientation (same place): a candidate like kp 0;
    # kp 3 follows kp 2, which kp 0 suppresses: suppressed too, although nothing
    # in the history is near kp 3's own place.
    x = np.array([10, 10, 12, 500, 900])
    y = np.array([10, 10, 11, 500, 900])
    second = np.array([0, 1, 0, 1, 0])
    fate, slot = select(x, y, np.arange(5), rows, limit, r, second)
    assert fate.tolist() == [STORED, STORED, SUPPRESSED, SUPPRESSED, STORED]
    assert slot.tolist() == [0, 1, -1, -1, 2]
    # Without the flag kp 1 would be suppressed by kp 0.
    fate, _ = select(x, y, np.arange(5), rows, limit, r)
    assert fate.tolist() == [STORED, SUPPRESSED, SUPPRESSED, STORED, STORED]


def test_second_orientation_as_a_frames_first_kp_is_compared():
    """REQ-MATCH-2: a set bit 1799 on the frame's first KP has no KP to follow."""
    fate, _ = select(np.array([5, 6]), np.array([5, 5]), np.array([1, 2]), 0, 8, 3,
                     np.array([1, 1]))  # fmt: skip
    # kp 0 is compared (a candidate: the history is empty); kp 1 follows it.
    assert fate.tolist() == [STORED, STORED]


def test_second_orientations_stay_out_of_the_history():
    """REQ-MATCH-2: the history counts places: 16 keypoints with their seconds keep the first."""
    for n, last in ((16, SUPPRESSED), (17, STORED)):
        x = np.repeat(np.arange(n) * 100, 2)
        second = np.tile([0, 1], n)
        # one more keypoint next to the first: in the history 16 places back, not 17
        x, second = np.append(x, 1), np.append(second, 0)
        y = np.zeros(x.size, np.int64)
        fate, _ = select(x, y, np.zeros(x.size, np.int64), 0, 64, 3, second)
        assert fate[-1] == last and (fate[:-1] == STORED).all(), n
