"""GVSP receiver model (dut/SPEC.md section 2, REQ-RX-1..17).

Packets are built field by field here (our header builders, or raw struct
where the test is about a malformed field) so each test controls exactly
one deviation from a clean block.
"""

import dataclasses
import struct

import numpy as np
import pytest

from siftqual.model.config import PipelineConfig
from siftqual.model.gvsp_rx import (
    COUNTER_MAX,
    DUPLICATE,
    MISSING_DATA,
    NO_TRAILER,
    OVERSIZE,
    TRUNCATED,
    GvspReceiver,
    counters_dict,
    flag_names,
    receive,
)
from siftqual.net.packets import (
    GvspHeader,
    GvspImageLeader,
    GvspImageTrailer,
    UdpFrame,
    add_vlan_tag,
    build_arp_request,
    build_udp_frame,
    gvsp_leader,
    gvsp_payload,
    gvsp_trailer,
)

W, H = 128, 64
WH = W * H
CFG = PipelineConfig(width=W, height=H)
P = 1000
N = -(-WH // P)  # 9 payload packets, the last 192 bytes
IMG = np.random.default_rng(7).integers(0, 256, WH, dtype=np.uint8)
CAM_MAC, DUT_MAC = bytes.fromhex("020000000010"), bytes.fromhex("020000000001")
CAM_IP, DUT_IP = bytes([192, 0, 2, 10]), bytes([192, 0, 2, 1])


def udp(payload: bytes, port: int = 20202, csum: bool = True) -> bytes:
    return build_udp_frame(
        dst_mac=DUT_MAC,
        src_mac=CAM_MAC,
        src_ip=CAM_IP,
        dst_ip=DUT_IP,
        src_port=50000,
        dst_port=port,
        payload=payload,
        udp_checksum_on=csum,
    )


def leader(bid: int, **fields) -> bytes:
    ld = dataclasses.replace(GvspImageLeader(timestamp=0, size_x=W, size_y=H), **fields)
    return udp(gvsp_leader(bid, ld))


def payload(bid: int, pid: int, data: bytes | None = None) -> bytes:
    if data is None:
        data = IMG[(pid - 1) * P : pid * P].tobytes()
    return udp(gvsp_payload(bid, pid, data))


def trailer(bid: int, pid: int = N + 1) -> bytes:
    return udp(gvsp_trailer(bid, pid, GvspImageTrailer(size_y=H)))


def block(bid: int) -> list[bytes]:
    return [leader(bid)] + [payload(bid, i) for i in range(1, N + 1)] + [trailer(bid)]


def expect_counters(c, **deltas) -> None:
    """All counters other than rx_packets/rx_accepted/rx_frames* are 0 unless given."""
    got = counters_dict(c)
    for k in ("rx_packets", "rx_accepted", "rx_frames", "rx_frames_flagged"):
        deltas.setdefault(k, got[k])
    want = {k: deltas.get(k, 0) for k in got}
    assert got == want


def slot(i: int) -> slice:
    return slice((i - 1) * P, min(i * P, WH))


# --- clean streams ---------------------------------------------------------


def test_clean_blocks():
    """REQ-RX-13, REQ-RX-15: clean blocks give exact W*H frames, no flags, in order."""
    frames, c = receive(block(1) + block(2) + block(3), CFG)
    assert [f.block_id for f in frames] == [1, 2, 3]
    assert [f.frame_count for f in frames] == [0, 1, 2]
    for f in frames:
        assert f.flags == 0 and f.bayer.shape == (H, W) and f.bayer.dtype == np.uint8
        assert np.array_equal(f.bayer.reshape(-1), IMG)
    n = 3 * (N + 2)
    expect_counters(c, rx_packets=n, rx_accepted=n, rx_frames=3, rx_frames_flagged=0)


def _ip_checksum(hdr: bytes) -> int:
    s = sum(struct.unpack(f">{len(hdr) // 2}H", hdr))
    while s > 0xFFFF:
        s = (s & 0xFFFF) + (s >> 16)
    return ~s & 0xFFFF


def _raw_udp(payload: bytes, ident: int) -> bytes:
    """Ethernet/IPv4/UDP by hand with struct: UDP checksum 0, padded to 60."""
    eth = DUT_MAC + CAM_MAC + b"\x08\x00"
    ip = struct.pack(
        ">BBHHHBBH4s4s", 0x45, 0, 28 + len(payload), ident, 0x4000, 64, 17, 0, CAM_IP, DUT_IP
    )
    ip = ip[:10] + struct.pack(">H", _ip_checksum(ip)) + ip[12:]
    u = struct.pack(">HHHH", 50000, 20202, 8 + len(payload), 0)
    f = eth + ip + u + payload
    return f + bytes(max(0, 60 - len(f)))


def test_hand_built_capture_1000_byte_payload_udp_checksum_zero():
    """REQ-RX-5, REQ-RX-9, REQ-RX-13: a capture built with struct only (not our camera):
    160x96, 1000-byte payloads, UDP checksum 0, two blocks -> two exact frames."""
    cfg = PipelineConfig(width=160, height=96)
    wh = 160 * 96
    rng = np.random.default_rng(3)
    imgs = [rng.integers(0, 256, wh, dtype=np.uint8) for _ in range(2)]
    frames, ident = [], 0
    for k, img in enumerate(imgs):
        bid = 0x1234 + k
        lead = struct.pack(">HHBBH", 0, bid, 1, 0, 0) + struct.pack(
            ">HHIIIIIIIHH", 0, 1, 0, k * 41666667, 0x01080009, 160, 96, 0, 0, 0, 0
        )
        pkts = [lead]
        n = -(-wh // 1000)
        for i in range(1, n + 1):
            hdr = struct.pack(">HHBBH", 0, bid, 3, i >> 16, i & 0xFFFF)
            pkts.append(hdr + img[(i - 1) * 1000 : i * 1000].tobytes())
        pkts.append(struct.pack(">HHBBH", 0, bid, 2, 0, n + 1) + struct.pack(">HHI", 0, 1, 96))
        for p in pkts:
            frames.append(_raw_udp(p, ident))
            ident += 1
    assert len(frames[-1]) == 60  # the trailer is padded
    out, c = receive(frames, cfg)
    assert [f.block_id for f in out] == [0x1234, 0x1235]
    for f, img in zip(out, imgs, strict=True):
        assert f.flags == 0 and np.array_equal(f.bayer.reshape(-1), img)
    expect_counters(c, rx_packets=len(frames), rx_accepted=len(frames), rx_frames=2)


# --- REQ-RX-1..6: classification, one bad packet injected into a clean block ---------


def _mutate_ip(frame: bytes, **fields) -> bytes:
    u = UdpFrame.unpack(frame)
    ip = dataclasses.replace(u.ip, **fields).with_checksum()
    return dataclasses.replace(u, ip=ip).pack(fix=False)


def _bad_packets() -> list[tuple[str, str, bytes]]:
    good = payload(1, 3)
    u = UdpFrame.unpack(good)
    hl = 20
    cases: list[tuple[str, str, bytes]] = []

    def add(counter: str, label: str, frame: bytes) -> None:
        cases.append((counter, label, frame))

    # REQ-RX-1
    add("rx_not_udp_ipv4", "13 bytes", good[:13])
    add("rx_not_udp_ipv4", "33 bytes", good[:33])
    add("rx_not_udp_ipv4", "arp", build_arp_request(CAM_MAC, CAM_IP, DUT_IP))
    add("rx_not_udp_ipv4", "vlan", add_vlan_tag(good, 5))
    add("rx_not_udp_ipv4", "ipv6 ethertype", good[:12] + b"\x86\xdd" + good[14:])
    add("rx_not_udp_ipv4", "version 6", _mutate_ip(good, version=6))
    add("rx_not_udp_ipv4", "ihl 4", _mutate_ip(good, ihl=4))
    add("rx_not_udp_ipv4", "tcp", _mutate_ip(good, protocol=6))
    add("rx_not_udp_ipv4", "MF", _mutate_ip(good, flags_fragment=0x6000))
    add("rx_not_udp_ipv4", "frag offset", _mutate_ip(good, flags_fragment=0x4001))
    # REQ-RX-2
    add("rx_bad_length", "total < ihl*4+8", _mutate_ip(good, total_length=hl + 7))
    add("rx_bad_length", "total > present", _mutate_ip(good, total_length=len(good) - 14 + 1))
    add("rx_bad_length", "total > present (cut)", good[:-1])
    for ulen, label in ((7, "udp len < 8"), (u.udp.length + 1, "udp len > ip payload")):
        hdr = dataclasses.replace(u.udp, length=ulen)
        add("rx_bad_length", label, dataclasses.replace(u, udp=hdr).pack(fix=False))
    # REQ-RX-3
    add("rx_wrong_port", "port", udp(gvsp_payload(1, 3, IMG[2000:3000].tobytes()), port=20203))
    # REQ-RX-4
    bad = bytearray(good)
    bad[24] ^= 0x10
    add("rx_bad_ip_checksum", "ip checksum", bytes(bad))
    bad = bytearray(good)
    bad[22] ^= 0x01  # TTL changed, checksum not updated
    add("rx_bad_ip_checksum", "ttl without checksum", bytes(bad))
    # REQ-RX-5
    bad = bytearray(good)
    bad[-1] ^= 0x80
    add("rx_bad_udp_checksum", "data bit", bytes(bad))
    bad = bytearray(good)
    bad[40] ^= 0x01
    add("rx_bad_udp_checksum", "checksum field", bytes(bad))
    # REQ-RX-6
    data = IMG[2000:3000].tobytes()
    add("rx_not_gvsp", "udp payload < 8", udp(b"\x00" * 7))
    add("rx_not_gvsp", "status", udp(gvsp_payload(1, 3, data, status=0x8001)))
    add("rx_not_gvsp", "EI", udp(GvspHeader(0, 1, 3, 3, ei=True).pack() + data))
    for fmt in (0, 4, 5, 6, 0x7F):
        add("rx_not_gvsp", f"format {fmt}", udp(GvspHeader(0, 1, fmt, 3).pack() + data))
    ld = GvspImageLeader(timestamp=0, size_x=W, size_y=H).pack()
    add("rx_not_gvsp", "leader pid 1", udp(GvspHeader(0, 1, 1, 1).pack() + ld))
    add("rx_not_gvsp", "leader short", udp(GvspHeader(0, 1, 1, 0).pack() + ld[:35]))
    tr = GvspImageTrailer(size_y=H).pack()
    add("rx_not_gvsp", "trailer short", udp(GvspHeader(0, 1, 2, 10).pack() + tr[:7]))
    add("rx_not_gvsp", "payload pid 0", udp(GvspHeader(0, 1, 3, 0).pack() + data))
    add("rx_not_gvsp", "payload empty", udp(GvspHeader(0, 1, 3, 3).pack()))
    return cases


BAD = _bad_packets()


@pytest.mark.parametrize(("counter", "label", "frame"), BAD, ids=[c[1] for c in BAD])
def test_extra_malformed_packet_counts_once(counter, label, frame):
    """REQ-RX-1..6, REQ-RX-15: an extra malformed packet inside a block is dropped with
    exactly its counter; the frame is intact and unflagged."""
    pkts = block(1)
    pkts.insert(4, frame)
    out, c = receive(pkts, CFG)
    assert len(out) == 1 and out[0].flags == 0
    assert np.array_equal(out[0].bayer.reshape(-1), IMG)
    expect_counters(c, **{counter: 1}, rx_packets=N + 3, rx_accepted=N + 2, rx_frames=1)


@pytest.mark.parametrize(("counter", "label", "frame"), BAD, ids=[c[1] for c in BAD])
def test_malformed_payload_packet_lost_and_filled(counter, label, frame):
    """REQ-RX-1..6, REQ-RX-10, REQ-RX-11: packet 3 replaced by a malformed one is lost:
    one gap, MISSING_DATA, its slot filled with 0x00, all other bytes intact."""
    pkts = block(1)
    pkts[3] = frame
    out, c = receive(pkts, CFG)
    assert len(out) == 1 and out[0].flags == MISSING_DATA
    got = out[0].bayer.reshape(-1)
    want = IMG.copy()
    want[slot(3)] = 0
    assert np.array_equal(got, want)
    assert not got[slot(3)].any()
    expect_counters(
        c,
        **{counter: 1},
        rx_packet_id_gap=1,
        rx_packets=N + 2,
        rx_accepted=N + 1,
        rx_frames=1,
        rx_frames_flagged=1,
    )


def test_accepts_padding_options_short_udp_length_and_zero_checksum():
    """REQ-RX-2, REQ-RX-4, REQ-RX-5: Ethernet padding after total_length is ignored, IPv4
    options are covered by the checksum, a UDP length below the IP payload bounds the GVSP
    data, and a zero UDP checksum is not checked even over corrupted data."""
    pkts = block(1)
    # Padding: extra junk after the datagram.
    pkts[1] = pkts[1] + b"\xaa" * 30
    # Options: IHL 6 with one option word, checksum recomputed.
    u = UdpFrame.unpack(pkts[2])
    ip = dataclasses.replace(u.ip, ihl=6, options=b"\x01\x01\x01\x00")
    pkts[2] = dataclasses.replace(u, ip=ip).pack()
    # UDP length 8 shorter than the IP payload: the 8 junk bytes after the UDP
    # datagram are not GVSP data.
    u = UdpFrame.unpack(pkts[3])
    short = dataclasses.replace(u, payload=u.payload + b"\xee" * 8).pack()
    s = bytearray(short)
    s[38:40] = struct.pack(">H", u.udp.length)  # UDP length excludes the 8 junk bytes
    s[40:42] = b"\x00\x00"  # no UDP checksum
    pkts[3] = bytes(s)
    # Zero UDP checksum over a corrupted byte: accepted as is.
    s = bytearray(udp(gvsp_payload(1, 4, IMG[slot(4)].tobytes()), csum=False))
    s[-1] ^= 0xFF
    pkts[4] = bytes(s)
    out, c = receive(pkts, CFG)
    want = IMG.copy()
    want[3999] ^= 0xFF
    assert out[0].flags == 0
    assert np.array_equal(out[0].bayer.reshape(-1), want)
    expect_counters(c, rx_packets=N + 2, rx_accepted=N + 2, rx_frames=1)


def test_udp_length_shorter_than_slot_fills():
    """REQ-RX-2, REQ-RX-11: the GVSP data ends at the UDP length; a short middle packet
    leaves a zero-filled tail of its slot and flags MISSING_DATA (no counter)."""
    pkts = block(1)
    pkts[3] = payload(1, 3, IMG[2000:2500].tobytes())
    out, c = receive(pkts, CFG)
    want = IMG.copy()
    want[2500:3000] = 0
    assert out[0].flags == MISSING_DATA
    assert np.array_equal(out[0].bayer.reshape(-1), want)
    expect_counters(c, rx_frames=1, rx_frames_flagged=1)


# --- REQ-RX-7..12: block state machine -----------------------------------------------


def test_duplicate_leader():
    """REQ-RX-7.1: a leader repeating the open block id is a duplicate, even if invalid."""
    pkts = block(1)
    pkts.insert(3, leader(1))
    pkts.insert(5, leader(1, pixel_format=0x01080001))
    out, c = receive(pkts, CFG)
    assert len(out) == 1 and out[0].flags == DUPLICATE
    assert np.array_equal(out[0].bayer.reshape(-1), IMG)
    expect_counters(c, rx_packet_id_dup=2, rx_frames=1, rx_frames_flagged=1)


BAD_LEADERS = [
    {"payload_type": 0x4001},
    {"payload_type": 0x0002},
    {"pixel_format": 0x01080008},
    {"size_x": W + 16},
    {"size_x": W - 16},
    {"size_y": H + 16},
    {"offset_x": 1},
    {"offset_y": 2},
    {"padding_x": 1},
    {"padding_y": 1},
]


@pytest.mark.parametrize("fields", BAD_LEADERS, ids=[next(iter(f)) for f in BAD_LEADERS])
def test_bad_leader_opens_nothing_and_next_leader_recovers(fields):
    """REQ-RX-7.3, REQ-RX-8, REQ-RX-13: a leader failing the field check is counted in
    rx_bad_leader, its packets count rx_no_leader, and the next valid leader starts clean."""
    bad = block(2)
    bad[0] = leader(2, **fields)
    out, c = receive(block(1) + bad + block(3), CFG)
    assert [f.block_id for f in out] == [1, 3]
    assert [f.frame_count for f in out] == [0, 1]
    assert all(f.flags == 0 and np.array_equal(f.bayer.reshape(-1), IMG) for f in out)
    expect_counters(c, rx_bad_leader=1, rx_no_leader=N + 1, rx_frames=2)


def test_unchecked_leader_fields():
    """REQ-RX-7: the first u16 and the timestamp of the leader are not checked."""
    pkts = block(1)
    pkts[0] = leader(1, reserved=0xFFFF, timestamp=(1 << 64) - 1)
    out, c = receive(pkts, CFG)
    assert out[0].flags == 0
    expect_counters(c, rx_frames=1)


def test_new_leader_closes_open_block():
    """REQ-RX-7.2, REQ-RX-12: a leader of another block closes the open one as
    NO_TRAILER (its data intact), counted in rx_missing_trailer."""
    first = block(1)[:-1]
    rx = GvspReceiver(CFG)
    for p in first:
        assert rx.feed(p) == []
    done = rx.feed(leader(2))
    assert len(done) == 1 and done[0].flags == NO_TRAILER and done[0].block_id == 1
    assert np.array_equal(done[0].bayer.reshape(-1), IMG)
    for p in block(2)[1:]:
        rest = rx.feed(p)
    assert len(rest) == 1 and rest[0].flags == 0 and rest[0].frame_count == 1
    expect_counters(rx.counters, rx_missing_trailer=1, rx_frames=2, rx_frames_flagged=1)


def test_bad_leader_still_closes_open_block():
    """REQ-RX-7.2/7.3: an invalid leader of another block first closes the open block."""
    pkts = [*block(1)[:-1], leader(2, size_y=H + 16), *block(2)[1:]]
    out, c = receive(pkts, CFG)
    assert len(out) == 1 and out[0].flags == NO_TRAILER
    expect_counters(
        c,
        rx_missing_trailer=1,
        rx_bad_leader=1,
        rx_no_leader=N + 1,
        rx_frames=1,
        rx_frames_flagged=1,
    )


def test_packets_without_leader():
    """REQ-RX-8: payload/trailer with no open block or another block id are dropped."""
    pkts = [payload(1, 1), trailer(1), *block(2)]
    pkts.insert(5, payload(9, 4))
    pkts.insert(6, trailer(9))
    out, c = receive(pkts, CFG)
    assert len(out) == 1 and out[0].flags == 0 and out[0].block_id == 2
    expect_counters(c, rx_no_leader=4, rx_frames=1)


def test_end_of_stream_closes_block():
    """REQ-RX-12: the end of the input closes an open block as NO_TRAILER, and fills
    the missing tail with MISSING_DATA (not TRUNCATED: no trailer came)."""
    rx = GvspReceiver(CFG)
    for p in block(1)[:5]:  # leader + packets 1..4
        rx.feed(p)
    assert rx.block_open
    out = rx.finish()
    assert len(out) == 1 and out[0].flags == NO_TRAILER | MISSING_DATA
    got = out[0].bayer.reshape(-1)
    assert np.array_equal(got[: 4 * P], IMG[: 4 * P]) and not got[4 * P :].any()
    assert rx.finish() == []
    expect_counters(rx.counters, rx_missing_trailer=1, rx_frames=1, rx_frames_flagged=1)


def test_slot_size_learned_when_packet_1_lost():
    """REQ-RX-9, REQ-RX-10: with packet 1 lost, P is learned from packet 2 (same size):
    one gap, slot 1 zero, the rest intact."""
    pkts = block(1)
    del pkts[1]
    out, c = receive(pkts, CFG)
    want = IMG.copy()
    want[:P] = 0
    assert out[0].flags == MISSING_DATA
    assert np.array_equal(out[0].bayer.reshape(-1), want)
    expect_counters(c, rx_packet_id_gap=1, rx_frames=1, rx_frames_flagged=1)


def test_rx_max_payload_caps_slot():
    """REQ-RX-9, REQ-RX-11: P = min(n, rx_max_payload); longer packets are oversize
    (counted once each) and deliver only their first P bytes."""
    cfg = CFG.replace(rx_max_payload=600)
    out, c = receive(block(1), cfg)
    f = out[0].bayer.reshape(-1)
    # Packet i delivers IMG[(i-1)*1000 : (i-1)*1000+600] at offset (i-1)*600.
    want = np.zeros(WH, np.uint8)
    for i in range(1, N + 1):
        src = IMG[(i - 1) * P : i * P][:600]
        o = (i - 1) * 600
        want[o : o + len(src)] = src[: max(0, min(len(src), WH - o))]
    assert np.array_equal(f, want)
    # Packets 1..8 exceed P; packet 9 (192 bytes) does not; the frame ends short.
    assert out[0].flags == OVERSIZE | MISSING_DATA | TRUNCATED
    expect_counters(c, rx_oversize=8, rx_truncated=1, rx_frames=1, rx_frames_flagged=1)


def test_late_and_duplicate_payload():
    """REQ-RX-10: a packet id <= last_id (repeat or late) is dropped as DUPLICATE; a
    gap of two lost packets counts once; the late copy does not overwrite the fill."""
    pkts = block(1)
    p4, p5 = pkts[4], pkts[5]
    pkts.remove(p4)
    pkts.remove(p5)
    pkts.insert(6, p4)  # after packets 6 and 7: late
    pkts.insert(3, pkts[2])  # packet 2 twice
    out, c = receive(pkts, CFG)
    want = IMG.copy()
    want[3 * P : 5 * P] = 0
    assert out[0].flags == DUPLICATE | MISSING_DATA
    assert np.array_equal(out[0].bayer.reshape(-1), want)
    expect_counters(c, rx_packet_id_gap=1, rx_packet_id_dup=2, rx_frames=1, rx_frames_flagged=1)


def test_oversize_within_and_beyond_frame():
    """REQ-RX-11: data beyond a slot is discarded (OVERSIZE, counted once per packet);
    data beyond the frame too; a packet wholly beyond the frame writes nothing."""
    pkts = block(1)
    pkts[2] = payload(1, 2, IMG[P : 2 * P].tobytes() + b"\xff" * 50)
    pkts[N] = payload(1, N, IMG[(N - 1) * P :].tobytes() + b"\xff" * 900)  # to 9000 > WH
    pkts.insert(N + 1, payload(1, N + 3, b"\xff" * 10))  # gap, o > WH
    out, c = receive(pkts, CFG)
    assert out[0].flags == OVERSIZE | MISSING_DATA  # MISSING_DATA from the gap rule
    assert np.array_equal(out[0].bayer.reshape(-1), IMG)
    expect_counters(c, rx_oversize=3, rx_packet_id_gap=1, rx_frames=1, rx_frames_flagged=1)


def test_trailer_before_end_is_truncated():
    """REQ-RX-12: a trailer before W*H bytes: rx_truncated, TRUNCATED | MISSING_DATA, tail 0."""
    pkts = block(1)
    del pkts[N - 1 : N + 1]  # packets N-1, N
    out, c = receive(pkts, CFG)
    want = IMG.copy()
    want[(N - 2) * P :] = 0
    assert out[0].flags == TRUNCATED | MISSING_DATA
    assert flag_names(out[0].flags) == ["MISSING_DATA", "TRUNCATED"]
    assert np.array_equal(out[0].bayer.reshape(-1), want)
    expect_counters(c, rx_truncated=1, rx_frames=1, rx_frames_flagged=1)


def test_trailer_fields_not_checked():
    """REQ-RX-12: the trailer's size_y and packet_id are informative only."""
    pkts = block(1)
    pkts[-1] = udp(gvsp_trailer(1, 77, GvspImageTrailer(size_y=5, payload_type=9)))
    out, c = receive(pkts, CFG)
    assert out[0].flags == 0
    expect_counters(c, rx_frames=1)


def test_leader_only_block_all_fill():
    """REQ-RX-12, REQ-RX-13: leader then trailer: a whole zero frame, TRUNCATED."""
    out, c = receive([leader(5), trailer(5)], CFG)
    assert len(out) == 1 and not out[0].bayer.any()
    assert out[0].flags == TRUNCATED | MISSING_DATA
    expect_counters(c, rx_truncated=1, rx_frames=1, rx_frames_flagged=1)


def test_frame_count_wraps():
    """REQ-RX-13 (REQ-KPS-1): frame_count is frames delivered since reset, mod 2**16."""
    rx = GvspReceiver(CFG)
    rx._delivered = 0xFFFF  # white-box: 65535 frames already delivered
    counts = []
    for bid in (1, 2):
        for p in [leader(bid), trailer(bid)]:
            counts += [f.frame_count for f in rx.feed(p)]
    assert counts == [0xFFFF, 0]


def test_counters_saturate():
    """REQ-RX-15: counters saturate at 2**32 - 1."""
    rx = GvspReceiver(CFG)
    rx.counters.rx_packets = COUNTER_MAX
    rx.counters.rx_not_udp_ipv4 = COUNTER_MAX - 1
    for _ in range(3):
        rx.feed(b"\x00" * 10)
    assert rx.counters.rx_packets == COUNTER_MAX
    assert rx.counters.rx_not_udp_ipv4 == COUNTER_MAX


def test_mac_error_drops_the_frame_before_any_check():
    """REQ-RX-16: a frame the MAC flagged bad counts rx_packets and rx_mac_error and
    is dropped, even a good GVSP payload packet (its slot is then filled)."""
    pkts = block(1)
    rx = GvspReceiver(CFG)
    out: list = []
    for n, p in enumerate(pkts):
        out += rx.feed(p, mac_error=(n == 3))  # payload packet 3
    assert len(out) == 1 and out[0].flags == MISSING_DATA
    got = out[0].bayer.reshape(-1)
    assert not got[slot(3)].any() and np.array_equal(got[slot(4)], IMG[slot(4)])
    expect_counters(
        rx.counters,
        rx_packets=len(pkts),
        rx_accepted=len(pkts) - 1,
        rx_mac_error=1,
        rx_packet_id_gap=1,
        rx_frames=1,
        rx_frames_flagged=1,
    )
    # A flagged leader opens nothing: the block's packets find no leader.
    rx = GvspReceiver(CFG)
    rx.feed(block(2)[0], mac_error=True)
    for p in block(2)[1:]:
        assert rx.feed(p) == []
    c = rx.counters
    assert c.rx_mac_error == 1 and c.rx_no_leader == N + 1 and c.rx_frames == 0


def test_end_of_stream_is_one_event_in_order():
    """REQ-RX-17: the end of stream closes only the block open when it comes; a second
    end of stream, or one with no block open, does nothing."""
    rx = GvspReceiver(CFG)
    assert rx.finish() == []
    for p in block(1):
        rx.feed(p)
    assert rx.finish() == []  # the trailer closed it
    for p in block(2)[:3]:
        rx.feed(p)
    first = rx.finish()
    assert len(first) == 1 and first[0].block_id == 2 and rx.finish() == []
    expect_counters(rx.counters, rx_missing_trailer=1, rx_frames=2, rx_frames_flagged=1)
