"""The command line: outputs of `camera` and `model`, one-line errors (REQ-CAM-3)."""

from __future__ import annotations

import json
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from siftqual.cli import main
from siftqual.model.record import from_hex, unpack
from siftqual.net.pcap import read_frames

SIZE = "160x96"


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    """The console entry point in a child process, as a user runs it."""
    return subprocess.run(
        [sys.executable, "-m", "siftqual.cli", *args], capture_output=True, text=True, check=False
    )


@pytest.fixture(scope="module")
def capture(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Three frames of a real photograph (REQ-CAM-1..3)."""
    out = tmp_path_factory.mktemp("cam") / "cam.pcap"
    rc = main(
        [
            "camera",
            "skimage:astronaut",
            "skimage:astronaut",
            "skimage:chelsea",
            "-o",
            str(out),
            "--size",
            SIZE,
        ]
    )
    assert rc == 0
    return out


@pytest.fixture(scope="module")
def model_out(capture: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("model")
    assert main(["model", str(capture), "-o", str(out), "--dump-stages"]) == 0
    return out


def test_model_writes_every_output(model_out: Path) -> None:
    """REQ-STAT-1, REQ-TX-1: keypoints, matches, frames, tx.pcap, status, stages."""
    for name in ("keypoints.jsonl", "matches.jsonl", "frames.jsonl", "tx.pcap", "status.json"):
        assert (model_out / name).is_file(), name
    frames = [json.loads(line) for line in (model_out / "frames.jsonl").read_text().splitlines()]
    assert [f["frame"] for f in frames] == [0, 1, 2]
    status = json.loads((model_out / "status.json").read_text())
    assert status["counters"]["rx_frames"] == 3
    assert status["counters"]["frames_out"] == 3
    assert status["config"]["width"] == 160
    stage = model_out / "stages" / "frame_00000"
    for name in ("rgb.png", "grey.png", "gauss_o0_l0.npy", "dog_o3_l4.npy"):
        assert (stage / name).is_file(), name
    assert np.load(stage / "gauss_o1_l0.npy").shape == (48, 80)
    assert read_frames(model_out / "tx.pcap")


def test_keypoint_lines_are_consistent(model_out: Path) -> None:
    """REQ-REC-1, REQ-REC-2: the record hex decodes to the line's own fields."""
    lines = (model_out / "keypoints.jsonl").read_text().splitlines()
    assert lines, "a real photograph gives keypoints"
    for line in lines[:50]:
        kp = json.loads(line)
        rec = unpack(from_hex(kp["record"])[None, :])
        assert rec.x[0] == kp["x"] and rec.y[0] == kp["y"] and rec.octave[0] == kp["octave"]
        assert rec.desc[0].tolist() == kp["descriptor"]
        assert rec.orient[0] == kp["orientation"] >> 3
        assert (kp["slot"] is None) == (kp["fate"] != "stored")


def test_identical_frames_match_themselves(model_out: Path) -> None:
    """REQ-MATCH-1, REQ-MATCH-6: frame 1 repeats frame 0, so stored keypoints match at d=0."""
    ms = [json.loads(line) for line in (model_out / "matches.jsonl").read_text().splitlines()]
    f1 = [m for m in ms if m["frame"] == 1]
    assert f1 and all(m["distance"] == 0 for m in f1)
    assert all((m["x"], m["y"]) == (m["prev_x"], m["prev_y"]) for m in f1)
    assert not [m for m in ms if m["frame"] == 0], "the first frame has no matches"


def _hand_built_capture(path: Path, w: int, h: int, payload: int) -> None:
    """A GVSP capture written with struct alone: no code of this project."""
    rng = np.random.default_rng(7)
    image = rng.integers(0, 256, (h, w), dtype=np.uint8).tobytes()

    def eth(udp_payload: bytes) -> bytes:
        udp = struct.pack(">HHHH", 40000, 20202, 8 + len(udp_payload), 0) + udp_payload
        ip = bytearray(
            struct.pack(
                ">BBHHHBBH4s4s",
                0x45,
                0,
                20 + len(udp),
                0,
                0,
                64,
                17,
                0,
                bytes([10, 0, 0, 2]),
                bytes([10, 0, 0, 1]),
            )
        )
        s = sum(struct.unpack(">10H", ip))
        s = (s & 0xFFFF) + (s >> 16)
        s = (s & 0xFFFF) + (s >> 16)
        ip[10:12] = struct.pack(">H", ~s & 0xFFFF)
        return b"\xff" * 6 + b"\x02" * 6 + b"\x08\x00" + bytes(ip) + udp

    pkts = [
        eth(
            struct.pack(">HHBBH", 0, 7, 1, 0, 0)
            + struct.pack(">HHIIIIIIIHH", 0, 1, 0, 0, 0x01080009, w, h, 0, 0, 0, 0)
        )
    ]
    n = (len(image) + payload - 1) // payload
    for i in range(n):
        chunk = image[i * payload : (i + 1) * payload]
        pid = i + 1
        pkts.append(eth(struct.pack(">HHBBH", 0, 7, 3, pid >> 16, pid & 0xFFFF) + chunk))
    pkts.append(eth(struct.pack(">HHBBH", 0, 7, 2, 0, n + 1) + struct.pack(">HHI", 0, 1, h)))
    with open(path, "wb") as f:
        f.write(struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, 65535, 1))
        for k, p in enumerate(pkts):
            f.write(struct.pack("<IIII", 1, k, len(p), len(p)) + p)


