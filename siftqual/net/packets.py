"""Ethernet II, IPv4, UDP and GVSP headers: build and parse.

Our own ``struct`` code instead of a packet library, because a receiver
model and a fault injector must see and produce malformed packets exactly as
they are (dut/SPEC.md section 2).  Parsers here only unpack fields; they do
not judge them: validity is the receiver's business (REQ-RX-1..6).

All multi-byte fields are big-endian.  GVSP layouts follow GigE Vision 2.x
with standard (16-bit block, 24-bit packet) IDs.
"""

from __future__ import annotations

import dataclasses
import struct
from dataclasses import dataclass

from .checksum import internet_checksum, udp_checksum

ETH_HEADER_LEN = 14
#: Shortest Ethernet frame without FCS; shorter frames are zero-padded.
ETH_MIN_FRAME = 60
ETHERTYPE_IPV4 = 0x0800
ETHERTYPE_ARP = 0x0806
ETHERTYPE_VLAN = 0x8100

IPV4_MIN_HEADER_LEN = 20
IPPROTO_UDP = 17
IP_FLAG_DF = 0x4000
IP_FLAG_MF = 0x2000
IP_FRAGMENT_OFFSET_MASK = 0x1FFF

UDP_HEADER_LEN = 8

GVSP_HEADER_LEN = 8
GVSP_LEADER = 1
GVSP_TRAILER = 2
GVSP_PAYLOAD = 3
#: Bytes of an image leader after the GVSP header.
GVSP_IMAGE_LEADER_LEN = 36
#: Bytes of an image trailer after the GVSP header.
GVSP_IMAGE_TRAILER_LEN = 8
GVSP_PAYLOAD_TYPE_IMAGE = 0x0001
#: GenICam PFNC BayerRG8.
PIXEL_FORMAT_BAYER_RG8 = 0x01080009
#: GenICam PFNC Mono8 (used by faults as a wrong format).
PIXEL_FORMAT_MONO8 = 0x01080001

_ETH = struct.Struct(">6s6sH")
_IPV4 = struct.Struct(">BBHHHBBH4s4s")
_UDP = struct.Struct(">HHHH")
_GVSP = struct.Struct(">HHBBH")  # packet_id is 24 bits: high byte, then low 16
_LEADER = struct.Struct(">HHIIIIIIIHH")
_TRAILER = struct.Struct(">HHI")


def _need(buf: bytes, offset: int, size: int, what: str) -> None:
    if offset < 0 or len(buf) < offset + size:
        raise ValueError(f"{what}: needs {size} bytes at offset {offset}, have {len(buf)}")


@dataclass(frozen=True)
class EthernetHeader:
    """Ethernet II header (no preamble, no FCS)."""

    dst: bytes
    src: bytes
    ethertype: int

    def pack(self) -> bytes:
        return _ETH.pack(self.dst, self.src, self.ethertype)

    @classmethod
    def unpack(cls, buf: bytes, offset: int = 0) -> EthernetHeader:
        _need(buf, offset, ETH_HEADER_LEN, "Ethernet header")
        dst, src, ethertype = _ETH.unpack_from(buf, offset)
        return cls(dst, src, ethertype)


@dataclass(frozen=True)
class IPv4Header:
    """IPv4 header; ``options`` are the bytes after the fixed 20."""

    src: bytes
    dst: bytes
    total_length: int = 0
    identification: int = 0
    flags_fragment: int = IP_FLAG_DF
    ttl: int = 64
    protocol: int = IPPROTO_UDP
    tos: int = 0
    version: int = 4
    ihl: int = 5
    checksum: int = 0
    options: bytes = b""

    @property
    def header_len(self) -> int:
        return 4 * self.ihl

    def pack(self) -> bytes:
        """The header bytes with the fields as they are (checksum included)."""
        return (
            _IPV4.pack(
                (self.version << 4) | self.ihl,
                self.tos,
                self.total_length,
                self.identification,
                self.flags_fragment,
                self.ttl,
                self.protocol,
                self.checksum,
                self.src,
                self.dst,
            )
            + self.options
        )

    def with_checksum(self) -> IPv4Header:
        """A copy whose checksum field is valid for its other fields."""
        zero = dataclasses.replace(self, checksum=0).pack()
        return dataclasses.replace(self, checksum=internet_checksum(zero))

    @classmethod
    def unpack(cls, buf: bytes, offset: int = 0) -> IPv4Header:
        """Fields of the header at ``offset``; options per the IHL if present."""
        _need(buf, offset, IPV4_MIN_HEADER_LEN, "IPv4 header")
        vihl, tos, tlen, ident, ff, ttl, proto, csum, src, dst = _IPV4.unpack_from(buf, offset)
        ihl = vihl & 0x0F
        opt_end = offset + max(4 * ihl, IPV4_MIN_HEADER_LEN)
        options = bytes(buf[offset + IPV4_MIN_HEADER_LEN : opt_end])
        return cls(
            src=src,
            dst=dst,
            total_length=tlen,
            identification=ident,
            flags_fragment=ff,
            ttl=ttl,
            protocol=proto,
            tos=tos,
            version=vihl >> 4,
            ihl=ihl,
            checksum=csum,
            options=options,
        )


