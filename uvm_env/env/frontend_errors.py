"""The error classes of SPEC section 2, one stimulus builder each.

:data:`ERROR_CLASSES` maps a class name to a function of a
:class:`~.frontend_stimulus.FrontendStimulus` returning the operations of that
class: the faulty block(s) and then a clean block, so that every class also shows
that the receiver starts the next block clean (REQ-RX-13).  Every entry of the
camera's ``FAULTS`` is a class (its table says what the receiver must count), and
so is every case those do not make: the MAC's bad-frame flag, IPv4 options, foreign
traffic, runts, the REQ-RX-2 and REQ-RX-6 variants, leaders duplicated or arriving
while a block is open, packet 1 lost, reordering, data beyond the slot or the
frame, a zero UDP checksum, the end of stream with a block open.  The expected
outcome is always the model's (the scoreboard compares every frame and counter).
"""

from __future__ import annotations

from collections.abc import Callable

from siftqual.camera.faults import FAULTS
from siftqual.net.packets import GvspHeader, UdpFrame
from siftqual.uvm_env.agents.frontend_items import EthOp, Ops

from . import frontend_packets as pk
from .frontend_stimulus import FrontendStimulus, frames

#: Payload size of the error classes' blocks: 9 payload packets at 128 x 64.
PAYLOAD = 1000
Builder = Callable[[FrontendStimulus], Ops]


def _fault(name: str) -> Builder:
    def build(st: FrontendStimulus) -> Ops:
        return frames(st.block(PAYLOAD, faults=[name]))

    build.__doc__ = f"The camera's fault {name} (siftqual/camera/faults.py)."
    return build


def _inner(st: FrontendStimulus, blk: list[bytes]) -> int:
    """A random payload packet index of ``blk`` other than the first and last."""
    return int(st.rng.integers(2, len(blk) - 2))


def mac_error(st: FrontendStimulus) -> Ops:
    """REQ-RX-16: a payload packet and, in the next block, the leader flagged bad by
    the MAC: counted in rx_mac_error and dropped before any check (a gap; no block)."""
    a, b = st.block(PAYLOAD), st.block(PAYLOAD)
    return frames(a, mac_error=[_inner(st, a)]) + frames(b, mac_error=[0])


def ipv4_options(st: FrontendStimulus) -> Ops:
    """REQ-RX-2, REQ-RX-4: every packet behind an IPv4 header with 1..10 option words:
    the checksum covers them, the UDP header follows them; the frame is intact."""
    blk = st.block(PAYLOAD)
    return frames(pk.with_options(p, int(st.rng.integers(1, 11)), st.rng) for p in blk)


def _inserted(st: FrontendStimulus, extra: list[bytes]) -> Ops:
    blk = st.block(PAYLOAD)
    k = _inner(st, blk)
    return frames([*blk[:k], *extra, *blk[k:]])


def vlan_tagged(st: FrontendStimulus) -> Ops:
    """REQ-RX-1: 802.1Q-tagged copies of two packets among the block's: not UDP/IPv4."""
    blk = st.block(PAYLOAD)
    return _inserted(st, [pk.vlan_tagged(blk[1], st.rng), pk.vlan_tagged(blk[-1], st.rng)])


def ipv6(st: FrontendStimulus) -> Ops:
    """REQ-RX-1: IPv6 frames (EtherType 0x86DD) among the block's packets."""
    blk = st.block(PAYLOAD)
    return _inserted(st, [pk.ipv6(blk[2]), pk.ipv6(blk[0])])


def arp_anywhere(st: FrontendStimulus) -> Ops:
    """REQ-RX-1: ARP requests before the leader and among the payload packets."""
    return [EthOp.frame(pk.arp()), *_inserted(st, [pk.arp(), pk.arp()])]


def gvcp(st: FrontendStimulus) -> Ops:
    """REQ-RX-3: GVCP traffic (UDP between the control ports) among the packets."""
    return _inserted(st, [pk.gvcp(st.cfg), pk.gvcp(st.cfg)])


def ipv4_not_udp(st: FrontendStimulus) -> Ops:
    """REQ-RX-1: IPv4 packets that are TCP, fragments (MF, offset), version 6 or IHL 4."""
    blk = st.block(PAYLOAD)
    p = blk[3]
    bad = [
        pk.tcp(p),
        pk.fragment(p),
        pk.fragment(p, offset=True),
        pk.poke(p, 14, b"\x65"),
        pk.poke(p, 14, b"\x44"),
    ]
    return _inserted(st, bad)


def runts(st: FrontendStimulus) -> Ops:
    """REQ-RX-1: frames of 1, 13, 14 and 33 bytes (shorter than 34) among the packets."""
    blk = st.block(PAYLOAD)
    return _inserted(st, pk.runts(blk[4]))


def lengths(st: FrontendStimulus) -> Ops:
    """REQ-RX-2: IPv4 total length below 4*IHL+8 and beyond the frame, UDP length below
    8 (copies of a packet, inserted); Ethernet padding after a datagram is ignored."""
    blk = st.block(PAYLOAD)
    k = _inner(st, blk)
    padded = pk.ethernet_padding(blk[k], 40)
    return frames([*blk[:k], *pk.length_variants(blk[k]), padded, *blk[k + 1 :]])


