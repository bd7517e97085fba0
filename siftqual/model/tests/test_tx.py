"""Output transmitter model and its decoder (dut/SPEC.md section 11, REQ-TX-1..8)."""

import dataclasses
import struct

import dpkt
import numpy as np
import pytest

from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig
from siftqual.model.tx import (
    FRAME_END,
    KEYPOINTS,
    MATCHES,
    Transmitter,
    pack_matches,
    parse_output,
    unpack_matches,
)
from siftqual.model.types import TxFrame
from siftqual.net.packets import UdpFrame

CFG = PipelineConfig(width=128, height=64)


def make_frame(n_kp: int, n_match: int, fc: int = 0, seed: int = 0, **kw) -> TxFrame:
    rng = np.random.default_rng(seed)
    records = rng.integers(0, 256, (n_kp, 225), dtype=np.uint8)
    matches = (
        np.column_stack(
            [
                np.arange(n_match),
                rng.integers(0, 4096, n_match),
                rng.integers(0, 2048, n_match),
                rng.integers(0, 2048, n_match),
                rng.integers(0, 2048, n_match),
                rng.integers(0, 2048, n_match),
                rng.integers(0, 30001, n_match),
            ]
        )
        .astype(np.int64)
        .reshape(n_match, 7)
    )
    args = dict(
        frame_count=fc,
        block_id=100 + fc,
        flags=0,
        records=records,
        matches=matches,
        kp_in=n_kp + 5,
        kp_suppressed=3,
        kp_over_limit=2,
        prev_stored=n_kp,
    )
    args.update(kw)
    return TxFrame(**args)


def headers(frames):
    """(type, seq, count, first) per packet, read with struct (independent of the model)."""
    out = []
    for f in frames:
        p = f[42:]
        magic, ver, ptype, _fc, _bid, seq, count, first, _fl = struct.unpack(">HBBHHHHHH", p[:16])
        assert (magic, ver) == (0x5351, 1)
        out.append((ptype, seq, count, first))
    return out


@pytest.mark.parametrize(
    ("n_kp", "n_match", "want"),
    [
        (0, 0, []),
        (6, 0, [(KEYPOINTS, 6, 0)]),
        (7, 0, [(KEYPOINTS, 6, 0), (KEYPOINTS, 1, 6)]),
        (12, 0, [(KEYPOINTS, 6, 0), (KEYPOINTS, 6, 6)]),
        (13, 0, [(KEYPOINTS, 6, 0), (KEYPOINTS, 6, 6), (KEYPOINTS, 1, 12)]),
        (1, 91, [(KEYPOINTS, 1, 0), (MATCHES, 91, 0)]),
        (1, 92, [(KEYPOINTS, 1, 0), (MATCHES, 91, 0), (MATCHES, 1, 91)]),
        (0, 183, [(MATCHES, 91, 0), (MATCHES, 91, 91), (MATCHES, 1, 182)]),
    ],
)
def test_records_per_packet_boundaries(n_kp, n_match, want):
    """REQ-TX-1, REQ-TX-5, REQ-TX-6: 6 keypoints / 91 matches per packet at 1472, every
    packet full but the last of its type, none for an empty type, FRAME_END last, seq
    counting over all types."""
    frames = Transmitter(CFG).send(make_frame(n_kp, n_match))
    hdrs = headers(frames)
    assert [(t, c, f) for t, _s, c, f in hdrs] == [*want, (FRAME_END, 1, 0)]
    assert [s for _t, s, _c, _f in hdrs] == list(range(len(hdrs)))


def test_records_per_packet_follows_register():
    """REQ-TX-6: floor((tx_max_payload - 16) / size) with a non-default register."""
    cfg = CFG.replace(tx_max_payload=16 + 2 * 225 + 100)  # 2 keypoints, 550 // 16 = 34 matches
    frames = Transmitter(cfg).send(make_frame(5, 36))
    counts = [(t, c) for t, _s, c, _f in headers(frames)]
    assert counts == [(1, 2), (1, 2), (1, 1), (2, 34), (2, 2), (3, 1)]
    assert max(len(f) - 42 for f in frames) <= cfg.tx_max_payload
    parse_output(frames, cfg)
    with pytest.raises(SiftqualError, match="tx_max_payload"):
        Transmitter(CFG.replace(tx_max_payload=240))