@dataclass(frozen=True)
class UdpHeader:
    """UDP header."""

    src_port: int
    dst_port: int
    length: int = 0
    checksum: int = 0

    def pack(self) -> bytes:
        return _UDP.pack(self.src_port, self.dst_port, self.length, self.checksum)

    @classmethod
    def unpack(cls, buf: bytes, offset: int = 0) -> UdpHeader:
        _need(buf, offset, UDP_HEADER_LEN, "UDP header")
        return cls(*_UDP.unpack_from(buf, offset))


@dataclass(frozen=True)
class UdpFrame:
    """An Ethernet frame carrying IPv4/UDP, split into its parts.

    ``pad`` is whatever follows the IPv4 datagram (Ethernet padding).  The
    UDP payload is the ``udp.length - 8`` bytes after the UDP header (all
    bytes to the end of the IPv4 datagram when the length field overstates).
    """

    eth: EthernetHeader
    ip: IPv4Header
    udp: UdpHeader
    payload: bytes
    pad: bytes = b""

    def pack(self, *, fix: bool = True, udp_checksum_on: bool = True, pad: bool = True) -> bytes:
        """Serialise.

        With ``fix`` the IPv4 total length, UDP length and both checksums are
        recomputed from the parts (the UDP checksum is left 0 when
        ``udp_checksum_on`` is false); without it every field is written as
        it is, which is how faults make malformed packets.  ``pad`` zero-pads
        to 60 bytes.
        """
        ip, udp = self.ip, self.udp
        if fix:
            udp_len = UDP_HEADER_LEN + len(self.payload)
            udp = dataclasses.replace(udp, length=udp_len, checksum=0)
            if udp_checksum_on:
                seg = udp.pack() + self.payload
                udp = dataclasses.replace(udp, checksum=udp_checksum(ip.src, ip.dst, seg))
            ip = dataclasses.replace(ip, total_length=ip.header_len + udp_len).with_checksum()
        frame = self.eth.pack() + ip.pack() + udp.pack() + self.payload + self.pad
        if pad and len(frame) < ETH_MIN_FRAME:
            frame += bytes(ETH_MIN_FRAME - len(frame))
        return frame

    @classmethod
    def unpack(cls, frame: bytes) -> UdpFrame:
        """Split a frame; raises ValueError unless it is IPv4/UDP with whole headers.

        Length fields are used only to find the boundaries (clamped to the
        bytes present); they are not validated.
        """
        eth = EthernetHeader.unpack(frame)
        if eth.ethertype != ETHERTYPE_IPV4:
            raise ValueError(f"EtherType 0x{eth.ethertype:04x} is not IPv4")
        ip = IPv4Header.unpack(frame, ETH_HEADER_LEN)
        if ip.version != 4 or ip.ihl < 5 or ip.protocol != IPPROTO_UDP:
            raise ValueError("not an IPv4/UDP packet")
        u_off = ETH_HEADER_LEN + ip.header_len
        udp = UdpHeader.unpack(frame, u_off)
        ip_end = min(len(frame), ETH_HEADER_LEN + max(ip.total_length, ip.header_len))
        p_end = min(ip_end, u_off + max(udp.length, UDP_HEADER_LEN))
        p_off = u_off + UDP_HEADER_LEN
        return cls(eth, ip, udp, bytes(frame[p_off:p_end]), bytes(frame[ip_end:]))


def build_udp_frame(
    *,
    dst_mac: bytes,
    src_mac: bytes,
    src_ip: bytes,
    dst_ip: bytes,
    src_port: int,
    dst_port: int,
    payload: bytes,
    identification: int = 0,
    ttl: int = 64,
    flags_fragment: int = IP_FLAG_DF,
    udp_checksum_on: bool = True,
) -> bytes:
    """A well-formed Ethernet II / IPv4 (IHL 5) / UDP frame, padded to 60 bytes."""
    return UdpFrame(
        EthernetHeader(dst_mac, src_mac, ETHERTYPE_IPV4),
        IPv4Header(
            src=src_ip,
            dst=dst_ip,
            identification=identification & 0xFFFF,
            flags_fragment=flags_fragment,
            ttl=ttl,
        ),
        UdpHeader(src_port, dst_port),
        payload,
    ).pack(udp_checksum_on=udp_checksum_on)


