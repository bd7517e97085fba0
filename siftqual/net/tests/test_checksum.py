"""Ones'-complement checksum (REQ-RX-4, REQ-RX-5, REQ-TX-3, REQ-CAM-3)."""

import numpy as np
import pytest

from siftqual.net.checksum import (
    internet_checksum,
    ones_complement_sum,
    pseudo_header_sum,
    udp_checksum,
)


def _naive_sum(data: bytes) -> int:
    """Word-by-word RFC 1071 sum, an independent oracle."""
    if len(data) % 2:
        data += b"\x00"
    s = 0
    for i in range(0, len(data), 2):
        s += (data[i] << 8) | data[i + 1]
        s = (s & 0xFFFF) + (s >> 16)
    return s


def test_rfc1071_example():
    """REQ-RX-4: the worked example of RFC 1071 section 3 (sum 0xddf2)."""
    assert ones_complement_sum(bytes.fromhex("0001f203f4f5f6f7")) == 0xDDF2
    assert internet_checksum(bytes.fromhex("0001f203f4f5f6f7")) == 0x220D


def test_ipv4_header_hand_computed():
    """REQ-RX-4, REQ-TX-3: a textbook IPv4 header, checksum 0xb861.

    4500+0073+0000+4000+4011+c0a8+0001+c0a8+00c7 = 0x2479c -> 0x479e,
    complement 0xb861.  With the checksum in place the header sums to 0xffff.
    """
    hdr = bytes.fromhex("450000730000400040110000c0a80001c0a800c7")
    assert internet_checksum(hdr) == 0xB861
    good = hdr[:10] + b"\xb8\x61" + hdr[12:]
    assert ones_complement_sum(good) == 0xFFFF


def test_udp_hand_computed():
    """REQ-RX-5, REQ-CAM-3: UDP 192.0.2.10:50000 -> 192.0.2.1:20202, data 00 01 02 03.

    Pseudo-header c000+020a+c000+0201+0011+000c, header c350+4eea+000c+0000,
    data 0001+0203: total 0x29872 -> 0x9874, checksum ~0x9874 = 0x678b.
    """
    src, dst = bytes([192, 0, 2, 10]), bytes([192, 0, 2, 1])
    seg = bytes.fromhex("c3504eea000c0000") + b"\x00\x01\x02\x03"
    assert udp_checksum(src, dst, seg) == 0x678B
    full = seg[:6] + b"\x67\x8b" + seg[8:]
    assert ones_complement_sum(full, pseudo_header_sum(src, dst, 17, len(full))) == 0xFFFF


def test_udp_zero_result_sent_as_ffff():
    """REQ-RX-5: a computed UDP checksum of 0 is transmitted as 0xffff (RFC 768)."""
    src, dst = bytes(4), bytes(4)
    # Choose data so that the complemented sum is 0: the sum must be 0xffff.
    base = bytes.fromhex("00010002000a0000")
    partial = ones_complement_sum(base, pseudo_header_sum(src, dst, 17, 10))
    fill = (0xFFFF - partial) & 0xFFFF
    seg = base + fill.to_bytes(2, "big")
    assert udp_checksum(src, dst, seg) == 0xFFFF


@pytest.mark.parametrize("n", [0, 1, 2, 3, 21, 1472, 1473, 9001, 20001])
def test_vectorised_matches_naive(n):
    """REQ-RX-4, REQ-RX-5: numpy sum equals a word-by-word oracle, odd lengths padded."""
    data = np.random.default_rng(n).integers(0, 256, n, dtype=np.uint8).tobytes()
    assert ones_complement_sum(data) == _naive_sum(data)
    assert ones_complement_sum(np.frombuffer(data, np.uint8)) == _naive_sum(data)
    assert ones_complement_sum(memoryview(data)) == _naive_sum(data)


def test_all_ones_words_fold():
    """REQ-RX-4: many 0xffff words fold to 0xffff (end-around carry)."""
    assert ones_complement_sum(b"\xff" * 100000) == 0xFFFF
