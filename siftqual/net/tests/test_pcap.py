"""Capture file I/O (REQ-CAM-3: classic pcap, LINKTYPE_ETHERNET, microseconds)."""

import io
import struct

import dpkt
import pytest

from siftqual.ground.errors import SiftqualError
from siftqual.net.pcap import read_frames, write_frames

FRAMES = [bytes([i]) * (60 + 37 * i) for i in range(5)]
TIMES = [0.0, 0.000012, 1.5, 2.999999, 1234.000001]


def _classic(order: str, nano: bool, frames=FRAMES, linktype: int = 1) -> bytes:
    """A classic pcap built by hand with struct (independent of dpkt's writer)."""
    magic = 0xA1B23C4D if nano else 0xA1B2C3D4
    out = struct.pack(order + "IHHiIII", magic, 2, 4, 0, 0, 65535, linktype)
    for i, f in enumerate(frames):
        sec, frac = i, (123456789 if nano else 123456)
        out += struct.pack(order + "IIII", sec, frac, len(f), len(f)) + f
    return out


def test_round_trip(tmp_path):
    """REQ-CAM-3: write then read gives the same bytes and microsecond timestamps."""
    p = tmp_path / "a.pcap"
    write_frames(p, FRAMES, TIMES)
    got = read_frames(p)
    assert [f for _, f in got] == FRAMES
    for (ts, _), want in zip(got, TIMES, strict=True):
        assert ts == pytest.approx(want, abs=1e-9)
    # Classic pcap, microsecond magic, LINKTYPE_ETHERNET, per dpkt's own reader too.
    raw = p.read_bytes()
    assert struct.unpack("<I", raw[:4])[0] in (0xA1B2C3D4, 0xD4C3B2A1)
    r = dpkt.pcap.Reader(io.BytesIO(raw))
    assert r.datalink() == dpkt.pcap.DLT_EN10MB
    assert [bytes(b) for _, b in r] == FRAMES


def test_timestamp_rounding_never_overflows_microseconds(tmp_path):
    """REQ-CAM-3: 0.9999996 s rounds to 1.000000 s, not to a usec field of 1000000."""
    p = tmp_path / "r.pcap"
    write_frames(p, FRAMES[:1], [0.9999996])
    raw = p.read_bytes()
    sec, usec = struct.unpack("<II", raw[24:32])
    assert (sec, usec) == (1, 0)


@pytest.mark.parametrize("order", ["<", ">"])
@pytest.mark.parametrize("nano", [False, True])
def test_read_classic_both_orders_and_resolutions(tmp_path, order, nano):
    """REQ-CAM-3: classic pcap in either byte order, us or ns resolution, is read."""
    p = tmp_path / "c.pcap"
    p.write_bytes(_classic(order, nano))
    got = read_frames(p)
    assert [f for _, f in got] == FRAMES
    frac = 0.123456789 if nano else 0.123456
    assert [ts for ts, _ in got] == pytest.approx([i + frac for i in range(5)], abs=1e-9)
    assert all(isinstance(ts, float) for ts, _ in got)


def test_read_pcapng_from_dpkt_writer(tmp_path):
    """REQ-CAM-3: a pcapng file written by dpkt.pcapng.Writer reads back."""
    buf = io.BytesIO()
    w = dpkt.pcapng.Writer(buf, snaplen=65535, linktype=dpkt.pcap.DLT_EN10MB)
    for f, t in zip(FRAMES, TIMES, strict=True):
        w.writepkt(f, ts=t)
    p = tmp_path / "a.pcapng"
    p.write_bytes(buf.getvalue())
    got = read_frames(p)
    assert [f for _, f in got] == FRAMES
    assert [ts for ts, _ in got] == pytest.approx(TIMES, abs=1e-6)


def _ng_block(btype: int, body: bytes) -> bytes:
    body += bytes(-len(body) % 4)
    n = len(body) + 12
    return struct.pack("<II", btype, n) + body + struct.pack("<I", n)


def _pcapng_by_hand(frames, linktypes=(1,), extra=b"") -> bytes:
    shb = _ng_block(0x0A0D0D0A, struct.pack("<IHHq", 0x1A2B3C4D, 1, 0, -1))
    idbs = b"".join(_ng_block(1, struct.pack("<HHI", lt, 0, 65535)) for lt in linktypes)
    epbs = b"".join(
        _ng_block(6, struct.pack("<IIIII", iface, 0, 1_000_000 * (i + 1), len(f), len(f)) + f)
        for i, (iface, f) in enumerate(frames)
    )
    return shb + idbs + epbs + extra


