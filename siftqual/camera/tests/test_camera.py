"""GVSP camera simulator (REQ-CAM-3), cross-checked with dpkt and the receiver model."""

import struct

import dpkt
import numpy as np
import pytest

from siftqual.camera.camera import (
    CAMERA_IP,
    CAMERA_MAC,
    DUT_IP,
    DUT_MAC,
    FRAME_INTERVAL_NS,
    GvspCamera,
    line_rate_schedule,
    wire_time_ns,
)
from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig
from siftqual.model.gvsp_rx import receive

CFG = PipelineConfig(width=128, height=64)
RNG = np.random.default_rng(11)
MOSAICS = [RNG.integers(0, 256, (64, 128), dtype=np.uint8) for _ in range(3)]


def _udp_checksum_ok(ip) -> bool:
    """Verify with dpkt's own checksum routines (independent of our checksum module)."""
    raw_udp = bytes(ip.data)
    pseudo = struct.pack(">4s4sxBH", ip.src, ip.dst, 17, len(raw_udp))
    s = dpkt.in_cksum_add(0, pseudo)
    s = dpkt.in_cksum_add(s, raw_udp)
    return dpkt.in_cksum_done(s) == 0


def test_packets_cross_checked_with_dpkt():
    """REQ-CAM-3: every packet parses with dpkt.ethernet.Ethernet as IPv4/UDP from the
    camera to the DUT, DF, TTL 64, valid IPv4 (dpkt recomputes the same) and UDP checksums."""
    cam = GvspCamera(CFG)
    frames, _ = cam.stream(MOSAICS[:2])
    assert len(frames) == 2 * (cam.packets_per_block + 2)
    for k, raw in enumerate(frames):
        e = dpkt.ethernet.Ethernet(raw)
        assert (e.src, e.dst, e.type) == (CAMERA_MAC, DUT_MAC, dpkt.ethernet.ETH_TYPE_IP)
        ip = e.data
        assert isinstance(ip, dpkt.ip.IP) and isinstance(ip.data, dpkt.udp.UDP)
        assert (ip.v, ip.hl, ip.ttl, ip.df, ip.mf, ip.offset) == (4, 5, 64, 1, 0, 0)
        assert (ip.src, ip.dst, ip.id) == (CAMERA_IP, DUT_IP, k)
        assert dpkt.in_cksum(bytes(ip)[: ip.hl * 4]) == 0
        assert (ip.data.sport, ip.data.dport) == (50000, CFG.rx_udp_port)
        assert ip.data.sum != 0 and _udp_checksum_ok(ip)
        assert ip.data.ulen == len(ip.data)


def test_gvsp_layout_of_a_block():
    """REQ-CAM-3: leader (id 0, timestamp k * 41666667 ns, BayerRG8 W x H), payload
    1..N of P bytes (the last shorter), trailer N+1 padded to 60 bytes; data in raster
    order; block ids from 1."""
    cam = GvspCamera(CFG, payload_size=1464)
    n = cam.packets_per_block
    assert n == 6  # 5 * 1464 + 872
    blocks = [cam.block(m) for m in MOSAICS[:2]]
    for k, blk in enumerate(blocks):
        g = [dpkt.ethernet.Ethernet(f).data.data.data for f in blk]
        hdr = [struct.unpack(">HHBBH", p[:8]) for p in g]
        assert [(h[0], h[1], h[2]) for h in hdr] == [(0, k + 1, 1)] + [(0, k + 1, 3)] * n + [
            (0, k + 1, 2)
        ]
        assert [(h[3] << 16) | h[4] for h in hdr] == list(range(n + 2))
        lead = struct.unpack(">HHIIIIIIIHH", g[0][8:44])
        ts = (lead[2] << 32) | lead[3]
        assert ts == k * FRAME_INTERVAL_NS
        assert lead[:2] == (0, 1) and lead[4:] == (0x01080009, 128, 64, 0, 0, 0, 0)
        sizes = [len(p) - 8 for p in g[1:-1]]
        assert sizes == [1464] * 5 + [872]
        assert b"".join(p[8:] for p in g[1:-1]) == MOSAICS[k].tobytes()
        assert struct.unpack(">HHI", g[-1][8:]) == (0, 1, 64)
        assert len(blk[-1]) == 60 and blk[-1][58:] == b"\x00\x00"  # 58 bytes padded


