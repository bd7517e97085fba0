"""Internet checksum (RFC 1071): the 16-bit ones'-complement sum.

Used by the IPv4 header checksum and the UDP checksum (dut/SPEC.md REQ-RX-4,
REQ-RX-5, REQ-TX-3, REQ-CAM-3).
"""

from __future__ import annotations

import numpy as np

#: Bytes-like input accepted by the functions below.
Buffer = bytes | bytearray | memoryview | np.ndarray


def _as_u8(data: Buffer) -> np.ndarray:
    if isinstance(data, np.ndarray):
        return np.ascontiguousarray(data, dtype=np.uint8).reshape(-1)
    return np.frombuffer(data, dtype=np.uint8)


def fold(total: int) -> int:
    """End-around-carry fold of a non-negative integer to 16 bits."""
    while total > 0xFFFF:
        total = (total & 0xFFFF) + (total >> 16)
    return total


def ones_complement_sum(data: Buffer, initial: int = 0) -> int:
    """Ones'-complement sum of ``data`` as big-endian 16-bit words.

    An odd trailing byte is padded with a zero byte, as RFC 768 prescribes.
    ``initial`` is a partial sum to continue (for example the pseudo-header).
    The result is folded but not complemented: a header carrying a valid
    checksum sums to 0xFFFF.
    """
    u8 = _as_u8(data)
    n = u8.size
    # uint64 cannot overflow: even a 64 KiB datagram sums to < 2**32.
    total = int(u8[: n & ~1].view(">u2").sum(dtype=np.uint64)) if n >= 2 else 0
    if n & 1:
        total += int(u8[-1]) << 8
    return fold(total + initial)


def internet_checksum(data: Buffer, initial: int = 0) -> int:
    """The value to write into a checksum field that is zero in ``data``."""
    return ~ones_complement_sum(data, initial) & 0xFFFF


def pseudo_header_sum(src_ip: bytes, dst_ip: bytes, protocol: int, length: int) -> int:
    """Partial sum of the IPv4 pseudo-header (RFC 768) for a UDP checksum."""
    words = (
        (src_ip[0] << 8 | src_ip[1])
        + (src_ip[2] << 8 | src_ip[3])
        + (dst_ip[0] << 8 | dst_ip[1])
        + (dst_ip[2] << 8 | dst_ip[3])
        + protocol
        + length
    )
    return fold(words)


def udp_checksum(src_ip: bytes, dst_ip: bytes, segment: Buffer) -> int:
    """UDP checksum of ``segment`` (UDP header with a zero checksum field, then data).

    A computed value of 0 is sent as 0xFFFF, because 0 means "no checksum".
    """
    seg = _as_u8(segment)
    csum = internet_checksum(seg, pseudo_header_sum(src_ip, dst_ip, 17, seg.size))
    return csum or 0xFFFF