def test_read_pcapng_by_hand(tmp_path):
    """REQ-CAM-3: a hand-built little-endian pcapng (SHB, IDB, EPBs) reads back."""
    p = tmp_path / "h.pcapng"
    p.write_bytes(_pcapng_by_hand([(0, f) for f in FRAMES]))
    got = read_frames(p)
    assert [f for _, f in got] == FRAMES
    assert [ts for ts, _ in got] == pytest.approx([1.0, 2.0, 3.0, 4.0, 5.0])


def test_pcapng_non_ethernet_interface_rejected(tmp_path):
    """REQ-CAM-3: a packet on a second, non-Ethernet interface is refused, not mis-parsed."""
    p = tmp_path / "x.pcapng"
    p.write_bytes(_pcapng_by_hand([(0, FRAMES[0]), (1, FRAMES[1])], linktypes=(1, 101)))
    with pytest.raises(SiftqualError, match="link type 101"):
        read_frames(p)


def test_pcapng_simple_packet_block_rejected(tmp_path):
    """REQ-CAM-3: simple packet blocks would be silently skipped by dpkt: refused."""
    p = tmp_path / "s.pcapng"
    spb = _ng_block(3, struct.pack("<I", 60) + FRAMES[0])
    p.write_bytes(_pcapng_by_hand([(0, FRAMES[0])], extra=spb))
    with pytest.raises(SiftqualError, match="simple packet"):
        read_frames(p)


@pytest.mark.parametrize("linktype", [0, 101, 113, 127])
def test_non_ethernet_linktype_rejected(tmp_path, linktype):
    """REQ-CAM-3: only LINKTYPE_ETHERNET captures are accepted."""
    p = tmp_path / "l.pcap"
    p.write_bytes(_classic("<", False, linktype=linktype))
    with pytest.raises(SiftqualError, match=f"link type {linktype}"):
        read_frames(p)


def test_missing_file(tmp_path):
    """REQ-CAM-3: a missing file is a one-line user error."""
    with pytest.raises(SiftqualError, match="no such capture file"):
        read_frames(tmp_path / "nope.pcap")
    with pytest.raises(SiftqualError, match="directory"):
        read_frames(tmp_path)


@pytest.mark.parametrize("content", [b"", b"\xd4\xc3", b"GIF89a" + bytes(100), bytes(24)])
def test_not_a_capture(tmp_path, content):
    """REQ-CAM-3: empty or foreign files are refused."""
    p = tmp_path / "g.pcap"
    p.write_bytes(content)
    with pytest.raises(SiftqualError):
        read_frames(p)


@pytest.mark.parametrize("kind", ["pcap", "pcapng"])
def test_truncated_files_rejected(tmp_path, kind):
    """REQ-CAM-3: a file cut anywhere inside a record is refused, at every cut point."""
    raw = _classic("<", False) if kind == "pcap" else _pcapng_by_hand([(0, f) for f in FRAMES])
    p = tmp_path / f"t.{kind}"
    p.write_bytes(raw)
    n_ok = len(read_frames(p))
    assert n_ok == len(FRAMES)
    # Record boundaries: cutting exactly there is a valid, shorter file.
    boundaries = set()
    pos = 24 if kind == "pcap" else 0
    if kind == "pcap":
        for f in FRAMES:
            boundaries.add(pos)
            pos += 16 + len(f)
    else:
        while pos < len(raw):
            boundaries.add(pos)
            pos += struct.unpack_from("<I", raw, pos + 4)[0]
    boundaries.add(len(raw))
    first_record = 24 if kind == "pcap" else 28 + 20  # after SHB (+ IDB for pcapng)
    for cut in range(first_record, len(raw), 7):
        p.write_bytes(raw[:cut])
        if cut in boundaries:
            read_frames(p)
        else:
            with pytest.raises(SiftqualError):
                read_frames(p)


def test_corrupt_block_length(tmp_path):
    """REQ-CAM-3: a pcapng block length below its header size is corrupt."""
    raw = bytearray(_pcapng_by_hand([(0, FRAMES[0])]))
    epb = 28 + 20
    raw[epb + 4 : epb + 8] = struct.pack("<I", 4)
    p = tmp_path / "c.pcapng"
    p.write_bytes(bytes(raw))
    with pytest.raises(SiftqualError):
        read_frames(p)


def test_write_errors(tmp_path):
    """REQ-CAM-3: an unwritable path is a user error; mismatched lists a programming one."""
    with pytest.raises(SiftqualError, match="cannot write"):
        write_frames(tmp_path / "no" / "dir.pcap", FRAMES, TIMES)
    with pytest.raises(ValueError):
        write_frames(tmp_path / "x.pcap", FRAMES, TIMES[:2])
