"""Names of the bytes of an output Ethernet frame (REQ-TX-2..8, REQ-REC-1).

A scoreboard that finds a differing byte reports the field it belongs to,
so a reviewer reads "record 3 descriptor value 17" instead of "byte 780".
"""

from __future__ import annotations

from .record import RECORD_BYTES

_ETH_IP_UDP = [
    (0, 6, "Ethernet destination MAC"),
    (6, 6, "Ethernet source MAC"),
    (12, 2, "EtherType"),
    (14, 1, "IPv4 version/IHL"),
    (15, 1, "IPv4 DSCP/ECN"),
    (16, 2, "IPv4 total length"),
    (18, 2, "IPv4 identification"),
    (20, 2, "IPv4 flags/fragment offset"),
    (22, 1, "IPv4 TTL"),
    (23, 1, "IPv4 protocol"),
    (24, 2, "IPv4 header checksum"),
    (26, 4, "IPv4 source address"),
    (30, 4, "IPv4 destination address"),
    (34, 2, "UDP source port"),
    (36, 2, "UDP destination port"),
    (38, 2, "UDP length"),
    (40, 2, "UDP checksum"),
    (42, 2, "SQ magic"),
    (44, 1, "SQ version"),
    (45, 1, "SQ type"),
    (46, 2, "SQ frame_count"),
    (48, 2, "SQ block_id"),
    (50, 2, "SQ seq"),
    (52, 2, "SQ count"),
    (54, 2, "SQ first"),
    (56, 2, "SQ frame_flags"),
]
PAYLOAD = 58
_MATCH_FIELDS = ["slot", "prev_slot", "x", "y", "prev_x", "prev_y", "distance", "distance"]
_FRAME_END = [
    "kp_in",
    "kp_suppressed",
    "kp_over_limit",
    "kp_stored",
    "matches",
    "prev_stored",
    "reserved",
    "reserved",
]


_RECORD_FIELDS = (
    (1799, "second orientation"),
    (1798, "frame flagged"),
    (1797, "polarity"),
    (1792, "orientation"),
    (1790, "octave"),
    (1779, "Y"),
    (1768, "X"),
)


def record_bit_field(bit: int) -> str:
    """The REQ-REC-1 field holding record bit ``bit`` (0 = LSB)."""
    if bit < 1768:
        return f"descriptor value {bit // 13}"
    for lo, name in _RECORD_FIELDS:
        if bit >= lo:
            return name
    raise AssertionError(bit)


def describe_byte(frame: bytes, offset: int) -> str:
    """Human name of byte ``offset`` of an output Ethernet frame."""
    for start, size, name in _ETH_IP_UDP:
        if start <= offset < start + size:
            return name
    if offset >= len(frame) or len(frame) <= 45:
        return "beyond the frame"
    rel = offset - PAYLOAD
    ptype = frame[45]
    if ptype == 1:
        rec, b = divmod(rel, RECORD_BYTES)
        hi_bit = (RECORD_BYTES - 1 - b) * 8 + 7
        return f"keypoint record {rec} (of this packet), {record_bit_field(hi_bit)}"
    if ptype == 2:
        rec, b = divmod(rel, 16)
        return f"match record {rec} (of this packet), {_MATCH_FIELDS[b // 2]}"
    if ptype == 3:
        return f"FRAME_END {_FRAME_END[min(rel // 2, 7)]}"
    return f"payload byte {rel} of unknown type {ptype}"


def first_difference(expected: list[bytes], actual: list[bytes]) -> str | None:
    """None when equal, else one line naming the first differing packet and field."""
    for k, (e, a) in enumerate(zip(expected, actual, strict=False)):
        if e != a:
            n = min(len(e), len(a))
            off = next((i for i in range(n) if e[i] != a[i]), n)
            if off == n:
                return f"packet {k}: length {len(a)}, expected {len(e)}"
            return (
                f"packet {k} byte {off} ({describe_byte(e, off)}): "
                f"expected 0x{e[off]:02x}, got 0x{a[off]:02x}"
            )
    if len(expected) != len(actual):
        return f"{len(actual)} packets, expected {len(expected)}"
    return None
