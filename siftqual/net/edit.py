"""Edits of a well-formed Ethernet frame for the receiver's error cases (dut/SPEC.md
section 2): a field written in place with the IPv4 header checksum made valid again,
so that a frame is wrong only where a test says."""

from __future__ import annotations

from siftqual.net.checksum import internet_checksum


def fix_ip_checksum(frame: bytes) -> bytes:
    """The frame with its IPv4 header checksum recomputed over 4*IHL bytes."""
    f = bytearray(frame)
    hl = 4 * (f[14] & 0x0F)
    f[24:26] = b"\x00\x00"
    f[24:26] = internet_checksum(bytes(f[14 : 14 + hl])).to_bytes(2, "big")
    return bytes(f)


def poke(frame: bytes, offset: int, value: bytes, fix_ip: bool = True) -> bytes:
    """The frame with ``value`` written at ``offset`` (the IPv4 checksum fixed again)."""
    f = bytearray(frame)
    f[offset : offset + len(value)] = value
    return fix_ip_checksum(bytes(f)) if fix_ip else bytes(f)


def u16(v: int) -> bytes:
    """Big-endian u16 of ``v`` (its low 16 bits)."""
    return (v & 0xFFFF).to_bytes(2, "big")
