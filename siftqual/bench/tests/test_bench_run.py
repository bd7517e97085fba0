"""The quick bench's quality section end to end, and the spread of a real pair."""

import contextlib
import io
import json

import numpy as np
import pytest

from siftqual.bench import datasets, quality, run, sets
from siftqual.bench.pairs import PairSpec, Transform

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        report = run.main(out, full=False, sections=("quality",))
    return report, json.loads((out / "bench.json").read_text()), text.getvalue()


def test_quick_bench_writes_every_quality_key(quick):
    report, js, _ = quick
    assert js["mode"] == "quick" and js["speed"] is None
    q = js["quality"]
    assert set(q["methods"]) == {"model", "opencv"}
    assert q["model_reset_values"]["feature_limit"] == 490
    n_pairs = sum(len(v) for v in sets.homography_sets(full=False).values()) + 1
    assert len(q["pairs"]) == n_pairs
    assert set(q["sets"]) == {sets.TUNING, sets.HELD_OUT, sets.STEREO}
    for p in q["pairs"]:
        for m in ("model", "opencv"):
            assert {"matches", "correct", "precision", "ci95"} <= set(p["methods"][m])
        assert set(p["keypoints"]) == {"model_detected", "model_stored", "opencv"}
        assert (p["transform"] is None) == (p["set"] == sets.STEREO)
    for s in q["sets"].values():
        assert {"all", "ratio_correct"} <= set(s["aggregate"]) | set(s["aggregate"]["all"])
        assert len(s["targets"]) == 3  # no 2048x1088 pair in the quick sets
    assert q["spread"] == []
    assert js["quality_held_out"] == q["sets"][sets.HELD_OUT]
    assert len(js["targets"]) == 9 and all("pass" in t and "set" in t for t in js["targets"])
    assert report["elapsed_s"]["quality"] > 0


def test_quick_bench_figures_are_sound(quick):
    _, js, _ = quick
    for name, s in js["quality"]["sets"].items():
        agg = s["aggregate"]["all"]
        # The ground truth works: OpenCV's matches on these easy pairs are mostly correct.
        assert agg["opencv"]["precision"] > 0.8, name
        assert agg["model"]["correct"] > 0, name
        lo, hi = agg["model"]["ci95"]
        assert lo <= agg["model"]["precision"] <= hi
        ratio = agg["model"]["correct"] / agg["opencv"]["correct"]
        assert agg["ratio_correct"] == pytest.approx(ratio)
        target = s["targets"][0]
        assert target["pass"] == (ratio >= 0.8)


def test_quick_bench_prints_the_table_and_targets(quick):
    _, js, text = quick
    assert "feature_limit 490" in text and "cv2.cvtColor(RGB2GRAY)" in text
    verdicts = [ln.split()[0] for ln in text.splitlines() if ln.startswith("  PASS  ")]
    verdicts += [ln.split()[0] for ln in text.splitlines() if ln.startswith("  FAIL  ")]
    assert len(verdicts) == len(js["targets"]) == 9
    assert text.count("FAIL  ") == sum(not t["pass"] for t in js["targets"])
    for p in js["quality"]["pairs"]:
        m = p["methods"]["model"]
        assert f"{p['name']} " in text and f"{m['correct']}/{m['matches']}" in text


def test_sections_are_checked_and_skipped_ones_are_null(tmp_path):
    report = run.main(tmp_path, full=False, sections=())
    assert report["quality"] is None and report["targets"] == []
    with pytest.raises(ValueError):
        run.main(tmp_path, full=False, sections=("nonsense",))


def test_spread_of_a_real_pair_counts_what_the_pair_reports():
    spec = PairSpec("astronaut", Transform(10.0, 1.1), 640, 480)
    p = datasets.make_spec_pair(spec)
    r = quality.evaluate_pair(
        "tuning", spec.name, p.frame0, p.frame1, quality.homography_judge(p.hs), with_spread=True
    )
    s, kp = r.spread, r.keypoints
    assert s is not None
    for axis in (s.rows, s.cols):
        assert sum(axis["detected"]) == kp["model_detected"]
        assert sum(axis["stored"]) == kp["model_stored"]
        assert sum(axis["opencv_keypoints"]) == kp["opencv"]
        assert sum(axis["model_correct"]) == r.scores["model"].correct
        assert sum(axis["opencv_correct"]) == r.scores["opencv"].correct
    assert all(np.greater_equal(s.rows["detected"], s.rows["stored"]))
    assert r.to_dict()["spread"]["rows"] == s.rows


def test_total_time_includes_every_section(tmp_path, monkeypatch):
    """The bench's total is taken after its last section, the pyramid's included (a
    stand-in measurement of known length keeps the test free of RTL builds)."""
    import time

    from siftqual.bench import dog as pyramid

    def slow_measure(*args, **kwargs):
        time.sleep(0.3)
        return []

    monkeypatch.setattr(pyramid, "measure", slow_measure)
    monkeypatch.setattr(pyramid, "matcher_speed", lambda: 1.0)
    monkeypatch.setattr(pyramid, "format_table", lambda figs, cps: "")
    report = run.main(tmp_path, full=False, sections=("dog",))
    elapsed = report["elapsed_s"]
    assert elapsed["dog"] >= 0.3
    assert elapsed["total"] >= elapsed["dog"]
