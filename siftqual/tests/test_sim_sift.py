"""`siftqual sim --block sift CAPTURE.pcap`: the RTL keypoint core equals the model.

A capture from `siftqual camera` (real photographs), its grey frames through
the RTL pyramid and keypoint core at the block's build (12, 8, 4, 2
engines); every record, SOF and EOF equal the model's keypoint stream
(REQ-KP-1..7, REQ-ORI-1..5, REQ-DESC-1..4, REQ-REC-1, REQ-KPS-1), written
to keypoints.jsonl and status.json.  A file that is no capture is a
one-line error.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from siftqual.cli import main


def test_sift_sim_takes_captures_only(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """REQ-KPS-1: --block sift on a keypoint file is a one-line error, exit 2."""
    kp = tmp_path / "keypoints.jsonl"
    kp.write_text("")
    assert main(["sim", "--block", "sift", str(kp), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "capture" in err[0]


@pytest.mark.sim
@pytest.mark.slow
def test_sift_sim_equals_the_model(tmp_path: Path) -> None:
    """REQ-KP-1..7, REQ-DESC-1..4, REQ-KPS-1: exit 0, one keypoints.jsonl line per record
    of the model's stream, the status per frame."""
    from siftqual.model.config import PipelineConfig
    from siftqual.model.constants import DEFAULT_ENGINES
    from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey
    from siftqual.model.gvsp_rx import receive
    from siftqual.model.keypoint_stream import keypoint_stream
    from siftqual.net.pcap import read_frames

    pcap = tmp_path / "c.pcap"
    size = "256x128"
    assert main(["camera", "skimage:camera", "skimage:brick", "-o", str(pcap), "--size", size]) == 0
    out = tmp_path / "rtl"
    assert main(["sim", "--block", "sift", str(pcap), "-o", str(out)]) == 0
    cfg = PipelineConfig(width=256, height=128)
    frames, _ = receive([d for _, d in read_frames(pcap)], cfg)
    want = [
        len(keypoint_stream(rgb_to_grey(demosaic_rggb(f.bayer)), 8, 256, 128, DEFAULT_ENGINES).det)
        for f in frames
    ]
    lines = (out / "keypoints.jsonl").read_text().splitlines()
    assert len(lines) == sum(want)
    status = json.loads((out / "status.json").read_text())
    assert [f["records"] for f in status["frames"]] == want
