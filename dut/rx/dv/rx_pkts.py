"""Hand-made packets for the receiver's corner cases (dut/SPEC.md section 2).

The camera (siftqual/camera) makes well-formed blocks and its fault injectors
one error each; the frames here are the cases those do not make: IPv4
options, a zero UDP checksum with corrupted data, Ethernet padding and IPv4
bytes after the UDP datagram, jumbo payloads beyond the 16 KiB buffer,
foreign traffic, runts, every REQ-RX-2 and REQ-RX-6 variant.  Built with the
project's own header classes, so a field is wrong only where a case says so.
"""

from __future__ import annotations

import dataclasses
import struct

from siftqual.camera.camera import CAMERA_IP, CAMERA_MAC, CAMERA_PORT, DUT_IP, DUT_MAC
from siftqual.model.config import PipelineConfig
from siftqual.net.edit import fix_ip_checksum as fix_ip_checksum  # the case tables edit frames
from siftqual.net.edit import poke as poke
from siftqual.net.edit import u16 as u16
from siftqual.net.packets import (
    ETHERTYPE_IPV4,
    IP_FLAG_DF,
    EthernetHeader,
    GvspImageLeader,
    GvspImageTrailer,
    IPv4Header,
    UdpFrame,
    UdpHeader,
    build_arp_request,
    gvsp_leader,
    gvsp_payload,
    gvsp_trailer,
)

#: GVCP, the control channel a camera link carries too (GigE Vision port 3956).
GVCP_PORT = 3956


def udp(
    cfg: PipelineConfig,
    payload: bytes,
    *,
    options: bytes = b"",
    checksum: bool = True,
    dst_port: int | None = None,
    pad: bytes = b"",
    flags_fragment: int = IP_FLAG_DF,
    protocol: int = 17,
    ident: int = 0,
) -> bytes:
    """An Ethernet / IPv4 / UDP frame to the receiver, lengths and checksums valid.

    ``options`` (a multiple of 4 bytes) makes IHL > 5; ``pad`` follows the
    IPv4 datagram (Ethernet padding, not counted in total_length).
    """
    assert len(options) % 4 == 0
    frame = UdpFrame(
        EthernetHeader(DUT_MAC, CAMERA_MAC, ETHERTYPE_IPV4),
        IPv4Header(
            src=CAMERA_IP,
            dst=DUT_IP,
            identification=ident,
            flags_fragment=flags_fragment,
            protocol=protocol,
            ihl=5 + len(options) // 4,
            options=options,
        ),
        UdpHeader(CAMERA_PORT, cfg.rx_udp_port if dst_port is None else dst_port),
        payload,
        pad,
    )
    return frame.pack(udp_checksum_on=checksum)


def leader(cfg: PipelineConfig, block_id: int, status: int = 0, **fields: int) -> bytes:
    """UDP payload of an image leader for the sensor; ``fields`` override (REQ-RX-7)."""
    ld = GvspImageLeader(timestamp=0x0123_4567_89AB, size_x=cfg.width, size_y=cfg.height)
    return gvsp_leader(block_id, dataclasses.replace(ld, **fields), status)


def trailer(cfg: PipelineConfig, block_id: int, packet_id: int) -> bytes:
    """UDP payload of an image trailer."""
    return gvsp_trailer(block_id, packet_id, GvspImageTrailer(size_y=cfg.height))


def payload(block_id: int, packet_id: int, data: bytes) -> bytes:
    """UDP payload of a payload packet."""
    return gvsp_payload(block_id, packet_id, data)


def gvsp(status: int, block_id: int, fmt_byte: int, packet_id: int, rest: bytes) -> bytes:
    """A GVSP header with every field raw (EI bit, any format), then ``rest``."""
    hdr = struct.pack(">HHBBH", status, block_id, fmt_byte, packet_id >> 16, packet_id & 0xFFFF)
    return hdr + rest


def arp() -> bytes:
    """An ARP request from the camera."""
    return build_arp_request(CAMERA_MAC, CAMERA_IP, DUT_IP)


def ethertype(frame: bytes, value: int) -> bytes:
    """The frame with another EtherType (IPv6 0x86DD, ...)."""
    return frame[:12] + u16(value) + frame[14:]


def data_of(frame: bytes) -> bytes:
    """The data bytes (after the GVSP header) of a well-formed frame."""
    return UdpFrame.unpack(frame).payload[8:]
