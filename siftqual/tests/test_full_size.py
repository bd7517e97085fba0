"""Nightly: the default 2048x1088 sensor end to end (make test-slow)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from siftqual.cli import main

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim


@pytest.mark.slow
def test_full_size_stream(tmp_path: Path) -> None:
    """REQ-SYS-1, REQ-RX-13, REQ-MATCH-1: three 2048x1088 frames through camera and model."""
    cap = tmp_path / "cam.pcap"
    assert (
        main(["camera", "skimage:astronaut", "skimage:astronaut", "skimage:coffee", "-o", str(cap)])
        == 0
    )
    out = tmp_path / "out"
    assert main(["model", str(cap), "-o", str(out)]) == 0
    frames = [json.loads(s) for s in (out / "frames.jsonl").read_text().splitlines()]
    assert [f["flags"] for f in frames] == [0, 0, 0]
    assert all(f["kp_stored"] == min(490, f["kp_in"] - f["kp_suppressed"]) for f in frames)
    assert frames[1]["matches"] == frames[1]["kp_stored"]  # an identical frame matches itself
