"""The pyuvm tests of the keypoint core pass at 256 x 128 (engines 2, 1, 1, 1).

REQ-KP-1..7, REQ-ORI-1..5, REQ-DESC-1..4, REQ-REC-1, REQ-KPS-1/3/4: sift_core_tb
(dog_pyramid into sift_core) takes grey frames through the grey agent; every beat
of every complete frame equals siftqual.model.keypoint_stream's (SOF, each record
with its score, EOF with the flags and KP_OVERFLOW), a cut frame's beats are the
model's SOF and some of its records in order, nothing else comes.  The build is
the smoke entry's (uvm_sift_smoke, dut/sift/dv/testlist.yaml); one simulator run
per suite (runner.run_once).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from siftqual.coverage.functional import read_xml
from siftqual.dut.dv.fcov import COVERAGE_DIR_ENV
from siftqual.uvm_env.env.runner import Result, run_once
from siftqual.uvm_env.env.sift_tests import SMALL

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).  The main
#: sequences run in make test: the block has no testplan yet, so make qualify's smoke
#: regression does not run its environment; the longer suites are the nightly set's.
pytestmark = pytest.mark.sim

#: The smoke entry's build: engines few enough that the credit rule drops (REQ-KP-7).
PARAMS = SMALL
#: make test's: every main sequence, a frame or two each.
MAIN = "SiftMainSequencesTest"
#: The longer suites (make test-slow; nightly in the regression).
SLOW = [
    "SiftSmokeTest",
    "SiftPatternTest",
    "SiftBackPressureTest",
    "SiftIdleTest",
    "SiftResetTest",
    "SiftEarlySofTest",
]


@pytest.fixture(scope="module")
def main_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Result, Path]:
    """The main sequences' run, with its coverage as JSON and as the database."""
    out = tmp_path_factory.mktemp("sift_env")
    env = {"SIFTQUAL_UVM_COVERAGE": str(out / "{test}.json"), COVERAGE_DIR_ENV: str(out / "db")}
    return run_once("sift", [MAIN], PARAMS, seed=5, env=env), out


def test_main_sequences_pass(main_run: tuple[Result, Path]) -> None:
    """REQ-KPS-1/3, REQ-KP-7, REQ-SYS-2: photographs back to back, back-pressure, idle
    input, an early start and a reset in mid-frame: the pyuvm test passes."""
    main_run[0].assert_passed(MAIN, 1)


def test_coverage_counts_the_corners_seen(main_run: tuple[Result, Path]) -> None:
    """REQ-KP-1, REQ-ORI-5, REQ-KP-7, REQ-KPS-3: the covergroups count what the
    scoreboard checked (octave 0 layer 1, second orientations, KP_OVERFLOW frames, a
    frame cut by each cause), and the run's database holds both groups for the merge."""
    result, out = main_run
    result.assert_passed(MAIN, 1)
    hits = json.loads((out / f"{MAIN}.json").read_text())["hits"]
    kp, frame = hits["sift_keypoint"], hits["sift_frame"]
    for name in ("octave_x_layer.0/1", "orientation.first", "orientation.second"):
        assert kp[name] > 0, (name, kp)
    for name in ("fate.complete", "fate.early_sof", "fate.reset", "keypoints.some"):
        assert frame[name] > 0, (name, frame)
    # Photographs at this size lose keypoints to 2 octave-0 engines (REQ-KP-7).
    assert frame["overflow.kp_overflow"] > 0, frame
    # One row sample and one fate per frame checked.
    rows = sum(frame[f"row.{b}"] for b in ("none", "one", "several"))
    assert rows == sum(frame[f"fate.{b}"] for b in ("complete", "early_sof", "reset")), frame
    (db,) = sorted((out / "db").glob("*.xml"))
    groups = {g["name"]: g for g in read_xml(db)}
    assert {"sift_keypoint", "sift_frame"} <= set(groups), sorted(groups)
    assert groups["sift_frame"]["coverage"] > 0


@pytest.mark.slow
@pytest.mark.parametrize("test", SLOW)
def test_pyuvm_test_passes(test: str) -> None:
    """REQ-KP-1..7, REQ-ORI-1..5, REQ-DESC-1..4, REQ-KPS-1/3/4: the pyuvm test passes,
    every beat of every complete frame equal to the model's and nothing else."""
    run_once("sift", SLOW, PARAMS, seed=5).assert_passed(test, len(SLOW))
