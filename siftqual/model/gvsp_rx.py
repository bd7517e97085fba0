"""Reference model of the GigE Vision stream receiver (dut/SPEC.md section 2).

One call of :meth:`GvspReceiver.feed` per Ethernet frame, in capture order.
Classification (REQ-RX-1..6) is done on the raw bytes with ``struct``, in the
order the SPEC lists the checks, so a malformed packet is judged exactly as
the RTL sees it.  The block state machine (REQ-RX-7..14) assembles each
frame into a preallocated zero buffer: since an accepted packet never writes
below ``wr`` (its slot starts at or after ``last_id * P``), bytes that no
packet wrote are exactly the 0x00 fill bytes the SPEC delivers.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable
from dataclasses import dataclass, field, fields

import numpy as np

from siftqual.net.checksum import ones_complement_sum, pseudo_header_sum
from siftqual.net.packets import (
    ETH_HEADER_LEN,
    ETHERTYPE_IPV4,
    GVSP_HEADER_LEN,
    GVSP_IMAGE_LEADER_LEN,
    GVSP_IMAGE_TRAILER_LEN,
    GVSP_LEADER,
    GVSP_PAYLOAD,
    GVSP_PAYLOAD_TYPE_IMAGE,
    GVSP_TRAILER,
    IP_FLAG_MF,
    IP_FRAGMENT_OFFSET_MASK,
    IPPROTO_UDP,
    IPV4_MIN_HEADER_LEN,
    PIXEL_FORMAT_BAYER_RG8,
    UDP_HEADER_LEN,
)

from .config import PipelineConfig
from .types import RxCounters, RxFrame

# Frame flags (REQ-RX-14).
MISSING_DATA = 1 << 0
TRUNCATED = 1 << 1
NO_TRAILER = 1 << 2
OVERSIZE = 1 << 3
DUPLICATE = 1 << 4
FLAG_NAMES = {
    MISSING_DATA: "MISSING_DATA",
    TRUNCATED: "TRUNCATED",
    NO_TRAILER: "NO_TRAILER",
    OVERSIZE: "OVERSIZE",
    DUPLICATE: "DUPLICATE",
}

COUNTER_MAX = (1 << 32) - 1

_U16 = struct.Struct(">H")
_GVSP = struct.Struct(">HHBBH")
_LEADER_FIELDS = struct.Struct(">HIIIIIIIHH")  # payload_type .. padding_y
_MIN_IPV4_FRAME = ETH_HEADER_LEN + IPV4_MIN_HEADER_LEN


def flag_names(flags: int) -> list[str]:
    """Names of the REQ-RX-14 bits set in ``flags``, lowest bit first."""
    return [name for bit, name in FLAG_NAMES.items() if flags & bit]


@dataclass
class _Block:
    """The one open block (REQ-RX-7..12)."""

    block_id: int
    buf: np.ndarray
    slot: int | None = None  #: P, learned from the first accepted payload packet
    last_id: int = 0
    wr: int = 0
    flags: int = 0


@dataclass
class _Gvsp:
    """A packet that passed REQ-RX-1..6."""

    block_id: int
    fmt: int
    packet_id: int
    data: memoryview = field(repr=False)  #: bytes after the GVSP header


class GvspReceiver:
    """Bit-exact model of the REQ-RX receiver for one configuration.

    ``counters`` holds the REQ-RX counters; frames come back from
    :meth:`feed` (those completed by the packet) and :meth:`finish` (the
    block still open at the end of the input, REQ-RX-12).
    """

    def __init__(self, cfg: PipelineConfig) -> None:
        self.cfg = cfg
        self.frame_bytes = cfg.width * cfg.height
        self.counters = RxCounters()
        self._block: _Block | None = None
        self._delivered = 0

    # --- helpers -------------------------------------------------------------

    def _count(self, name: str) -> None:
        v = getattr(self.counters, name)
        if v < COUNTER_MAX:
            setattr(self.counters, name, v + 1)

    def _classify(self, eth: bytes | bytearray | memoryview) -> _Gvsp | str:
        """The accepted GVSP packet, or the name of the counter that drops it."""
        mv = memoryview(eth).cast("B")
        n = len(mv)
        # REQ-RX-1 (the SPEC's 34-byte minimum: Ethernet + fixed IPv4 header).
        if n < _MIN_IPV4_FRAME or _U16.unpack_from(mv, 12)[0] != ETHERTYPE_IPV4:
            return "rx_not_udp_ipv4"
        vihl = mv[14]
        ihl = vihl & 0x0F
        frag = _U16.unpack_from(mv, 20)[0]
        if (
            vihl >> 4 != 4
            or ihl < 5
            or mv[23] != IPPROTO_UDP
            or frag & (IP_FLAG_MF | IP_FRAGMENT_OFFSET_MASK)
        ):
            return "rx_not_udp_ipv4"
        # REQ-RX-2
        hl = 4 * ihl
        total = _U16.unpack_from(mv, 16)[0]
        if total < hl + UDP_HEADER_LEN or total > n - ETH_HEADER_LEN:
            return "rx_bad_length"
        u = ETH_HEADER_LEN + hl
        _src_port, dst_port, udp_len, udp_csum = struct.unpack_from(">HHHH", mv, u)
        if udp_len < UDP_HEADER_LEN or udp_len > total - hl:
            return "rx_bad_length"
        # REQ-RX-3
        if dst_port != self.cfg.rx_udp_port:
            return "rx_wrong_port"
        # REQ-RX-4
        if ones_complement_sum(mv[ETH_HEADER_LEN:u]) != 0xFFFF:
            return "rx_bad_ip_checksum"
        # REQ-RX-5
        if udp_csum != 0:
            pseudo = pseudo_header_sum(mv[26:30], mv[30:34], IPPROTO_UDP, udp_len)
            if ones_complement_sum(mv[u : u + udp_len], pseudo) != 0xFFFF:
                return "rx_bad_udp_checksum"
        # REQ-RX-6
        g = mv[u + UDP_HEADER_LEN : u + udp_len]
        if len(g) < GVSP_HEADER_LEN:
            return "rx_not_gvsp"
        status, block_id, fmt_byte, pid_hi, pid_lo = _GVSP.unpack_from(g, 0)
        fmt = fmt_byte & 0x7F
        pid = (pid_hi << 16) | pid_lo
        data = g[GVSP_HEADER_LEN:]
        if status != 0 or fmt_byte & 0x80 or fmt not in (GVSP_LEADER, GVSP_TRAILER, GVSP_PAYLOAD):
            return "rx_not_gvsp"
        if fmt == GVSP_LEADER and (pid != 0 or len(data) < GVSP_IMAGE_LEADER_LEN):
            return "rx_not_gvsp"
        if fmt == GVSP_TRAILER and len(data) < GVSP_IMAGE_TRAILER_LEN:
            return "rx_not_gvsp"
        if fmt == GVSP_PAYLOAD and (pid == 0 or len(data) == 0):
            return "rx_not_gvsp"
        return _Gvsp(block_id, fmt, pid, data)

    def _leader_ok(self, data: memoryview) -> bool:
        """REQ-RX-7 field check (the first u16, the timestamp are not checked)."""
        ptype, _ts_hi, _ts_lo, pix, sx, sy, ox, oy, px, py = _LEADER_FIELDS.unpack_from(data, 2)
        return (
            ptype == GVSP_PAYLOAD_TYPE_IMAGE
            and pix == PIXEL_FORMAT_BAYER_RG8
            and sx == self.cfg.width
            and sy == self.cfg.height
            and ox == oy == px == py == 0
        )

    def _close(self, trailer: bool) -> RxFrame:
        """REQ-RX-12/13: close the open block and deliver its frame."""
        blk = self._block
        assert blk is not None
        self._block = None
        if not trailer:
            self._count("rx_missing_trailer")
            blk.flags |= NO_TRAILER
        if blk.wr < self.frame_bytes:
            blk.flags |= MISSING_DATA
            if trailer:
                self._count("rx_truncated")
                blk.flags |= TRUNCATED
        self._count("rx_frames")
        if blk.flags:
            self._count("rx_frames_flagged")
        frame = RxFrame(
            frame_count=self._delivered & 0xFFFF,
            block_id=blk.block_id,
            flags=blk.flags,
            bayer=blk.buf.reshape(self.cfg.height, self.cfg.width),
        )
        self._delivered += 1
        return frame

    def _payload(self, blk: _Block, pkt: _Gvsp) -> None:
        """REQ-RX-9..11 for a payload packet of the open block."""
        i, n = pkt.packet_id, len(pkt.data)
        if i <= blk.last_id:
            self._count("rx_packet_id_dup")
            blk.flags |= DUPLICATE
            return
        if i > blk.last_id + 1:
            self._count("rx_packet_id_gap")
            blk.flags |= MISSING_DATA
        if blk.slot is None:
            blk.slot = min(n, self.cfg.rx_max_payload)
        p = blk.slot
        o = (i - 1) * p
        if min(o, self.frame_bytes) > blk.wr:
            blk.flags |= MISSING_DATA  # bytes [wr, o) stay 0x00
        take = min(n, p, self.frame_bytes - o) if o < self.frame_bytes else 0
        if take:
            blk.buf[o : o + take] = np.frombuffer(pkt.data, dtype=np.uint8, count=take)
        if n > p or o + n > self.frame_bytes:
            self._count("rx_oversize")
            blk.flags |= OVERSIZE
        blk.wr = max(blk.wr, o + take)
        blk.last_id = i

    # --- public --------------------------------------------------------------

    def feed(self, eth: bytes | bytearray | memoryview, mac_error: bool = False) -> list[RxFrame]:
        """Present one Ethernet frame (no FCS); the frames it completes.

        ``mac_error`` is the MAC's bad-frame flag (FCS or symbol error): the
        frame is counted and dropped before any other check (REQ-RX-16).
        """
        self._count("rx_packets")
        if mac_error:
            self._count("rx_mac_error")
            return []
        pkt = self._classify(eth)
        if isinstance(pkt, str):
            self._count(pkt)
            return []
        self._count("rx_accepted")
        blk = self._block
        out: list[RxFrame] = []
        if pkt.fmt == GVSP_LEADER:
            if blk is not None and pkt.block_id == blk.block_id:
                self._count("rx_packet_id_dup")
                blk.flags |= DUPLICATE
                return out
            if blk is not None:
                out.append(self._close(trailer=False))
            if not self._leader_ok(pkt.data):
                self._count("rx_bad_leader")
                return out
            buf = np.zeros(self.frame_bytes, dtype=np.uint8)
            self._block = _Block(block_id=pkt.block_id, buf=buf)
            return out
        if blk is None or pkt.block_id != blk.block_id:
            self._count("rx_no_leader")
            return out
        if pkt.fmt == GVSP_TRAILER:
            out.append(self._close(trailer=True))
        else:
            self._payload(blk, pkt)
        return out

    def finish(self) -> list[RxFrame]:
        """End of the input stream: close an open block as missing its trailer."""
        return [self._close(trailer=False)] if self._block is not None else []

    @property
    def block_open(self) -> bool:
        """Whether a block is open (a frame is being assembled)."""
        return self._block is not None


def receive(frames: Iterable[bytes], cfg: PipelineConfig) -> tuple[list[RxFrame], RxCounters]:
    """Run a whole capture through a fresh receiver, end of stream included."""
    rx = GvspReceiver(cfg)
    out: list[RxFrame] = []
    for eth in frames:
        out.extend(rx.feed(eth))
    out.extend(rx.finish())
    return out, rx.counters


def counters_dict(counters: RxCounters) -> dict[str, int]:
    """The counters as a plain dict, in SPEC order (for status.json)."""
    return {f.name: getattr(counters, f.name) for f in fields(counters)}
