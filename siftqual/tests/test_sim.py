"""`siftqual sim`: the RTL matching core equals the model on real-image streams.

REQ-MATCH-1..8, REQ-TX-1..9, REQ-STAT-1 on match_top through the plain
Verilator C++ harness; the model's own output files are the reference.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from siftqual.cli import main

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

SIZE = "256x192"
# Limit 32 keeps the run short and makes real frames overflow it (REQ-MATCH-3).
REGS = ["--feature-limit", "32"]


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "siftqual.cli", *args],
        capture_output=True,
        text=True,
        check=False,
        cwd=cwd,
    )


@pytest.fixture(scope="module")
def model_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The model on four frames of two real photographs (each repeated: real matches)."""
    if "model" not in _ONCE:
        _ONCE["model"] = _model_dir(tmp_path_factory)
    return _ONCE["model"]


# Cached per process: an xdist worker tears module and session fixtures down
# whenever its queue runs dry (nextitem None) and sets them up again for its
# next batch; the cache keeps the expensive run to one per worker.
_ONCE: dict[str, Path] = {}


def _model_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("sim")
    cap = root / "cam.pcap"
    imgs = ["skimage:astronaut", "skimage:astronaut", "skimage:coffee", "skimage:coffee"]
    assert main(["camera", *imgs, "-o", str(cap), "--size", SIZE]) == 0
    out = root / "model"
    assert main(["model", str(cap), "-o", str(out), *REGS]) == 0
    return out


def _lines(p: Path) -> list[str]:
    return p.read_text().splitlines()


@pytest.mark.parametrize("stall", [0, 60])
def test_sim_equals_model(model_dir: Path, tmp_path: Path, stall: int) -> None:
    """REQ-MATCH-1..8, REQ-TX-9: identical matches, packets, counters; also with backpressure."""
    out = tmp_path / "rtl"
    r = run_cli(
        "sim",
        str(model_dir / "keypoints.jsonl"),
        "-o",
        str(out),
        "--limit-max",
        "64",
        "--stall",
        str(stall),
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert "identical" in r.stdout
    assert _lines(out / "matches.jsonl") == _lines(model_dir / "matches.jsonl")
    assert (out / "tx.pcap").read_bytes() == (model_dir / "tx.pcap").read_bytes()
    rtl = json.loads((out / "status.json").read_text())["counters"]
    model = json.loads((model_dir / "status.json").read_text())["counters"]
    for k in (
        "kp_in",
        "kp_suppressed",
        "kp_over_limit",
        "kp_stored",
        "matches_out",
        "frames_out",
        "tx_packets",
        "tx_bytes",
    ):
        assert rtl[k] == model[k], k
    assert rtl["kp_over_limit"] > 0, "the limit must bite in this workload"
    assert json.loads(_lines(model_dir / "matches.jsonl")[0])["frame"] >= 1


def test_sim_names_the_first_difference(model_dir: Path, tmp_path: Path) -> None:
    """REQ-TX-7: a difference from the model's files exits 1 and names the field."""
    src = tmp_path / "tampered"
    src.mkdir()
    for name in ("keypoints.jsonl", "frames.jsonl", "status.json"):
        (src / name).write_bytes((model_dir / name).read_bytes())
    pcap = bytearray((model_dir / "tx.pcap").read_bytes())
    pcap[24 + 16 + 18] ^= 0x01  # first packet's IPv4 identification
    (src / "tx.pcap").write_bytes(bytes(pcap))
    r = run_cli("sim", str(src / "keypoints.jsonl"), "-o", str(tmp_path / "o"), "--limit-max", "64")
    assert r.returncode == 1
    assert "packet 0 byte 18 (IPv4 identification)" in r.stderr


@pytest.mark.parametrize(
    ("content", "needle"),
    [("{not json\n", "not JSON"), ('{"frame": 0}\n', "malformed")],
)
def test_sim_bad_input_is_one_line(tmp_path: Path, content: str, needle: str) -> None:
    """A malformed keypoints file is refused in one line, status 2."""
    kp = tmp_path / "keypoints.jsonl"
    kp.write_text(content)
    r = run_cli("sim", str(kp), "-o", str(tmp_path / "o"))
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and needle in r.stderr
    assert "Traceback" not in r.stderr


def test_sim_missing_file(tmp_path: Path) -> None:
    r = run_cli("sim", str(tmp_path / "nope.jsonl"), "-o", str(tmp_path / "o"))
    assert r.returncode == 2 and "no such file" in r.stderr
