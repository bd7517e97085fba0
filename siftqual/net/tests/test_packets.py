"""Header build/parse (REQ-RX-1..6 field layout, REQ-TX-2..4, REQ-CAM-3)."""

import struct

import dpkt
import pytest

from siftqual.net.checksum import ones_complement_sum
from siftqual.net.packets import (
    ETH_MIN_FRAME,
    GVSP_LEADER,
    GVSP_PAYLOAD,
    GVSP_TRAILER,
    PIXEL_FORMAT_BAYER_RG8,
    EthernetHeader,
    GvspHeader,
    GvspImageLeader,
    GvspImageTrailer,
    IPv4Header,
    UdpFrame,
    UdpHeader,
    add_vlan_tag,
    build_arp_request,
    build_udp_frame,
    gvsp_leader,
    gvsp_payload,
    gvsp_trailer,
)

MAC_A = bytes.fromhex("020000000010")
MAC_B = bytes.fromhex("020000000001")
IP_A = bytes([192, 0, 2, 10])
IP_B = bytes([192, 0, 2, 1])


def _frame(payload: bytes, **kw) -> bytes:
    return build_udp_frame(
        dst_mac=MAC_B,
        src_mac=MAC_A,
        src_ip=IP_A,
        dst_ip=IP_B,
        src_port=50000,
        dst_port=20202,
        payload=payload,
        **kw,
    )


def test_gvsp_header_bit_layout():
    """REQ-RX-6: status u16, block_id u16, EI bit 7 + format bits 6..0, packet_id u24."""
    raw = GvspHeader(0x1234, 0xBEEF, GVSP_PAYLOAD, 0xABCDEF).pack()
    assert raw == bytes.fromhex("1234beef03abcdef")
    assert GvspHeader(0, 1, GVSP_LEADER, 0, ei=True).pack()[4] == 0x81
    h = GvspHeader.unpack(bytes.fromhex("0000000782123456"))
    assert (h.status, h.block_id, h.packet_format, h.packet_id, h.ei) == (0, 7, 2, 0x123456, True)


def test_gvsp_leader_layout():
    """REQ-RX-7, REQ-CAM-3: image leader is 36 bytes after the 8-byte header, big-endian."""
    ld = GvspImageLeader(timestamp=0x0102030405060708, size_x=2048, size_y=1088)
    raw = gvsp_leader(5, ld)
    assert len(raw) == 8 + 36
    assert raw[:8] == bytes.fromhex("0000000501000000")
    fields = struct.unpack(">HHIIIIIIIHH", raw[8:])
    assert fields == (0, 1, 0x01020304, 0x05060708, PIXEL_FORMAT_BAYER_RG8, 2048, 1088, 0, 0, 0, 0)
    assert GvspImageLeader.unpack(raw, 8) == ld


def test_gvsp_trailer_and_payload_layout():
    """REQ-RX-6, REQ-CAM-3: trailer = reserved u16, payload_type u16, size_y u32."""
    raw = gvsp_trailer(9, 7, GvspImageTrailer(size_y=64))
    assert raw == bytes.fromhex("0000000902000007") + bytes.fromhex("0000000100000040")
    assert GvspImageTrailer.unpack(raw, 8).size_y == 64
    assert GvspHeader.unpack(raw).packet_format == GVSP_TRAILER
    assert gvsp_payload(9, 1, b"xy") == bytes.fromhex("0000000903000001") + b"xy"


def test_udp_frame_fields_and_checksums():
    """REQ-CAM-3, REQ-TX-3: IPv4 IHL 5, DF, TTL 64, valid header and UDP checksums."""
    f = _frame(b"hello world", identification=0x1234)
    ip = IPv4Header.unpack(f, 14)
    assert (ip.version, ip.ihl, ip.tos, ip.ttl, ip.protocol) == (4, 5, 0, 64, 17)
    assert ip.flags_fragment == 0x4000 and ip.identification == 0x1234
    assert ip.total_length == 20 + 8 + 11
    assert ones_complement_sum(f[14:34]) == 0xFFFF
    u = UdpFrame.unpack(f)
    assert u.payload == b"hello world" and u.udp.length == 19
    # dpkt recomputes both checksums when they are zeroed: they must agree.
    e = dpkt.ethernet.Ethernet(f)
    want_ip, want_udp = e.data.sum, e.data.data.sum
    e.data.sum = 0
    e.data.data.sum = 0
    bytes(e.data)
    assert (e.data.sum, e.data.data.sum) == (want_ip, want_udp)


def test_padding_to_60():
    """REQ-TX-2, REQ-CAM-3: a short frame is zero-padded to 60 bytes; padding is not in
    the IPv4 total length and the parser keeps it apart from the payload."""
    f = _frame(b"abc")
    assert len(f) == ETH_MIN_FRAME
    assert f[14 + 20 + 8 + 3 :] == bytes(ETH_MIN_FRAME - 45)
    u = UdpFrame.unpack(f)
    assert u.payload == b"abc" and u.pad == bytes(15) and u.ip.total_length == 31
    assert len(_frame(b"x" * 18)) == 60 and len(_frame(b"x" * 19)) == 61


def test_unpack_pack_round_trip_without_fix():
    """REQ-CAM-4: parse then re-serialise unchanged is byte-exact (faults edit one field)."""
    f = _frame(bytes(range(200)), identification=7)
    assert UdpFrame.unpack(f).pack(fix=False) == f
    assert UdpFrame.unpack(f).pack() == f


def test_header_dataclasses_round_trip():
    """REQ-RX-1..3: Ethernet, IPv4 (with options) and UDP headers pack/unpack."""
    eth = EthernetHeader(MAC_B, MAC_A, 0x0800)
    assert EthernetHeader.unpack(eth.pack()) == eth
    ip = IPv4Header(src=IP_A, dst=IP_B, total_length=40, ihl=6, options=b"\x01\x01\x01\x00")
    ip = ip.with_checksum()
    raw = ip.pack()
    assert len(raw) == 24 and ones_complement_sum(raw) == 0xFFFF
    assert IPv4Header.unpack(raw) == ip
    udp = UdpHeader(1, 2, 8, 0)
    assert UdpHeader.unpack(udp.pack()) == udp
    with pytest.raises(ValueError):
        IPv4Header.unpack(raw[:19])


def test_unpack_rejects_non_udp():
    """REQ-RX-1: UdpFrame.unpack refuses non-IPv4 frames."""
    with pytest.raises(ValueError):
        UdpFrame.unpack(build_arp_request(MAC_A, IP_A, IP_B))
    with pytest.raises(ValueError):
        UdpFrame.unpack(b"\x00" * 10)


def test_arp_and_vlan_builders_parse_with_dpkt():
    """REQ-RX-1: the ARP and 802.1Q frames used by faults are what dpkt says they are."""
    a = build_arp_request(MAC_A, IP_A, IP_B)
    assert len(a) == 60
    e = dpkt.ethernet.Ethernet(a)
    assert e.type == dpkt.ethernet.ETH_TYPE_ARP
    assert e.data.spa == IP_A and e.data.tpa == IP_B and e.data.op == dpkt.arp.ARP_OP_REQUEST
    f = _frame(b"payload")
    v = add_vlan_tag(f, 100)
    assert len(v) == len(f) + 4 and v[12:16] == bytes.fromhex("81000064")
    ev = dpkt.ethernet.Ethernet(v)
    assert ev.vlan_tags[0].id == 100 and isinstance(ev.data, dpkt.ip.IP)