def test_block_id_wraps_skipping_zero_and_ids_continue():
    """REQ-CAM-3: block_id skips 0 on wrap; IPv4 identification keeps counting."""
    cam = GvspCamera(CFG, first_block_id=0xFFFE, first_identification=0xFFFC)
    ids, idents = [], []
    for m in MOSAICS:
        for raw in cam.block(m):
            e = dpkt.ethernet.Ethernet(raw)
            ids.append(struct.unpack(">H", e.data.data.data[2:4])[0])
            idents.append(e.data.id)
    per = cam.packets_per_block + 2
    assert ids == [0xFFFE] * per + [0xFFFF] * per + [1] * per
    assert idents == [(0xFFFC + i) & 0xFFFF for i in range(3 * per)]


def test_line_rate_schedule():
    """REQ-CAM-3: back-to-back packets at 1 Gb/s ((L + 24) * 8 ns, L >= 60); block k
    starts at k * 41666667 ns unless the previous block is still on the wire."""
    cam = GvspCamera(CFG)
    frames, ts = cam.stream(MOSAICS)
    per = cam.packets_per_block + 2
    ns = [round(t * 1e9) for t in ts]
    for b in range(3):
        assert ns[b * per] == b * FRAME_INTERVAL_NS
        for i in range(b * per, (b + 1) * per - 1):
            assert ns[i + 1] - ns[i] == (max(len(frames[i]), 60) + 24) * 8
    assert wire_time_ns(1514) == 1538 * 8 and wire_time_ns(20) == 84 * 8
    # A 1 ms interval is shorter than a block: the next block waits for the wire.
    long = [[b"\x00" * 1514] * 1000, [b"\x00" * 60]]
    t = line_rate_schedule(long, frame_interval_ns=1_000_000)
    assert t[1000] == 1000 * 1538 * 8 > 1_000_000


@pytest.mark.parametrize("payload_size", [1464, 1000, 997, 8964, 8192, 61])
def test_receiver_reassembles_camera_stream(payload_size):
    """REQ-CAM-3, REQ-RX-9, REQ-RX-13: any payload size (incl. jumbo, one packet per
    frame, odd sizes) reassembles to the exact mosaics with no counter but the totals."""
    frames, _ = GvspCamera(CFG, payload_size).stream(MOSAICS)
    out, c = receive(frames, CFG)
    assert [f.block_id for f in out] == [1, 2, 3]
    for f, m in zip(out, MOSAICS, strict=True):
        assert f.flags == 0 and np.array_equal(f.bayer, m)
    assert c.rx_packets == c.rx_accepted == len(frames)
    assert c.rx_frames == 3 and c.rx_frames_flagged == 0


def test_udp_checksum_off_and_other_port():
    """REQ-CAM-3, REQ-RX-3, REQ-RX-5: a camera without UDP checksums is accepted; the
    destination port follows rx_udp_port."""
    cfg = CFG.replace(rx_udp_port=3956)
    frames, _ = GvspCamera(cfg, udp_checksum=False).stream(MOSAICS[:1])
    assert all(dpkt.ethernet.Ethernet(f).data.data.sum == 0 for f in frames)
    assert all(dpkt.ethernet.Ethernet(f).data.data.dport == 3956 for f in frames)
    out, c = receive(frames, cfg)
    assert np.array_equal(out[0].bayer, MOSAICS[0]) and c.rx_accepted == len(frames)


def test_bad_arguments():
    """REQ-CAM-3: a payload size outside 1..65499 is a user error; a wrong mosaic shape
    a programming error."""
    with pytest.raises(SiftqualError):
        GvspCamera(CFG, payload_size=0)
    with pytest.raises(ValueError):
        GvspCamera(CFG).block(np.zeros((64, 127), np.uint8))