def test_payload_layout_by_hand():
    """REQ-TX-5, REQ-TX-7, REQ-TX-8, REQ-REC-2: header, match record and FRAME_END bytes."""
    f = make_frame(
        1, 1, fc=7, flags=0x0011, kp_in=70000, kp_suppressed=1, kp_over_limit=2, prev_stored=9
    )
    f.matches[:] = [[0, 3, 100, 200, 101, 202, 0x12345]]
    kp, m, end = Transmitter(CFG).send(f)
    assert kp[42:58] == bytes.fromhex("5351 01 01 0007 006b 0000 0001 0000 0011".replace(" ", ""))
    assert kp[58:] == f.records[0].tobytes()
    assert m[42:58] == bytes.fromhex("5351 01 02 0007 006b 0001 0001 0000 0011".replace(" ", ""))
    assert m[58:] == bytes.fromhex("0000 0003 0064 00c8 0065 00ca 00012345".replace(" ", ""))
    assert end[42:58] == bytes.fromhex("5351 01 03 0007 006b 0002 0001 0000 0011".replace(" ", ""))
    # kp_in saturates at 65535 (REQ-TX-8); kp_stored 1, matches 1, prev_stored 9.
    assert end[58:] == bytes.fromhex("ffff 0001 0002 0001 0001 0009 00000000".replace(" ", ""))


def test_packets_parse_with_dpkt():
    """REQ-TX-2, REQ-TX-3, REQ-TX-4: Ethernet II / IPv4 / UDP fields as dpkt reads them,
    valid IPv4 checksum (dpkt recomputes the same), UDP checksum 0, lengths consistent."""
    frames = Transmitter(CFG).send(make_frame(8, 95))
    for k, raw in enumerate(frames):
        e = dpkt.ethernet.Ethernet(raw)
        assert e.dst == CFG.tx_dst_mac and e.src == CFG.tx_src_mac
        assert e.type == dpkt.ethernet.ETH_TYPE_IP
        ip = e.data
        assert (ip.v, ip.hl, ip.tos, ip.ttl, ip.p) == (4, 5, 0, 64, 17)
        assert ip.df == 1 and ip.mf == 0 and ip.offset == 0
        assert ip.id == k and ip.len == len(raw) - 14
        assert ip.src == CFG.tx_src_ip and ip.dst == CFG.tx_dst_ip
        sent = ip.sum
        ip.sum = 0
        ip.data.sum = 1  # keep dpkt from computing a UDP checksum
        bytes(ip)
        assert ip.sum == sent
        udp = dpkt.udp.UDP(raw[34 : 14 + e.data.len])
        assert (udp.sport, udp.dport) == (CFG.tx_src_port, CFG.tx_dst_port)
        assert udp.sum == 0 and udp.ulen == ip.len - 20
        assert len(raw) >= 60


def test_parse_output_round_trip():
    """REQ-TX-1..8: parse_output recovers records, matches and FRAME_END statistics."""
    tx = Transmitter(CFG)
    sent = [
        make_frame(0, 0, fc=0),
        make_frame(13, 0, fc=1, seed=1),
        make_frame(7, 92, fc=2, seed=2, flags=5),
    ]
    frames = [p for f in sent for p in tx.send(f)]
    got = parse_output(frames, CFG)
    assert len(got) == 3
    for g, s in zip(got, sent, strict=True):
        assert (g.frame_count, g.block_id, g.flags) == (s.frame_count, s.block_id, s.flags)
        assert np.array_equal(g.records, s.records) and g.records.shape == (s.kp_stored, 225)
        assert np.array_equal(g.matches, s.matches) and g.matches.dtype == np.int64
        assert (g.kp_in, g.kp_suppressed, g.kp_over_limit, g.prev_stored) == (
            s.kp_in,
            s.kp_suppressed,
            s.kp_over_limit,
            s.prev_stored,
        )
        assert g.kp_stored == s.kp_stored and g.n_matches == len(s.matches)
        t = g.to_tx_frame()
        assert t.kp_stored == s.kp_stored and np.array_equal(t.matches, s.matches)
    assert [g.packets for g in got] == [1, 4, 5]
    assert tx.packets_sent == 10 and tx.bytes_sent == sum(len(f) for f in frames)


def test_identification_continuity_across_frames():
    """REQ-TX-3: identification = packets sent since reset, mod 2**16, first 0, kept
    across frames."""
    tx = Transmitter(CFG)
    ids = []
    for fc in range(3):
        for raw in tx.send(make_frame(7, 92, fc=fc)):
            ids.append(UdpFrame.unpack(raw).ip.identification)
    assert ids == list(range(len(ids)))
    tx.identification = 0xFFFE
    wrap = [UdpFrame.unpack(r).ip.identification for r in tx.send(make_frame(7, 0, fc=3))]
    assert wrap == [0xFFFE, 0xFFFF, 0]


