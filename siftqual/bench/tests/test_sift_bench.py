"""The keypoint core's bench arithmetic: per-frame engine utilisation and its table,
on hand-made counts (the RTL run itself is ``make bench``)."""

import pytest

from siftqual.bench import sift


def test_engine_utilisation_is_per_frame_differences_over_the_frame_span():
    engines = (2, 1, 1, 1)
    # Busy counts at two EOFs: octave -> engine (padded to the widest octave).
    counts = [
        [[50, 25], [10, 0], [0, 0], [4, 0]],
        [[150, 25], [60, 0], [0, 0], [4, 0]],
    ]
    # First pixel at 0, EOFs at 100 and 300: spans of 100 and 200 cycles.
    u = sift._engine_utilisation(counts, [100, 300], [0], engines)
    assert u[0] == [[0.5, 0.25], [0.1], [0.0], [0.04]]
    assert u[1] == [[0.5, 0.0], [0.25], [0.0], [0.0]]


def test_the_first_frame_starts_at_its_first_pixel():
    u = sift._engine_utilisation([[[10], [0], [0], [0]]], [110], [60], (1, 1, 1, 1))
    assert u[0][0] == [pytest.approx(0.2)]


def _figure(**kw: object) -> sift.SiftFigure:
    base: dict[str, object] = dict(
        width=64, height=32, engines=[2, 1, 1, 1], frames=1, records=[3],
        cycles_per_frame=2048.0, ratio_to_pixels=1.0, latency=[40], cycles_per_record=682.7,
        utilisation=[0.1, 0.0, 0.0, 0.0], engine_utilisation=[[[0.5, 0.25], [0.1], [0.0], [0.0]]],
        occupancy=[[[3, 40, 120], [1, 2, 9], [0, 0, 0], [0, 1, 1]]],
        peak_share=[0.5, 0.0, 0.0, 0.0], dropped=[0, 0, 0, 0], bit_exact=True, difference=None,
        sim_seconds=1.0, sim_cycles_per_second=2048.0,
    )  # fmt: skip
    base.update(kw)
    return sift.SiftFigure(**base)  # type: ignore[arg-type]


def test_table_names_each_photograph_and_engine_and_a_difference():
    text = sift.format_table(_figure(), 5e5)
    assert f"{sift.PHOTOS[0]:>10s} engines busy per octave: 50% 25%; 10%; 0%; 0%" in text
    assert "500 kcycles/s" in text
    assert "reorder store): 3/40/120, 1/2/9, 0/0/0, 0/1/1" in text
    assert "first difference" not in text
    bad = sift.format_table(_figure(bit_exact=False, difference="beat 3: column 4, model 5"), None)
    assert "NO" in bad and "first difference: beat 3: column 4, model 5" in bad
