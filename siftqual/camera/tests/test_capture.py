"""Images to capture file (REQ-CAM-1..4) and image loading."""

import shutil
import subprocess

import cv2
import numpy as np
import pytest
from PIL import Image

from siftqual.camera.capture import (
    builtin_image,
    images_to_pcap,
    load_image,
    motorcycle_disparity,
)
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig
from siftqual.model.gvsp_rx import MISSING_DATA, receive
from siftqual.net.pcap import read_frames

CFG = PipelineConfig(width=160, height=96)
RNG = np.random.default_rng(9)


def test_images_to_pcap_round_trip(tmp_path):
    """REQ-CAM-1..4: images of any size are fitted, mosaicked, streamed with the
    requested fault, and the receiver gets exactly the expected mosaics back."""
    imgs = [
        RNG.integers(0, 256, (500, 741, 3), dtype=np.uint8),
        RNG.integers(0, 256, (48, 100), dtype=np.uint8),
        RNG.integers(0, 65536, (120, 160, 3), dtype=np.uint16),
    ]
    p = tmp_path / "s.pcap"
    info = images_to_pcap(imgs, p, CFG, payload_size=1000, faults={1: ["packet_id_gap"]})
    frames = read_frames(p)
    assert len(frames) == info.packets == 3 * (16 + 2) - 1
    ts = [t for t, _ in frames]
    assert ts[0] == 0.0 and ts[18] == pytest.approx(0.041667, abs=1e-6)
    assert info.duration_s == pytest.approx(ts[-1], abs=1e-6)
    out, c = receive([f for _, f in frames], CFG)
    want = [mosaic_rggb(fit_image(im, 160, 96)) for im in imgs]
    assert [f.flags for f in out] == [0, MISSING_DATA, 0]
    assert np.array_equal(out[0].bayer, want[0]) and np.array_equal(out[2].bayer, want[2])
    assert c.rx_packet_id_gap == 1
    assert [(t.resized_width, t.resized_height) for t in info.transforms] == [
        (160, 108),
        (200, 96),
        (160, 120),
    ]
    with pytest.raises(SiftqualError, match="fault on image 3"):
        images_to_pcap(imgs, p, CFG, faults={3: ["arp"]})


def test_load_image_formats(tmp_path):
    """REQ-CAM-1: PNG (8/16-bit, grey, RGBA), JPEG, TIFF and GIF load in RGB(A) order."""
    rgb = RNG.integers(0, 256, (20, 30, 3), dtype=np.uint8)
    cv2.imwrite(str(tmp_path / "a.png"), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    assert np.array_equal(load_image(tmp_path / "a.png"), rgb)
    rgba = RNG.integers(0, 256, (20, 30, 4), dtype=np.uint8)
    cv2.imwrite(str(tmp_path / "b.png"), cv2.cvtColor(rgba, cv2.COLOR_RGBA2BGRA))
    assert np.array_equal(load_image(str(tmp_path / "b.png")), rgba)
    w = RNG.integers(0, 65536, (20, 30), dtype=np.uint16)
    cv2.imwrite(str(tmp_path / "c.png"), w)
    got = load_image(tmp_path / "c.png")
    assert got.dtype == np.uint16 and np.array_equal(got, w)
    cv2.imwrite(str(tmp_path / "d.tif"), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    assert np.array_equal(load_image(tmp_path / "d.tif"), rgb)
    cv2.imwrite(str(tmp_path / "e.jpg"), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    assert load_image(tmp_path / "e.jpg").shape == (20, 30, 3)
    red = np.zeros((8, 8, 3), np.uint8)
    red[..., 0] = 255
    Image.fromarray(red).save(tmp_path / "f.gif")
    g = load_image(tmp_path / "f.gif")
    assert g.shape[:2] == (8, 8) and (g[..., 0] == 255).all() and not g[..., 1:3].any()


def test_load_image_errors(tmp_path):
    """REQ-CAM-1: missing, empty, non-image files and directories are one-line errors."""
    with pytest.raises(SiftqualError, match="no such image file"):
        load_image(tmp_path / "none.png")
    (tmp_path / "empty.png").write_bytes(b"")
    (tmp_path / "junk.png").write_bytes(b"this is not an image" * 10)
    for name in ("empty.png", "junk.png"):
        with pytest.raises(SiftqualError, match="not a readable image"):
            load_image(tmp_path / name)
    with pytest.raises(SiftqualError, match="directory"):
        load_image(tmp_path)


def test_builtin_images():
    """REQ-CAM-1: skimage:NAME pictures, including the stereo motorcycle pair."""
    assert builtin_image("astronaut").shape == (512, 512, 3)
    left = load_image("skimage:motorcycle_left")
    right = load_image("skimage:motorcycle_right")
    assert left.shape == right.shape == (500, 741, 3) and not np.array_equal(left, right)
    assert motorcycle_disparity().shape == (500, 741)
    assert load_image("skimage:camera").ndim == 2
    with pytest.raises(SiftqualError, match="unknown built-in image"):
        load_image("skimage:nope")


@pytest.mark.skipif(shutil.which("tshark") is None, reason="tshark not installed")
def test_tshark_dissects_capture(tmp_path):
    """REQ-CAM-3: Wireshark's own GVSP dissector reads our capture: formats, block and
    packet ids, leader fields, and good IPv4/UDP checksums."""
    p = tmp_path / "t.pcap"
    img = RNG.integers(0, 256, (96, 160, 3), dtype=np.uint8)
    images_to_pcap([img, img], p, CFG)
    fields = [
        "gvsp.format",
        "gvsp.blockid16",
        "gvsp.packetid24",
        "gvsp.pixel",
        "gvsp.sizex",
        "gvsp.sizey",
        "gvsp.timestamp",
        "ip.checksum.status",
        "udp.checksum.status",
    ]
    cmd = [
        "tshark",
        "-r",
        str(p),
        "-d",
        "udp.port==20202,gvsp",
        "-o",
        "ip.check_checksum:TRUE",
        "-o",
        "udp.check_checksum:TRUE",
        "-T",
        "fields",
        "-E",
        "separator=,",
    ]
    for f in fields:
        cmd += ["-e", f]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=60, check=True)
    rows = [line.split(",") for line in res.stdout.splitlines()]
    n = -(-160 * 96 // 1464)
    assert len(rows) == 2 * (n + 2)
    assert [int(r[0], 16) for r in rows[: n + 2]] == [1] + [3] * n + [2]
    assert [int(r[1]) for r in rows] == [1] * (n + 2) + [2] * (n + 2)
    assert [int(r[2]) for r in rows[: n + 2]] == list(range(n + 2))
    lead = rows[n + 2]
    assert int(lead[3], 16) == 0x01080009 and lead[4:6] == ["160", "96"]
    assert int(lead[6], 16) == 41666667
    assert all(r[7] == "1" and r[8] == "1" for r in rows)  # 1 = Good