def test_model_on_hand_built_capture(tmp_path: Path) -> None:
    """REQ-RX-7, REQ-RX-9, REQ-RX-13: a foreign capture (payload 1000, UDP checksum 0)."""
    cap = tmp_path / "foreign.pcap"
    _hand_built_capture(cap, 128, 64, 1000)
    r = run_cli("model", str(cap), "-o", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    frames = [json.loads(s) for s in (tmp_path / "out" / "frames.jsonl").read_text().splitlines()]
    assert len(frames) == 1 and frames[0]["flags"] == 0 and frames[0]["block_id"] == 7
    stats = json.loads((tmp_path / "out" / "status.json").read_text())["counters"]
    assert stats["rx_frames"] == 1 and stats["rx_frames_flagged"] == 0


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("model", "/nonexistent.pcap", "-o", "x"), "nonexistent"),
        (("camera", "/nonexistent.png", "-o", "x.pcap"), "nonexistent"),
        (("camera", "skimage:nosuchimage", "-o", "x.pcap"), "nosuchimage"),
        (("camera", "skimage:astronaut", "-o", "x.pcap", "--size", "100x100"), "multiples of 16"),
        (("camera", "skimage:astronaut", "-o", "x.pcap", "--fault", "bogus"), "unknown fault"),
        (("model", "x.pcap", "-o", "o", "--bogus-option"), "bogus"),
        (("frobnicate",), "frobnicate"),
    ],
)
def test_user_errors_are_one_line(args: tuple[str, ...], needle: str, tmp_path: Path) -> None:
    """A user's mistake: one line on stderr, status 2, no traceback."""
    r = subprocess.run(
        [sys.executable, "-m", "siftqual.cli", *args],
        capture_output=True,
        text=True,
        check=False,
        cwd=tmp_path,
    )
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("siftqual: error:") and needle in lines[0]
    assert "Traceback" not in r.stderr


def test_garbage_pcap_is_one_line(tmp_path: Path) -> None:
    """A file that is not a capture is refused in one line."""
    bad = tmp_path / "bad.pcap"
    bad.write_bytes(b"this is not a pcap file at all")
    r = run_cli("model", str(bad), "-o", str(tmp_path / "o"))
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "Traceback" not in r.stderr


def test_capture_without_leader_is_one_line(tmp_path: Path) -> None:
    """--size auto on a capture without any BayerRG8 leader names the fix."""
    empty = tmp_path / "empty.pcap"
    empty.write_bytes(struct.pack("<IHHiIII", 0xA1B2C3D4, 2, 4, 0, 0, 65535, 1))
    r = run_cli("model", str(empty), "-o", str(tmp_path / "o"))
    assert r.returncode == 2 and "--size" in r.stderr


def test_rgb_stage_is_the_rgb_output(model_out: Path) -> None:
    """REQ-BAYER-4: the RGB stream written by --dump-stages is OpenCV's demosaic."""
    import cv2

    stage = model_out / "stages" / "frame_00002"
    bayer = np.load(stage / "bayer.npy")
    rgb = cv2.cvtColor(cv2.imread(str(stage / "rgb.png")), cv2.COLOR_BGR2RGB)
    assert np.array_equal(rgb, cv2.cvtColor(bayer, cv2.COLOR_BayerRGGB2RGB))
    grey = cv2.imread(str(stage / "grey.png"), cv2.IMREAD_UNCHANGED)
    assert np.array_equal(grey, cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY))


def test_register_options_reach_the_model(capture: Path, tmp_path: Path) -> None:
    """REQ-SYS-3: register options set the registers; out-of-range values saturate."""
    out = tmp_path / "o"
    assert main(["model", str(capture), "-o", str(out), "--feature-limit", "5"]) == 0
    frames = [json.loads(s) for s in (out / "frames.jsonl").read_text().splitlines()]
    assert all(f["kp_stored"] <= 5 for f in frames)
    assert any(f["kp_over_limit"] > 0 for f in frames)
    assert main(["model", str(capture), "-o", str(out), "--feature-limit", "99999"]) == 0
    status = json.loads((out / "status.json").read_text())
    assert status["config"]["feature_limit"] == 4096
    assert status["counters"]["stat_cfg_clamped"] == 1
