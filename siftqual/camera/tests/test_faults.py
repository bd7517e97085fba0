"""Fault injection (REQ-CAM-4) against the receiver model (REQ-RX-1..15).

Each named fault, applied to the middle image of three, must produce exactly
its documented counters and frame flag, lose no opened block, zero-fill exactly
the lost bytes, and leave the next block clean.
"""

import dpkt
import numpy as np
import pytest

from siftqual.camera.camera import GvspCamera
from siftqual.camera.faults import (
    DUPLICATE,
    FAULTS,
    MISSING_DATA,
    NO_TRAILER,
    OVERSIZE,
    TRUNCATED,
    apply_faults,
)
from siftqual.ground.errors import SiftqualError
from siftqual.model import gvsp_rx
from siftqual.model.config import PipelineConfig
from siftqual.model.gvsp_rx import counters_dict, receive

CFG = PipelineConfig(width=160, height=96)
WH = 160 * 96
PAYLOAD = 1464
N = -(-WH // PAYLOAD)  # 11
MOSAICS = [np.random.default_rng(k).integers(1, 256, (96, 160), dtype=np.uint8) for k in range(3)]
TOTALS = ("rx_packets", "rx_accepted", "rx_frames", "rx_frames_flagged")


def test_flag_values_agree_with_receiver():
    """REQ-RX-14: the camera's copy of the flag bits equals the receiver model's."""
    assert (MISSING_DATA, TRUNCATED, NO_TRAILER, OVERSIZE, DUPLICATE) == (
        gvsp_rx.MISSING_DATA,
        gvsp_rx.TRUNCATED,
        gvsp_rx.NO_TRAILER,
        gvsp_rx.OVERSIZE,
        gvsp_rx.DUPLICATE,
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("name", list(FAULTS))
def test_fault_produces_its_counter_and_flag(name, seed):
    """REQ-CAM-4, REQ-RX-1..15: exact counters, flag, no opened block lost, fill 0 only
    at lost bytes, recovery at the next valid leader."""
    fault = FAULTS[name]
    frames, _ = GvspCamera(CFG, PAYLOAD).stream(MOSAICS, {1: [name]}, seed=seed)
    out, c = receive(frames, CFG)
    got = counters_dict(c)
    want = dict.fromkeys(got, 0) | fault.expect(N)
    assert {k: v for k, v in got.items() if k not in TOTALS} == {
        k: v for k, v in want.items() if k not in TOTALS
    }
    assert c.rx_packets == len(frames)
    rejected = sum(
        got[k]
        for k in (
            "rx_not_udp_ipv4",
            "rx_bad_length",
            "rx_wrong_port",
            "rx_bad_ip_checksum",
            "rx_bad_udp_checksum",
            "rx_not_gvsp",
        )
    )
    assert c.rx_accepted == len(frames) - rejected
    if fault.flags is None:  # the block never opened
        assert [f.block_id for f in out] == [1, 3]
        kept = [MOSAICS[0], MOSAICS[2]]
    else:
        assert [f.block_id for f in out] == [1, 2, 3]
        assert out[1].flags == fault.flags
        kept = MOSAICS
    assert c.rx_frames == len(out) and c.rx_frames_flagged == sum(f.flags != 0 for f in out)
    assert [f.frame_count for f in out] == list(range(len(out)))
    assert out[0].flags == 0 and out[-1].flags == 0  # before and after: clean
    assert np.array_equal(out[0].bayer, kept[0]) and np.array_equal(out[-1].bayer, kept[-1])
    for f, m in zip(out, kept, strict=True):
        assert f.bayer.shape == (96, 160)
        if f.flags & MISSING_DATA:
            lost = f.bayer.reshape(-1) != m.reshape(-1)
            # Mosaics have no zero byte, so every difference is a fill byte.
            assert not f.bayer.reshape(-1)[lost].any() and lost.any()
            _assert_lost_whole_slots(name, lost)
        else:
            assert np.array_equal(f.bayer, m)


def _assert_lost_whole_slots(name, lost):
    """Fill covers whole payload slots: one inner slot, or a tail for 'truncated'."""
    idx = np.flatnonzero(lost)
    start, end = int(idx[0]), int(idx[-1]) + 1
    assert len(idx) == end - start  # one contiguous run
    assert start % PAYLOAD == 0
    if name == "truncated":
        assert end == WH and 1 <= (WH - start + PAYLOAD - 1) // PAYLOAD <= 3
    else:
        assert end - start == PAYLOAD and end < WH  # never the last slot


def test_missing_trailer_on_last_image_closes_at_end_of_stream():
    """REQ-CAM-4, REQ-RX-12: a missing trailer on the last block is closed by the end
    of the stream with NO_TRAILER and the data intact."""
    frames, _ = GvspCamera(CFG, PAYLOAD).stream(MOSAICS, {2: ["missing_trailer"]})
    out, c = receive(frames, CFG)
    assert [f.flags for f in out] == [0, 0, NO_TRAILER]
    assert np.array_equal(out[2].bayer, MOSAICS[2]) and c.rx_missing_trailer == 1


def test_faults_are_pure_and_seeded():
    """REQ-CAM-4: a fault does not modify its input; the same seed gives the same bytes,
    and the picked packet varies with the seed."""
    cam = GvspCamera(CFG, PAYLOAD)
    pkts = cam.block(MOSAICS[0])
    before = list(pkts)
    picks = set()
    for seed in range(8):
        a = apply_faults(["packet_id_gap"], pkts, np.random.default_rng(seed))
        b = apply_faults(["packet_id_gap"], pkts, np.random.default_rng(seed))
        assert a == b and len(a) == len(pkts) - 1
        picks.add(next(i for i, (x, y) in enumerate(zip(a, pkts, strict=False)) if x != y))
    assert pkts == before and len(picks) > 1


def test_faults_compose():
    """REQ-CAM-4: faults find packets by their GVSP header, so several apply to one block."""
    frames, _ = GvspCamera(CFG, PAYLOAD).stream(
        MOSAICS, {1: ["packet_id_dup", "oversize", "missing_trailer"]}
    )
    out, c = receive(frames, CFG)
    assert out[1].flags == DUPLICATE | OVERSIZE | NO_TRAILER
    assert np.array_equal(out[1].bayer, MOSAICS[1])
    assert (c.rx_packet_id_dup, c.rx_oversize, c.rx_missing_trailer) == (1, 1, 1)


def test_header_faults_keep_other_fields_valid():
    """REQ-CAM-4: wrong_port, not_gvsp and bad_leader_* keep valid checksums and lengths
    (dpkt agrees), so exactly one check fails."""
    cam = GvspCamera(CFG, PAYLOAD)
    pkts = cam.block(MOSAICS[0])
    for name in ("wrong_port", "not_gvsp", "bad_leader_format", "bad_leader_size", "oversize"):
        for raw in apply_faults([name], pkts, np.random.default_rng(0)):
            ip = dpkt.ethernet.Ethernet(raw).data
            assert dpkt.in_cksum(bytes(ip)[:20]) == 0
            assert ip.len == len(raw) - 14 or len(raw) == 60


def test_fault_errors():
    """REQ-CAM-4: unknown names and blocks too small for a fault are user errors."""
    pkts = GvspCamera(CFG, PAYLOAD).block(MOSAICS[0])
    with pytest.raises(SiftqualError, match="unknown fault"):
        apply_faults(["nope"], pkts, np.random.default_rng(0))
    one = GvspCamera(CFG, payload_size=WH).block(MOSAICS[0])  # a single payload packet
    with pytest.raises(SiftqualError, match="at least 2 payload packets"):
        apply_faults(["packet_id_gap"], one, np.random.default_rng(0))
    with pytest.raises(SiftqualError, match="no packet"):
        apply_faults(["missing_trailer", "missing_trailer"], pkts, np.random.default_rng(0))


@pytest.mark.parametrize("name", ["bad_udp_checksum", "wrong_port", "not_gvsp", "oversize"])
def test_faults_on_a_stream_without_udp_checksums(name):
    """REQ-CAM-4, REQ-RX-5: on a camera that sends UDP checksum 0, bad_udp_checksum still
    produces rx_bad_udp_checksum (it gives the packet a checksum before corrupting it),
    and the other faults keep the checksum 0."""
    cam = GvspCamera(CFG, PAYLOAD, udp_checksum=False)
    frames, _ = cam.stream(MOSAICS, {1: [name]})
    out, c = receive(frames, CFG)
    got = {k: v for k, v in counters_dict(c).items() if v and k not in TOTALS}
    assert got == FAULTS[name].expect(N)
    assert out[1].flags == FAULTS[name].flags
    changed = [f for f in frames if dpkt.ethernet.Ethernet(f).data.data.sum != 0]
    assert len(changed) == (1 if name == "bad_udp_checksum" else 0)