def build_arp_request(src_mac: bytes, src_ip: bytes, target_ip: bytes) -> bytes:
    """A broadcast ARP who-has (RFC 826), padded to 60 bytes."""
    eth = EthernetHeader(b"\xff" * 6, src_mac, ETHERTYPE_ARP).pack()
    arp = struct.pack(
        ">HHBBH6s4s6s4s", 1, ETHERTYPE_IPV4, 6, 4, 1, src_mac, src_ip, bytes(6), target_ip
    )
    frame = eth + arp
    return frame + bytes(max(0, ETH_MIN_FRAME - len(frame)))


def add_vlan_tag(frame: bytes, vid: int, pcp: int = 0) -> bytes:
    """The frame with an 802.1Q tag inserted after the MAC addresses."""
    tag = struct.pack(">HH", ETHERTYPE_VLAN, (pcp << 13) | (vid & 0x0FFF))
    return frame[:12] + tag + frame[12:]


# --- GVSP -------------------------------------------------------------------


@dataclass(frozen=True)
class GvspHeader:
    """GVSP header with standard IDs: ``EI`` is bit 7 of byte 4."""

    status: int
    block_id: int
    packet_format: int
    packet_id: int
    ei: bool = False

    def pack(self) -> bytes:
        fmt = (0x80 if self.ei else 0) | (self.packet_format & 0x7F)
        pid = self.packet_id & 0xFFFFFF
        return _GVSP.pack(self.status, self.block_id, fmt, pid >> 16, pid & 0xFFFF)

    @classmethod
    def unpack(cls, buf: bytes, offset: int = 0) -> GvspHeader:
        _need(buf, offset, GVSP_HEADER_LEN, "GVSP header")
        status, block_id, fmt, pid_hi, pid_lo = _GVSP.unpack_from(buf, offset)
        return cls(status, block_id, fmt & 0x7F, (pid_hi << 16) | pid_lo, bool(fmt & 0x80))


@dataclass(frozen=True)
class GvspImageLeader:
    """Image leader fields after the GVSP header (36 bytes)."""

    timestamp: int
    size_x: int
    size_y: int
    pixel_format: int = PIXEL_FORMAT_BAYER_RG8
    offset_x: int = 0
    offset_y: int = 0
    padding_x: int = 0
    padding_y: int = 0
    payload_type: int = GVSP_PAYLOAD_TYPE_IMAGE
    #: field info and generic flags (GEV 2.x); reserved, 0, for progressive images
    reserved: int = 0

    def pack(self) -> bytes:
        return _LEADER.pack(
            self.reserved,
            self.payload_type,
            (self.timestamp >> 32) & 0xFFFFFFFF,
            self.timestamp & 0xFFFFFFFF,
            self.pixel_format,
            self.size_x,
            self.size_y,
            self.offset_x,
            self.offset_y,
            self.padding_x,
            self.padding_y,
        )

    @classmethod
    def unpack(cls, buf: bytes, offset: int = 0) -> GvspImageLeader:
        _need(buf, offset, GVSP_IMAGE_LEADER_LEN, "GVSP image leader")
        res, ptype, ts_hi, ts_lo, pix, sx, sy, ox, oy, px, py = _LEADER.unpack_from(buf, offset)
        return cls(
            timestamp=(ts_hi << 32) | ts_lo,
            size_x=sx,
            size_y=sy,
            pixel_format=pix,
            offset_x=ox,
            offset_y=oy,
            padding_x=px,
            padding_y=py,
            payload_type=ptype,
            reserved=res,
        )


@dataclass(frozen=True)
class GvspImageTrailer:
    """Image trailer fields after the GVSP header (8 bytes)."""

    size_y: int
    payload_type: int = GVSP_PAYLOAD_TYPE_IMAGE
    reserved: int = 0

    def pack(self) -> bytes:
        return _TRAILER.pack(self.reserved, self.payload_type, self.size_y)

    @classmethod
    def unpack(cls, buf: bytes, offset: int = 0) -> GvspImageTrailer:
        _need(buf, offset, GVSP_IMAGE_TRAILER_LEN, "GVSP image trailer")
        res, ptype, size_y = _TRAILER.unpack_from(buf, offset)
        return cls(size_y, ptype, res)


def gvsp_leader(block_id: int, leader: GvspImageLeader, status: int = 0) -> bytes:
    """UDP payload of a leader (packet_id 0)."""
    return GvspHeader(status, block_id, GVSP_LEADER, 0).pack() + leader.pack()


def gvsp_payload(block_id: int, packet_id: int, data: bytes, status: int = 0) -> bytes:
    """UDP payload of a payload packet."""
    return GvspHeader(status, block_id, GVSP_PAYLOAD, packet_id).pack() + bytes(data)


def gvsp_trailer(
    block_id: int, packet_id: int, trailer: GvspImageTrailer, status: int = 0
) -> bytes:
    """UDP payload of a trailer."""
    return GvspHeader(status, block_id, GVSP_TRAILER, packet_id).pack() + trailer.pack()