def test_match_packing_round_trip_and_range():
    """REQ-TX-7: u16 x 6 + u32 match records; out-of-range fields are refused."""
    m = np.array([[0, 65535, 2047, 1, 0, 2, 0xFFFFFFFF]], dtype=np.int64)
    assert np.array_equal(unpack_matches(pack_matches(m)), m)
    assert len(pack_matches(np.zeros((0, 7), np.int64))) == 0
    with pytest.raises(ValueError):
        pack_matches(np.array([[0, 65536, 0, 0, 0, 0, 0]]))


def _corrupt(frames, k, offset, value: bytes, fix_ip=True):
    raw = bytearray(frames[k])
    raw[offset : offset + len(value)] = value
    if fix_ip:
        u = UdpFrame.unpack(bytes(raw))
        raw = bytearray(dataclasses.replace(u, ip=u.ip.with_checksum()).pack(fix=False))
    return [*frames[:k], bytes(raw), *frames[k + 1 :]]


def _stream():
    tx = Transmitter(CFG)
    return tx.send(make_frame(7, 92, fc=0)) + tx.send(make_frame(1, 0, fc=1))


@pytest.mark.parametrize(
    ("label", "mutate", "match"),
    [
        ("magic", lambda f: _corrupt(f, 1, 42, b"SR"), "magic"),
        ("version", lambda f: _corrupt(f, 1, 44, b"\x02"), "version"),
        ("type", lambda f: _corrupt(f, 1, 45, b"\x07"), "type"),
        ("ip checksum", lambda f: _corrupt(f, 1, 24, b"\x00\x00", fix_ip=False), "checksum"),
        ("ttl", lambda f: _corrupt(f, 1, 22, b"\x20"), "TTL"),
        ("udp checksum", lambda f: _corrupt(f, 1, 40, b"\x12\x34"), "UDP checksum"),
        ("seq gap", lambda f: [*f[:2], *f[3:]], "identification"),
        ("seq field", lambda f: _corrupt(f, 2, 50, b"\x00\x05"), "seq"),
        ("first", lambda f: _corrupt(f, 1, 54, b"\x00\x07"), "KEYPOINTS"),
        ("frame_count", lambda f: _corrupt(f, 1, 46, b"\x00\x09"), "inside a frame"),
        ("next frame_count", lambda f: _corrupt(f, 6, 46, b"\x00\x05"), "frame_count"),
        ("order", lambda f: [f[0], f[2], f[1], *f[3:]], "identification"),
        ("no FRAME_END", lambda f: f[:-1], "no FRAME_END"),
        ("short", lambda f: [*f[:1], f[1][:-5], *f[2:]], "total length"),
        ("not udp", lambda f: [b"\x00" * 20, *f], "packet 0"),
    ],
)
def test_parse_output_rejects_malformed(label, mutate, match):
    """REQ-TX-1..8: parse_output refuses malformed output with a one-line SiftqualError."""
    frames = _stream()
    parse_output(frames, CFG)
    with pytest.raises(SiftqualError, match=match) as info:
        parse_output(mutate(frames), CFG)
    assert "\n" not in str(info.value)


def _rewrite(packets, edits):
    """Apply payload edits {index: {offset: u16}}, then renumber seq and identification."""
    out = []
    for k, raw in enumerate(packets):
        u = UdpFrame.unpack(raw)
        body = bytearray(u.payload)
        for off, val in edits.get(k, {}).items():
            body[off : off + 2] = struct.pack(">H", val)
        ip = dataclasses.replace(u.ip, identification=k)
        out.append(dataclasses.replace(u, ip=ip, payload=bytes(body)).pack(udp_checksum_on=False))
    return out


def test_parse_output_type_order_and_fill():
    """REQ-TX-1, REQ-TX-6: MATCHES before KEYPOINTS, or a short packet that is not the
    last of its type, are refused even with consistent seq, first and identification."""
    f = make_frame(7, 92)
    good = Transmitter(CFG).send(f)  # KP(6), KP(1), M(91), M(1), END
    swapped = _rewrite([good[0], good[2], good[1], *good[3:]], {1: {8: 1}, 2: {8: 2, 12: 6}})
    with pytest.raises(SiftqualError, match="after MATCHES"):
        parse_output(swapped, CFG)
    # Keypoints sent as 1 + 6 instead of 6 + 1 (counts, firsts, FRAME_END consistent).
    one = Transmitter(CFG).send(dataclasses.replace(f, records=f.records[:1]))[0]
    six = Transmitter(CFG).send(dataclasses.replace(f, records=f.records[1:]))[0]
    split = _rewrite([one, six, *good[2:]], {1: {8: 1, 12: 1}})
    with pytest.raises(SiftqualError, match="not filled"):
        parse_output(split, CFG)
    # Without cfg the fill rule compares with the first packet of the type.
    with pytest.raises(SiftqualError, match="not filled"):
        parse_output(split)
