"""Fault injection on the packets of one GVSP block (dut/SPEC.md REQ-CAM-4).

Every fault is a pure function ``(packets, rng) -> packets`` on the Ethernet
frames of one block as :class:`~siftqual.camera.camera.GvspCamera`
makes them (leader, payload 1..N, trailer); where it must pick a packet it
draws from ``rng``.  Packets are found by their GVSP header, not their
position, so faults compose.

Each fault exercises one REQ-RX error class.  The table below (also in
:data:`FAULTS`, used by the tests) is what the receiver must report when
the fault is applied alone to a block of N >= 2 payload packets in an
otherwise clean stream, with ``rx_max_payload >= payload_size``.  Faults
that corrupt a packet make the receiver drop it, so the payload packet is
lost; they always pick one of packets 1..N-1, so its loss shows as a
``packet_id`` gap at the next one (REQ-RX-10) and its slot is zero-filled.

=================  ===========================================  ========================
fault              counters incremented                         frame flags
=================  ===========================================  ========================
bad_ip_checksum    rx_bad_ip_checksum +1, rx_packet_id_gap +1   MISSING_DATA
bad_udp_checksum   rx_bad_udp_checksum +1, rx_packet_id_gap +1  MISSING_DATA
wrong_port         rx_wrong_port +1, rx_packet_id_gap +1        MISSING_DATA
not_udp_ipv4       rx_not_udp_ipv4 +1, rx_packet_id_gap +1      MISSING_DATA
arp                rx_not_udp_ipv4 +1                           none (frame intact)
bad_length         rx_bad_length +1, rx_packet_id_gap +1        MISSING_DATA
not_gvsp           rx_not_gvsp +1, rx_packet_id_gap +1          MISSING_DATA
packet_id_gap      rx_packet_id_gap +1                          MISSING_DATA
packet_id_dup      rx_packet_id_dup +1                          DUPLICATE
no_leader          rx_no_leader +(N+1)                          no frame for the block
missing_trailer    rx_missing_trailer +1                        NO_TRAILER
bad_leader_format  rx_bad_leader +1, rx_no_leader +(N+1)        no frame for the block
bad_leader_size    rx_bad_leader +1, rx_no_leader +(N+1)        no frame for the block
oversize           rx_oversize +1                               OVERSIZE
truncated          rx_truncated +1                              TRUNCATED | MISSING_DATA
=================  ===========================================  ========================

``missing_trailer``'s frame is delivered when the next leader arrives, or at
the end of the stream.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from siftqual.ground.errors import SiftqualError
from siftqual.net.packets import (
    GVSP_HEADER_LEN,
    GVSP_LEADER,
    GVSP_PAYLOAD,
    GVSP_TRAILER,
    PIXEL_FORMAT_MONO8,
    GvspHeader,
    GvspImageLeader,
    UdpFrame,
    add_vlan_tag,
    build_arp_request,
)

# Frame flags (REQ-RX-14); duplicated from the receiver model so that the
# camera package does not depend on it.
MISSING_DATA, TRUNCATED, NO_TRAILER, OVERSIZE, DUPLICATE = 1, 2, 4, 8, 16

Packets = list[bytes]
FaultFn = Callable[[Packets, np.random.Generator], Packets]


@dataclass(frozen=True)
class _Layout:
    """Where the GVSP packets of a block are in its packet list."""

    leader: int | None
    payload: list[int]  #: indices of payload packets, in list order
    trailer: int | None


def _gvsp(frame: bytes) -> tuple[UdpFrame, GvspHeader] | None:
    try:
        udp = UdpFrame.unpack(frame)
        return udp, GvspHeader.unpack(udp.payload)
    except ValueError:
        return None


def _layout(packets: Packets) -> _Layout:
    leader = trailer = None
    payload: list[int] = []
    for idx, frame in enumerate(packets):
        parsed = _gvsp(frame)
        if parsed is None:
            continue
        fmt = parsed[1].packet_format
        if fmt == GVSP_LEADER and leader is None:
            leader = idx
        elif fmt == GVSP_TRAILER:
            trailer = idx
        elif fmt == GVSP_PAYLOAD:
            payload.append(idx)
    return _Layout(leader, payload, trailer)


def _need(name: str, what: object) -> None:
    if what is None or what == []:
        raise SiftqualError(f"fault {name}: the block has no packet to apply it to")


def _pick_inner(name: str, packets: Packets, rng: np.random.Generator) -> int:
    """Index of a random payload packet other than the last one."""
    lay = _layout(packets)
    if len(lay.payload) < 2:
        raise SiftqualError(
            f"fault {name}: needs at least 2 payload packets in the block "
            "(use a smaller payload size or a larger image)"
        )
    return lay.payload[int(rng.integers(0, len(lay.payload) - 1))]


def _replace(packets: Packets, idx: int, frame: bytes) -> Packets:
    return [*packets[:idx], frame, *packets[idx + 1 :]]


def _with_gvsp_payload(udp: UdpFrame, payload: bytes) -> bytes:
    """Rebuild with a new UDP payload and valid lengths and checksums."""
    return dataclasses.replace(udp, payload=payload, pad=b"").pack(
        udp_checksum_on=udp.udp.checksum != 0
    )


# --- the faults ----------------------------------------------------------------


def bad_ip_checksum(packets: Packets, rng: np.random.Generator) -> Packets:
    """Flip one bit of a payload packet's IPv4 header checksum.

    Expect ``rx_bad_ip_checksum`` +1 (REQ-RX-4); the packet is lost:
    ``rx_packet_id_gap`` +1 and flag ``MISSING_DATA`` (REQ-RX-10, 11).
    """
    idx = _pick_inner("bad_ip_checksum", packets, rng)
    frame = bytearray(packets[idx])
    bit = int(rng.integers(0, 16))
    frame[14 + 10 + (bit >> 3)] ^= 1 << (bit & 7)
    return _replace(packets, idx, bytes(frame))


def bad_udp_checksum(packets: Packets, rng: np.random.Generator) -> Packets:
    """Flip one bit of a payload packet's image data, keeping the original UDP checksum.

    A single-bit change always changes the ones'-complement sum.  Expect
    ``rx_bad_udp_checksum`` +1 (REQ-RX-5); the packet is lost:
    ``rx_packet_id_gap`` +1 and flag ``MISSING_DATA``.
    """
    idx = _pick_inner("bad_udp_checksum", packets, rng)
    udp = UdpFrame.unpack(packets[idx])
    if udp.udp.checksum == 0:
        # The stream carries no UDP checksum; give this packet its correct
        # one first, so that the flipped bit is detectable.
        good = UdpFrame.unpack(dataclasses.replace(udp, pad=b"").pack())
        udp = dataclasses.replace(udp, udp=good.udp)
    data = bytearray(udp.payload)
    pos = GVSP_HEADER_LEN + int(rng.integers(0, len(data) - GVSP_HEADER_LEN))
    data[pos] ^= 1 << int(rng.integers(0, 8))
    frame = dataclasses.replace(udp, payload=bytes(data)).pack(fix=False)
    return _replace(packets, idx, frame)


def wrong_port(packets: Packets, rng: np.random.Generator) -> Packets:
    """Send one payload packet to the next UDP port up (checksums valid).

    Expect ``rx_wrong_port`` +1 (REQ-RX-3); the packet is lost:
    ``rx_packet_id_gap`` +1 and flag ``MISSING_DATA``.
    """
    idx = _pick_inner("wrong_port", packets, rng)
    udp = UdpFrame.unpack(packets[idx])
    hdr = dataclasses.replace(udp.udp, dst_port=(udp.udp.dst_port + 1) & 0xFFFF)
    frame = dataclasses.replace(udp, udp=hdr, pad=b"").pack(udp_checksum_on=udp.udp.checksum != 0)
    return _replace(packets, idx, frame)


def not_udp_ipv4(packets: Packets, rng: np.random.Generator) -> Packets:
    """Replace one payload packet by an 802.1Q VLAN-tagged copy (VID 1..4094).

    Expect ``rx_not_udp_ipv4`` +1 (REQ-RX-1: EtherType 0x8100); the packet
    is lost: ``rx_packet_id_gap`` +1 and flag ``MISSING_DATA``.
    """
    idx = _pick_inner("not_udp_ipv4", packets, rng)
    frame = add_vlan_tag(packets[idx], int(rng.integers(1, 4095)))
    return _replace(packets, idx, frame)


def arp(packets: Packets, rng: np.random.Generator) -> Packets:
    """Insert an ARP request from the camera between two payload packets.

    Expect ``rx_not_udp_ipv4`` +1 (REQ-RX-1) and nothing else: the frame
    is intact and unflagged.
    """
    lay = _layout(packets)
    _need("arp", lay.payload)
    idx = lay.payload[int(rng.integers(0, len(lay.payload)))]
    udp = UdpFrame.unpack(packets[idx])
    frame = build_arp_request(udp.eth.src, udp.ip.src, udp.ip.dst)
    return [*packets[: idx + 1], frame, *packets[idx + 1 :]]


def bad_length(packets: Packets, rng: np.random.Generator) -> Packets:
    """Overstate one payload packet's UDP length by 1..8 bytes.

    The IPv4 header and its checksum stay valid.  Expect ``rx_bad_length``
    +1 (REQ-RX-2: UDP length larger than the IPv4 payload); the packet is
    lost: ``rx_packet_id_gap`` +1 and flag ``MISSING_DATA``.
    """
    idx = _pick_inner("bad_length", packets, rng)
    udp = UdpFrame.unpack(packets[idx])
    hdr = dataclasses.replace(udp.udp, length=udp.udp.length + int(rng.integers(1, 9)))
    frame = dataclasses.replace(udp, udp=hdr).pack(fix=False)
    return _replace(packets, idx, frame)


def not_gvsp(packets: Packets, rng: np.random.Generator) -> Packets:
    """Give one payload packet a non-zero GVSP status (GEV_STATUS_ERROR 0x8FFF).

    Checksums stay valid.  Expect ``rx_not_gvsp`` +1 (REQ-RX-6); the
    packet is lost: ``rx_packet_id_gap`` +1 and flag ``MISSING_DATA``.
    """
    idx = _pick_inner("not_gvsp", packets, rng)
    udp = UdpFrame.unpack(packets[idx])
    frame = _with_gvsp_payload(udp, b"\x8f\xff" + udp.payload[2:])
    return _replace(packets, idx, frame)


def packet_id_gap(packets: Packets, rng: np.random.Generator) -> Packets:
    """Drop one payload packet (not the last).

    Expect ``rx_packet_id_gap`` +1 (REQ-RX-10) and flag ``MISSING_DATA``;
    its slot is zero-filled (REQ-RX-11).
    """
    idx = _pick_inner("packet_id_gap", packets, rng)
    return [*packets[:idx], *packets[idx + 1 :]]


def packet_id_dup(packets: Packets, rng: np.random.Generator) -> Packets:
    """Send one payload packet twice in a row.

    Expect ``rx_packet_id_dup`` +1 (REQ-RX-10) and flag ``DUPLICATE``; the
    image is intact.
    """
    lay = _layout(packets)
    _need("packet_id_dup", lay.payload)
    idx = lay.payload[int(rng.integers(0, len(lay.payload)))]
    return [*packets[: idx + 1], packets[idx], *packets[idx + 1 :]]


def no_leader(packets: Packets, rng: np.random.Generator) -> Packets:
    """Drop the leader: the payload packets and the trailer come without one.

    Expect ``rx_no_leader`` +(N+1) (REQ-RX-8) and no frame for this block.
    """
    del rng
    lay = _layout(packets)
    _need("no_leader", lay.leader)
    assert lay.leader is not None
    return [*packets[: lay.leader], *packets[lay.leader + 1 :]]


def missing_trailer(packets: Packets, rng: np.random.Generator) -> Packets:
    """Drop the trailer.

    Expect ``rx_missing_trailer`` +1 and flag ``NO_TRAILER`` (REQ-RX-12)
    when the next leader (or the end of the stream) closes the block; the
    image is intact.
    """
    del rng
    lay = _layout(packets)
    _need("missing_trailer", lay.trailer)
    assert lay.trailer is not None
    return [*packets[: lay.trailer], *packets[lay.trailer + 1 :]]


def _edit_leader(
    name: str, packets: Packets, edit: Callable[[GvspImageLeader], GvspImageLeader]
) -> Packets:
    lay = _layout(packets)
    _need(name, lay.leader)
    assert lay.leader is not None
    udp = UdpFrame.unpack(packets[lay.leader])
    leader = edit(GvspImageLeader.unpack(udp.payload, GVSP_HEADER_LEN))
    payload = udp.payload[:GVSP_HEADER_LEN] + leader.pack() + udp.payload[GVSP_HEADER_LEN + 36 :]
    return _replace(packets, lay.leader, _with_gvsp_payload(udp, payload))


def bad_leader_format(packets: Packets, rng: np.random.Generator) -> Packets:
    """Announce Mono8 instead of BayerRG8 in the leader (checksums valid).

    Expect ``rx_bad_leader`` +1 (REQ-RX-7); no block opens, so the N
    payload packets and the trailer count ``rx_no_leader`` +(N+1); no frame.
    """
    del rng
    return _edit_leader(
        "bad_leader_format",
        packets,
        lambda ld: dataclasses.replace(ld, pixel_format=PIXEL_FORMAT_MONO8),
    )


def bad_leader_size(packets: Packets, rng: np.random.Generator) -> Packets:
    """Announce a width or a height 16 pixels larger than the sensor's.

    Expect ``rx_bad_leader`` +1 (REQ-RX-7) and ``rx_no_leader`` +(N+1);
    no frame.
    """
    if rng.integers(0, 2):
        return _edit_leader(
            "bad_leader_size", packets, lambda ld: dataclasses.replace(ld, size_x=ld.size_x + 16)
        )
    return _edit_leader(
        "bad_leader_size", packets, lambda ld: dataclasses.replace(ld, size_y=ld.size_y + 16)
    )


def oversize(packets: Packets, rng: np.random.Generator) -> Packets:
    """Append 1..64 extra bytes to one payload packet other than the first.

    Packet 1 is spared because it fixes the slot size P (REQ-RX-9).  Expect
    ``rx_oversize`` +1 and flag ``OVERSIZE`` (REQ-RX-11); the extra bytes
    are discarded and the image is intact.
    """
    lay = _layout(packets)
    if len(lay.payload) < 2:
        raise SiftqualError("fault oversize: needs at least 2 payload packets in the block")
    idx = lay.payload[int(rng.integers(1, len(lay.payload)))]
    udp = UdpFrame.unpack(packets[idx])
    extra = rng.integers(0, 256, size=int(rng.integers(1, 65)), dtype=np.uint8).tobytes()
    return _replace(packets, idx, _with_gvsp_payload(udp, udp.payload + extra))


def truncated(packets: Packets, rng: np.random.Generator) -> Packets:
    """Drop the last 1..3 payload packets (never all when N >= 2) before the trailer.

    Expect ``rx_truncated`` +1 and flags ``TRUNCATED | MISSING_DATA``
    (REQ-RX-12); no gap is counted, as no later payload packet arrives.
    """
    lay = _layout(packets)
    _need("truncated", lay.payload)
    k = int(rng.integers(1, max(1, min(3, len(lay.payload) - 1)) + 1))
    drop = set(lay.payload[-k:])
    return [f for i, f in enumerate(packets) if i not in drop]


@dataclass(frozen=True)
class Fault:
    """A named fault and what the receiver must report for it (see module doc)."""

    name: str
    apply: FaultFn
    counter: str  #: the REQ-RX counter the fault is named after
    #: counter increments for a block of ``n`` payload packets
    expect: Callable[[int], dict[str, int]]
    #: REQ-RX-14 flags of the block's frame; None when the block yields no frame
    flags: int | None


def _lost(counter: str) -> Callable[[int], dict[str, int]]:
    return lambda n: {counter: 1, "rx_packet_id_gap": 1}


FAULTS: dict[str, Fault] = {
    f.name: f
    for f in (
        Fault(
            "bad_ip_checksum",
            bad_ip_checksum,
            "rx_bad_ip_checksum",
            _lost("rx_bad_ip_checksum"),
            MISSING_DATA,
        ),
        Fault(
            "bad_udp_checksum",
            bad_udp_checksum,
            "rx_bad_udp_checksum",
            _lost("rx_bad_udp_checksum"),
            MISSING_DATA,
        ),
        Fault("wrong_port", wrong_port, "rx_wrong_port", _lost("rx_wrong_port"), MISSING_DATA),
        Fault(
            "not_udp_ipv4", not_udp_ipv4, "rx_not_udp_ipv4", _lost("rx_not_udp_ipv4"), MISSING_DATA
        ),
        Fault("arp", arp, "rx_not_udp_ipv4", lambda n: {"rx_not_udp_ipv4": 1}, 0),
        Fault("bad_length", bad_length, "rx_bad_length", _lost("rx_bad_length"), MISSING_DATA),
        Fault("not_gvsp", not_gvsp, "rx_not_gvsp", _lost("rx_not_gvsp"), MISSING_DATA),
        Fault(
            "packet_id_gap",
            packet_id_gap,
            "rx_packet_id_gap",
            lambda n: {"rx_packet_id_gap": 1},
            MISSING_DATA,
        ),
        Fault(
            "packet_id_dup",
            packet_id_dup,
            "rx_packet_id_dup",
            lambda n: {"rx_packet_id_dup": 1},
            DUPLICATE,
        ),
        Fault("no_leader", no_leader, "rx_no_leader", lambda n: {"rx_no_leader": n + 1}, None),
        Fault(
            "missing_trailer",
            missing_trailer,
            "rx_missing_trailer",
            lambda n: {"rx_missing_trailer": 1},
            NO_TRAILER,
        ),
        Fault(
            "bad_leader_format",
            bad_leader_format,
            "rx_bad_leader",
            lambda n: {"rx_bad_leader": 1, "rx_no_leader": n + 1},
            None,
        ),
        Fault(
            "bad_leader_size",
            bad_leader_size,
            "rx_bad_leader",
            lambda n: {"rx_bad_leader": 1, "rx_no_leader": n + 1},
            None,
        ),
        Fault("oversize", oversize, "rx_oversize", lambda n: {"rx_oversize": 1}, OVERSIZE),
        Fault(
            "truncated",
            truncated,
            "rx_truncated",
            lambda n: {"rx_truncated": 1},
            TRUNCATED | MISSING_DATA,
        ),
    )
}


def apply_faults(names: Sequence[str], packets: Packets, rng: np.random.Generator) -> Packets:
    """Apply the named faults to one block's packets, in order."""
    for name in names:
        fault = FAULTS.get(name)
        if fault is None:
            raise SiftqualError(f"unknown fault {name!r}; known: {', '.join(FAULTS)}")
        packets = fault.apply(list(packets), rng)
    return packets
