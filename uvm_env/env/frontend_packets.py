"""Hand-made Ethernet frames for the front end's error classes (dut/SPEC.md section 2).

The camera (siftqual/camera) makes well-formed blocks and its fault injectors one
error each; these are the frames and edits those do not make: IPv4 options, foreign
traffic (VLAN-tagged, IPv6, ARP, GVCP, TCP, fragments), runts, every REQ-RX-2 length
and REQ-RX-6 header variant, Ethernet padding, oversize data.  Built with the
project's header classes (siftqual/net), so a field is wrong only where a case says.
"""

from __future__ import annotations

import dataclasses
import struct

import numpy as np

from siftqual.camera.camera import CAMERA_IP, CAMERA_MAC, CAMERA_PORT, DUT_IP, DUT_MAC
from siftqual.model.config import PipelineConfig
from siftqual.net.edit import fix_ip_checksum as fix_ip_checksum  # the case tables edit frames
from siftqual.net.edit import poke as poke
from siftqual.net.edit import u16 as u16
from siftqual.net.packets import (
    ETHERTYPE_IPV4,
    GVSP_PAYLOAD,
    IP_FLAG_MF,
    EthernetHeader,
    GvspHeader,
    IPv4Header,
    UdpFrame,
    UdpHeader,
    add_vlan_tag,
    build_arp_request,
)

#: GVCP, the control channel a camera link carries too (GigE Vision port 3956).
GVCP_PORT = 3956
ETHERTYPE_IPV6 = 0x86DD


def udp(
    cfg: PipelineConfig,
    payload: bytes,
    *,
    options: bytes = b"",
    checksum: bool = True,
    dst_port: int | None = None,
    src_port: int = CAMERA_PORT,
    pad: bytes = b"",
    flags_fragment: int = 0x4000,
    protocol: int = 17,
) -> bytes:
    """An Ethernet / IPv4 / UDP frame to the receiver, lengths and checksums valid;
    ``options`` (a multiple of 4 bytes) makes IHL > 5, ``pad`` follows the datagram."""
    assert len(options) % 4 == 0
    return UdpFrame(
        EthernetHeader(DUT_MAC, CAMERA_MAC, ETHERTYPE_IPV4),
        IPv4Header(
            src=CAMERA_IP,
            dst=DUT_IP,
            flags_fragment=flags_fragment,
            protocol=protocol,
            ihl=5 + len(options) // 4,
            options=options,
        ),
        UdpHeader(src_port, cfg.rx_udp_port if dst_port is None else dst_port),
        payload,
        pad,
    ).pack(udp_checksum_on=checksum)


def with_options(frame: bytes, words: int, rng: np.random.Generator) -> bytes:
    """The same UDP datagram behind an IPv4 header with ``words`` option words
    (NOPs and an end-of-list, then random bytes: the receiver reads none of them)."""
    u = UdpFrame.unpack(frame)
    opts = (
        bytes([1] * (words * 4 - 1) + [0])
        if rng.integers(0, 2)
        else bytes(rng.integers(0, 256, words * 4, dtype=np.uint8))
    )
    ip = dataclasses.replace(u.ip, ihl=5 + words, options=opts)
    return dataclasses.replace(u, ip=ip, pad=b"").pack(udp_checksum_on=u.udp.checksum != 0)


def vlan_tagged(frame: bytes, rng: np.random.Generator) -> bytes:
    """An 802.1Q-tagged copy (EtherType 0x8100: REQ-RX-1)."""
    return add_vlan_tag(frame, int(rng.integers(1, 4095)), int(rng.integers(0, 8)))


def ipv6(frame: bytes) -> bytes:
    """The frame as IPv6 would carry it: EtherType 0x86DD and a version-6 first byte."""
    return frame[:12] + u16(ETHERTYPE_IPV6) + b"\x60" + frame[15:]


def arp() -> bytes:
    """An ARP request from the camera."""
    return build_arp_request(CAMERA_MAC, CAMERA_IP, DUT_IP)


def gvcp(cfg: PipelineConfig) -> bytes:
    """A GVCP acknowledge from the camera's control port to the host's (REQ-RX-3)."""
    ack = struct.pack(">HHHH", 0, 0x0081, 4, 1) + b"\x00\x00\x00\x00"
    return udp(cfg, ack, src_port=GVCP_PORT, dst_port=GVCP_PORT + 1)


def tcp(frame: bytes) -> bytes:
    """The frame with IPv4 protocol 6 (REQ-RX-1: not UDP)."""
    return poke(frame, 23, b"\x06")


def fragment(frame: bytes, offset: bool = False) -> bytes:
    """The frame as an IPv4 fragment: MF set, or a non-zero fragment offset (REQ-RX-1)."""
    ff = int.from_bytes(frame[20:22], "big")
    ff = (ff | 0x0001) if offset else (ff | IP_FLAG_MF)
    return poke(frame, 20, u16(ff))


def runts(frame: bytes) -> list[bytes]:
    """Frames shorter than an Ethernet and a fixed IPv4 header (REQ-RX-1): 1, 13, 14, 33."""
    return [frame[:n] for n in (1, 13, 14, 33)]


def length_variants(frame: bytes) -> list[bytes]:
    """REQ-RX-2: IPv4 total length below 4*IHL + 8, above the bytes present; UDP length
    below 8 (the IPv4 checksum valid in each)."""
    total = int.from_bytes(frame[16:18], "big")
    return [
        poke(frame, 16, u16(27)),
        poke(frame, 16, u16(total + 200)),
        poke(frame, 38, u16(7), fix_ip=True),
    ]


def ethernet_padding(frame: bytes, n: int) -> bytes:
    """``n`` bytes after the IPv4 datagram (ignored, REQ-RX-2)."""
    return frame + bytes((i * 37 + 5) & 0xFF for i in range(n))


def gvsp_variants(cfg: PipelineConfig, block_id: int, pid: int) -> list[bytes]:
    """REQ-RX-6: EI set, format 4, a leader with packet_id 1, a short leader, a short
    trailer, a payload with packet_id 0, one without data, a UDP payload of 7 bytes."""

    def g(fmt: int, packet_id: int, rest: bytes, ei: bool = False) -> bytes:
        hdr = GvspHeader(0, block_id, fmt, packet_id, ei).pack()
        return udp(cfg, hdr + rest)

    leader_body = bytes(36)
    return [
        g(GVSP_PAYLOAD, pid, bytes(16), ei=True),
        g(4, pid, bytes(16)),
        g(1, 1, leader_body),
        g(1, 0, leader_body[:35]),
        g(2, pid, bytes(7)),
        g(GVSP_PAYLOAD, 0, bytes(16)),
        g(GVSP_PAYLOAD, pid, b""),
        udp(cfg, bytes(7)),
    ]


def retag(frame: bytes, block_id: int) -> bytes:
    """A GVSP packet with another block id (checksums valid again)."""
    u = UdpFrame.unpack(frame)
    payload = u16(0) + u16(block_id) + u.payload[4:]
    return dataclasses.replace(u, payload=payload, pad=b"").pack(
        udp_checksum_on=u.udp.checksum != 0
    )


def with_data(frame: bytes, extra: bytes) -> bytes:
    """A GVSP packet with ``extra`` bytes appended to its data (checksums valid)."""
    u = UdpFrame.unpack(frame)
    return dataclasses.replace(u, payload=u.payload + extra, pad=b"").pack(
        udp_checksum_on=u.udp.checksum != 0
    )