def gvsp_headers(st: FrontendStimulus) -> Ops:
    """REQ-RX-6: EI set, format 4, a leader with packet_id 1, leader and trailer too
    short, payload packet_id 0, a payload without data, a UDP payload of 7 bytes."""
    blk = st.block(PAYLOAD)
    k = _inner(st, blk)
    bid = GvspHeader.unpack(UdpFrame.unpack(blk[0]).payload).block_id
    return frames([*blk[:k], *pk.gvsp_variants(st.cfg, bid, k), *blk[k:]])


def duplicate_leader(st: FrontendStimulus) -> Ops:
    """REQ-RX-7.1: the leader twice in a row and once more mid-block: each repeat counted
    in rx_packet_id_dup, flag DUPLICATE, the frame intact."""
    blk = st.block(PAYLOAD)
    k = _inner(st, blk)
    return frames([blk[0], blk[0], *blk[1:k], blk[0], *blk[k:]])


def leader_while_open(st: FrontendStimulus) -> Ops:
    """REQ-RX-7.2, REQ-RX-12: the next block's leader after half of a block: that block
    closes as missing its trailer (NO_TRAILER, MISSING_DATA, fill 0x00)."""
    blk = st.block(PAYLOAD)
    return frames(blk[: len(blk) // 2])


def packet1_lost(st: FrontendStimulus) -> Ops:
    """REQ-RX-9, REQ-RX-10: payload packet 1 lost: the slot size comes from packet 2;
    a gap, slot 1 zero-filled."""
    blk = st.block(PAYLOAD)
    return frames([blk[0], *blk[2:]])


def reordered(st: FrontendStimulus) -> Ops:
    """REQ-RX-10: two payload packets swapped: a gap at the early one, the late one
    dropped as a duplicate (MISSING_DATA, DUPLICATE, its slot zero-filled)."""
    blk = st.block(PAYLOAD)
    k = _inner(st, blk)
    return frames([*blk[:k], blk[k + 1], blk[k], *blk[k + 2 :]])


def foreign_block(st: FrontendStimulus) -> Ops:
    """REQ-RX-8: a payload packet and a trailer of another block id mid-block: no
    leader for them; the open block goes on."""
    blk = st.block(PAYLOAD)
    k = _inner(st, blk)
    other = (st.block_id + 100) & 0xFFFF or 1
    return frames([*blk[:k], pk.retag(blk[k], other), pk.retag(blk[-1], other), *blk[k:]])


def trailer_twice(st: FrontendStimulus) -> Ops:
    """REQ-RX-8, REQ-RX-12: the trailer again after the block closed: no leader."""
    blk = st.block(PAYLOAD)
    return frames([*blk, blk[-1]])


def beyond_frame(st: FrontendStimulus) -> Ops:
    """REQ-RX-11: the last payload packet with data past W*H: the excess discarded
    (OVERSIZE); then a block of one 20,000-byte packet, beyond the slot size limit
    rx_max_payload and beyond the receiver's 16 KiB buffer (REQ-RX-18)."""
    blk = st.block(PAYLOAD)
    last = pk.with_data(blk[-2], bytes(range(256)) * 2)
    big = st.block(st.cfg.width * st.cfg.height)
    jumbo = pk.with_data(big[1], bytes((i * 7) & 0xFF for i in range(20000 - len(big[1]))))
    return frames([*blk[:-2], last, blk[-1], big[0], jumbo, big[-1]])


def udp_checksum_zero(st: FrontendStimulus) -> Ops:
    """REQ-RX-5: a stream without UDP checksums, one data byte corrupted: not checked,
    so the corrupted byte reaches the image."""
    blk = st.block(PAYLOAD, udp_checksum=False)
    k = _inner(st, blk)
    bad = bytearray(blk[k])
    bad[60] ^= 0xFF
    return frames([*blk[:k], bytes(bad), *blk[k + 1 :]])


def eos_block_open(st: FrontendStimulus) -> Ops:
    """REQ-RX-12, REQ-RX-17: a block without its trailer, then the end of stream (the
    frame NO_TRAILER); half a block and the end of stream (NO_TRAILER, MISSING_DATA);
    an end of stream with nothing open does nothing."""
    a, b = st.block(PAYLOAD), st.block(PAYLOAD)
    half = b[: len(b) // 2]
    return [*frames(a[:-1]), EthOp.eos(), *frames(half), EthOp.eos(3), EthOp.eos(1)]


def error_class_ops(name: str, st: FrontendStimulus) -> Ops:
    """The operations of error class ``name``, then a clean block."""
    return ERROR_CLASSES[name](st) + frames(st.block(PAYLOAD))


#: Every error class: the camera's FAULTS first, then the cases above.
ERROR_CLASSES: dict[str, Builder] = {
    **{name: _fault(name) for name in sorted(FAULTS)},
    **{
        f.__name__: f
        for f in (
            mac_error,
            ipv4_options,
            vlan_tagged,
            ipv6,
            arp_anywhere,
            gvcp,
            ipv4_not_udp,
            runts,
            lengths,
            gvsp_headers,
            duplicate_leader,
            leader_while_open,
            packet1_lost,
            reordered,
            foreign_block,
            trailer_twice,
            beyond_frame,
            udp_checksum_zero,
            eos_block_open,
        )
    },
}
