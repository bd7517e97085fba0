"""`siftqual sim --block frontend CAPTURE.pcap --dump-stages` equals `siftqual model`.

The commands a user runs, end to end: a capture from `siftqual camera`
(real photographs, a lost packet in one frame), the RTL front end and the
RTL pyramid through `siftqual sim --dump-stages`, the model through
`siftqual model --dump-stages`; the stage files of both must be identical,
byte for byte in pixels and in every Gaussian and DoG layer (REQ-RX-13,
REQ-BAYER-4, REQ-GREY-1, REQ-DOG-1..5), and the status counters equal
(REQ-RX-15).
"""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from siftqual.cli import main

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

SIZE = "256x128"


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, int]:
    """(RTL output, model output, sim's exit status) on one capture."""
    d = tmp_path_factory.mktemp("capture")
    pcap = str(d / "c.pcap")
    images = ["skimage:astronaut", "skimage:coffee", "skimage:chelsea"]
    faults = ["--fault", "packet_id_gap@1", "--fault", "missing_trailer@2"]
    assert main(["camera", *images, "-o", pcap, "--size", SIZE, "--payload", "900", *faults]) == 0
    rc = main(["sim", "--block", "frontend", pcap, "-o", str(d / "rtl"), "--dump-stages"])
    assert main(["model", pcap, "-o", str(d / "model"), "--dump-stages"]) == 0
    return d / "rtl", d / "model", rc


def test_sim_capture_exits_0(runs: tuple[Path, Path, int]) -> None:
    """REQ-RX-12, REQ-RX-17: the last frame, closed by the end of the capture, included."""
    assert runs[2] == 0


@pytest.mark.parametrize("name", ["rgb.png", "grey.png", "bayer.npy"])
def test_stage_files_equal_the_model(runs: tuple[Path, Path, int], name: str) -> None:
    """REQ-RX-13, REQ-BAYER-2..4, REQ-GREY-1: every frame's stage file as the model's."""
    rtl, model, _ = runs
    frames = sorted(p.name for p in (model / "stages").iterdir())
    assert frames == sorted(p.name for p in (rtl / "stages").iterdir()) and len(frames) == 3
    for f in frames:
        a, b = rtl / "stages" / f / name, model / "stages" / f / name
        if name.endswith(".npy"):
            assert np.array_equal(np.load(a), np.load(b)), f
        else:
            x, y = (
                cv2.imread(str(a), cv2.IMREAD_UNCHANGED),
                cv2.imread(str(b), cv2.IMREAD_UNCHANGED),
            )
            assert x is not None and x.shape == y.shape and np.array_equal(x, y), f


def test_status_counters_equal_the_model(runs: tuple[Path, Path, int]) -> None:
    """REQ-RX-14, REQ-RX-15: every REQ-RX counter and every frame's flags as the model's."""
    rtl, model, _ = runs
    got = json.loads((rtl / "status.json").read_text())
    want = json.loads((model / "status.json").read_text())
    rx = {k: v for k, v in want["counters"].items() if k.startswith("rx_")}
    assert rx and {k: got["counters"][k] for k in rx} == rx
    assert rx["rx_packet_id_gap"] == 1 and rx["rx_missing_trailer"] == 1
    flags = [(f["frame"], f["block_id"], f["flags"]) for f in want["frames"]]
    assert [(f["frame"], f["block_id"], f["flags"]) for f in got["frames"]] == flags


def test_every_pyramid_layer_equals_the_model(runs: tuple[Path, Path, int]) -> None:
    """REQ-DOG-1..5: every Gaussian and DoG layer file of every frame, dtype and values."""
    rtl, model, _ = runs
    names = sorted(p.relative_to(model) for p in (model / "stages").rglob("*_o*_l*.npy"))
    assert len(names) == 3 * 4 * (6 + 5)
    assert names == sorted(p.relative_to(rtl) for p in (rtl / "stages").rglob("*_o*_l*.npy"))
    for n in names:
        a, b = np.load(rtl / n), np.load(model / n)
        assert a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b), n
    got = json.loads((rtl / "status.json").read_text())["pyramid"]
    assert got["difference"] is None and got["frames"] == 3
    w, h = (int(v) for v in SIZE.split("x"))
    assert got["cycles_per_frame"] == [w * h] * 3


def test_a_differing_layer_exits_1_naming_it(
    runs: tuple[Path, Path, int],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """REQ-DOG-4: a model that differs in one value of D[2][3] is named by layer and pixel."""
    from siftqual.dut.dog.dv import dog_run
    from siftqual.model.pyramid import build_pyramid

    def off_by_one(grey: np.ndarray) -> list:
        octaves = build_pyramid(grey)
        octaves[2].dog[3][5, 7] += 1
        return octaves

    monkeypatch.setattr(dog_run, "build_pyramid", off_by_one)
    pcap = next(runs[0].parent.glob("*.pcap"))
    assert (
        main(
            ["sim", "--block", "frontend", str(pcap), "-o", str(tmp_path / "rtl"), "--dump-stages"]
        )
        == 1
    )
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "frame 0 D[2][3] row 5 col 7" in err and "(1 values differ)" in err


def test_dump_stages_with_keypoints_is_a_one_line_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """REQ-DOG-1: --dump-stages runs the pyramid on a capture's frames; a keypoint file has none."""
    kp = tmp_path / "keypoints.jsonl"
    kp.write_text("")
    assert main(["sim", str(kp), "-o", str(tmp_path / "o"), "--dump-stages"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--dump-stages" in err[0]
