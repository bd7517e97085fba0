"""Spread binning and the quality targets, on made-up numbers."""

import numpy as np
import pytest

from siftqual.bench import quality_table, spread
from siftqual.bench.quality import PairResult, Score
from siftqual.model.config import PipelineConfig

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

LIMIT = PipelineConfig().feature_limit


def test_edge_rows_and_columns_fall_in_the_right_eighth():
    # 1088 rows: eighths of 136 rows; 2048 columns: eighths of 256.
    assert spread.eighth(np.array([0, 135, 136, 271, 272, 951, 952, 1087]), 1088).tolist() == [
        0, 0, 1, 1, 2, 6, 7, 7,
    ]  # fmt: skip
    assert spread.eighth(np.array([255, 256, 1791, 1792, 2047]), 2048).tolist() == [0, 1, 6, 7, 7]
    # Fractional coordinates (OpenCV's) by the floor of the same quotient.
    assert spread.eighth(np.array([135.99, 136.0, 1087.9]), 1088).tolist() == [0, 1, 7]
    # Rows not a multiple of 8: Y*8//H, not Y//(H//8).  480//8 = 60 but 1000 rows: 125.
    assert spread.eighth(np.array([124, 125, 999]), 1000).tolist() == [0, 1, 7]
    assert spread.per_eighth(np.array([0, 1, 2, 136, 1087]), 1088) == [3, 1, 0, 0, 0, 0, 0, 1]


def _spread(detected, stored, limit=LIMIT):
    rows = {k: [0] * 8 for k in spread.SERIES}
    rows["detected"], rows["stored"] = list(detected), list(stored)
    return spread.Spread(2048, 1088, limit, rows, {k: [0] * 8 for k in spread.SERIES})


def test_row_target_floors_are_limit_over_8_and_16():
    # 490: 61.25 detections qualify from 62 on; 30.625 stored pass from 31 on.
    s = _spread([62, 61, 200, 0, 0, 0, 0, 500], [31, 0, 30, 0, 0, 0, 0, 31], limit=490)
    assert s.qualifying_rows == [0, 2, 7]
    assert s.failing_rows == [2]
    assert not s.passed and s.worst_stored == 30
    ok = _spread([62, 61, 200, 0, 0, 0, 0, 500], [31, 0, 31, 0, 0, 0, 0, 31], limit=490)
    assert ok.passed and ok.worst_stored == 31
    none = _spread([61] * 8, [0] * 8, limit=490)
    assert none.passed and none.worst_stored is None
    assert "FAIL" in spread.verdict(s) and "[2]" in spread.verdict(s)


def test_spread_measures_points_per_series():
    pts = {k: np.zeros((0, 2)) for k in spread.SERIES}
    pts["detected"] = np.array([[0, 0], [2047, 1087], [300, 140]])
    s = spread.measure(2048, 1088, LIMIT, pts)
    assert s.rows["detected"] == [1, 1, 0, 0, 0, 0, 0, 1]
    assert s.cols["detected"] == [1, 1, 0, 0, 0, 0, 0, 1]
    with pytest.raises(ValueError):
        spread.measure(2048, 1088, LIMIT, {"detected": pts["detected"]})


def _pair(model, cv, name="p", size=(640, 480), sp=None):
    return PairResult(
        "held_out",
        name,
        size,
        {"model": Score(*model), "opencv": Score(*cv)},
        {"model_detected": 0, "model_stored": 0, "opencv": 0},
        spread=sp,
    )


def _verdicts(pairs):
    s = quality_table.summarise_set("held_out", pairs)
    return [t.passed for t in s.targets], s


def test_set_targets_on_made_up_counts():
    # (judged, correct): model 80 of OpenCV's 100 correct exactly, precision equal.
    v, s = _verdicts([_pair((40, 40), (50, 50), "a"), _pair((40, 40), (50, 50), "b")])
    assert v == [True, True, True]
    assert s.totals["all"]["model"].correct == 80 and s.lowest.ratio == pytest.approx(0.8)
    # One pair at 0.49 x OpenCV fails the per-pair target only.
    v, s = _verdicts([_pair((49, 49), (100, 100), "a"), _pair((120, 120), (100, 100), "b")])
    assert v == [True, True, False] and s.lowest.name == "a"
    # 79 % in aggregate fails; a precision a hair under OpenCV's fails.
    v, _ = _verdicts([_pair((79, 79), (100, 100))])
    assert v == [False, True, True]
    v, _ = _verdicts([_pair((101, 100), (100, 100))])
    assert v == [True, False, True]


def test_a_pair_where_opencv_has_no_correct_match_is_not_a_ratio():
    v, s = _verdicts([_pair((10, 0), (10, 0), "none"), _pair((10, 9), (10, 9), "same")])
    assert s.lowest.name == "same"
    assert v == [True, True, True]


def test_spread_target_over_a_set_takes_the_worst_pair():
    good = _spread([100] * 8, [40] * 8)
    bad = _spread([100] * 8, [40] * 7 + [3])
    pairs = [_pair((1, 1), (1, 1), "g", (2048, 1088), good)]
    v, s = _verdicts(pairs)
    assert v[3] and s.targets[3].value == 40
    v, s = _verdicts([*pairs, _pair((1, 1), (1, 1), "b", (2048, 1088), bad)])
    assert not v[3] and s.targets[3].value == 3
    v, s = _verdicts([_pair((1, 1), (1, 1), "q", (2048, 1088), _spread([1] * 8, [1] * 8))])
    assert v[3] and s.targets[3].value is None  # no row-eighth to hold to the target
    assert len(_verdicts([_pair((1, 1), (1, 1))])[1].targets) == 3  # no 2048x1088 pair


def test_table_prints_every_target_with_its_verdict():
    s = quality_table.summarise_set("held_out", [_pair((10, 9), (20, 18))])
    text = quality_table.format_targets(s.targets)
    assert text.count("FAIL") == 1 and text.count("PASS") == 2  # 0.5: fails only in aggregate
    table = quality_table.format_set(s)
    assert "9/10 0.900" in table and "18/20 0.900" in table and "0.500" in table
