"""Reference model of the output transmitter (dut/SPEC.md section 11, REQ-TX-1..8).

:class:`Transmitter` turns each frame's :class:`TxFrame` into Ethernet frames;
:func:`parse_output` is its inverse for the scoreboard: it decodes a packet
stream (the model's or the DUT's) back into per-frame records, matches and
FRAME_END statistics, and refuses anything that breaks REQ-TX-1..8.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np

from siftqual.ground.errors import SiftqualError
from siftqual.net.checksum import ones_complement_sum
from siftqual.net.packets import (
    ETH_HEADER_LEN,
    ETH_MIN_FRAME,
    IP_FLAG_DF,
    IPPROTO_UDP,
    UdpFrame,
    build_udp_frame,
)

from .config import PipelineConfig
from .types import MATCH_COLUMNS, RECORD_BYTES, TxFrame

MAGIC = 0x5351  # "SQ"
VERSION = 1
KEYPOINTS, MATCHES, FRAME_END = 1, 2, 3
TYPE_NAMES = {KEYPOINTS: "KEYPOINTS", MATCHES: "MATCHES", FRAME_END: "FRAME_END"}
HEADER_BYTES = 16
MATCH_BYTES = 16
FRAME_END_BYTES = 16

_HEADER = struct.Struct(">HBBHHHHHH")
_FRAME_END = struct.Struct(">HHHHHHI")
#: Wire layout of one match record (REQ-TX-7), fields in MATCH_COLUMNS order.
MATCH_DTYPE = np.dtype([(name, ">u4" if name == "distance" else ">u2") for name in MATCH_COLUMNS])
_U16_MAX = 0xFFFF


def records_per_packet(tx_max_payload: int, size: int) -> int:
    """REQ-TX-6: records of ``size`` bytes that fit one packet."""
    return (tx_max_payload - HEADER_BYTES) // size


def _sat16(v: int) -> int:
    return min(int(v), _U16_MAX)


def pack_matches(matches: np.ndarray) -> bytes:
    """``(M, 7)`` match rows (MATCH_COLUMNS) as REQ-TX-7 wire records."""
    m = np.asarray(matches, dtype=np.int64).reshape(-1, len(MATCH_COLUMNS))
    limits = np.array([_U16_MAX] * 6 + [0xFFFFFFFF], dtype=np.int64)
    if m.size and ((m < 0).any() or (m > limits).any()):
        raise ValueError("match field out of its u16/u32 range")
    rec = np.empty(m.shape[0], dtype=MATCH_DTYPE)
    for j, name in enumerate(MATCH_COLUMNS):
        rec[name] = m[:, j]
    return rec.tobytes()


def unpack_matches(data: bytes) -> np.ndarray:
    """REQ-TX-7 wire records back to ``(M, 7)`` int64 rows."""
    rec = np.frombuffer(data, dtype=MATCH_DTYPE)
    out = np.empty((rec.shape[0], len(MATCH_COLUMNS)), dtype=np.int64)
    for j, name in enumerate(MATCH_COLUMNS):
        out[:, j] = rec[name]
    return out


class Transmitter:
    """REQ-TX model; keeps the IPv4 identification counter across frames.

    ``packets_sent`` and ``bytes_sent`` (Ethernet frame bytes as sent,
    padding included, no FCS) feed ``tx_packets``/``tx_bytes`` (REQ-STAT-1).
    """

    def __init__(self, cfg: PipelineConfig) -> None:
        self.kp_per_packet = records_per_packet(cfg.tx_max_payload, RECORD_BYTES)
        self.match_per_packet = records_per_packet(cfg.tx_max_payload, MATCH_BYTES)
        if self.kp_per_packet < 1:
            raise SiftqualError(
                f"tx_max_payload {cfg.tx_max_payload} cannot hold one keypoint record "
                f"(needs >= {HEADER_BYTES + RECORD_BYTES})"
            )
        self.cfg = cfg
        self.identification = 0  #: next IPv4 identification (packets sent mod 2**16)
        self.packets_sent = 0
        self.bytes_sent = 0

    def _packet(
        self, frame: TxFrame, ptype: int, seq: int, count: int, first: int, body: bytes
    ) -> bytes:
        hdr = _HEADER.pack(
            MAGIC,
            VERSION,
            ptype,
            frame.frame_count & _U16_MAX,
            frame.block_id & _U16_MAX,
            seq,
            count,
            first,
            frame.flags & _U16_MAX,
        )
        cfg = self.cfg
        eth = build_udp_frame(
            dst_mac=cfg.tx_dst_mac,
            src_mac=cfg.tx_src_mac,
            src_ip=cfg.tx_src_ip,
            dst_ip=cfg.tx_dst_ip,
            src_port=cfg.tx_src_port,
            dst_port=cfg.tx_dst_port,
            payload=hdr + body,
            identification=self.identification,
            udp_checksum_on=False,
        )
        self.identification = (self.identification + 1) & _U16_MAX
        self.packets_sent += 1
        self.bytes_sent += len(eth)
        return eth

    def send(self, frame: TxFrame) -> list[bytes]:
        """REQ-TX-1: KEYPOINTS packets, MATCHES packets, one FRAME_END, in this order."""
        records = np.ascontiguousarray(frame.records, dtype=np.uint8)
        if records.ndim != 2 or records.shape[1] != RECORD_BYTES:
            raise ValueError(f"records must be (N, {RECORD_BYTES}) uint8, got {records.shape}")
        match_bytes = pack_matches(frame.matches)
        n_kp, n_match = records.shape[0], len(match_bytes) // MATCH_BYTES
        out: list[bytes] = []
        for first in range(0, n_kp, self.kp_per_packet):
            chunk = records[first : first + self.kp_per_packet]
            out.append(self._packet(frame, KEYPOINTS, len(out), len(chunk), first, chunk.tobytes()))
        for first in range(0, n_match, self.match_per_packet):
            count = min(self.match_per_packet, n_match - first)
            body = match_bytes[first * MATCH_BYTES : (first + count) * MATCH_BYTES]
            out.append(self._packet(frame, MATCHES, len(out), count, first, body))
        end = _FRAME_END.pack(
            _sat16(frame.kp_in),
            _sat16(frame.kp_suppressed),
            _sat16(frame.kp_over_limit),
            _sat16(n_kp),
            _sat16(n_match),
            _sat16(frame.prev_stored),
            0,
        )
        out.append(self._packet(frame, FRAME_END, len(out), 1, 0, end))
        # The smallest packet (FRAME_END, 74 bytes) exceeds 60, so the REQ-TX-2
        # padding never applies with this payload format; build_udp_frame keeps it.
        return out


@dataclass
class ParsedOutputFrame:
    """One frame's worth of transmitter output, decoded (REQ-TX-5..8)."""

    frame_count: int
    block_id: int
    flags: int
    records: np.ndarray  #: (N, 225) uint8, slot order
    matches: np.ndarray  #: (M, 7) int64, columns MATCH_COLUMNS
    kp_in: int
    kp_suppressed: int
    kp_over_limit: int
    kp_stored: int
    n_matches: int  #: the FRAME_END ``matches`` field
    prev_stored: int
    packets: int  #: Ethernet frames of this frame, FRAME_END included
    identifications: list[int] = field(default_factory=list, repr=False)

    def to_tx_frame(self) -> TxFrame:
        """The equivalent :class:`TxFrame` (statistics as carried: u16-saturated)."""
        return TxFrame(
            frame_count=self.frame_count,
            block_id=self.block_id,
            flags=self.flags,
            records=self.records,
            matches=self.matches,
            kp_in=self.kp_in,
            kp_suppressed=self.kp_suppressed,
            kp_over_limit=self.kp_over_limit,
            prev_stored=self.prev_stored,
        )


@dataclass
class _Open:
    frame_count: int
    block_id: int
    flags: int
    seq: int = 0
    last_type: int = KEYPOINTS
    records: list[bytes] = field(default_factory=list)
    n_records: int = 0
    matches: list[bytes] = field(default_factory=list)
    n_matches: int = 0
    counts: dict[int, list[int]] = field(default_factory=lambda: {KEYPOINTS: [], MATCHES: []})
    idents: list[int] = field(default_factory=list)


def _complaint(k: int) -> Callable[[str], SiftqualError]:
    return lambda msg: SiftqualError(f"output packet {k}: {msg}")


def _check_fill(counts: list[int], per: int | None, what: str) -> None:
    """REQ-TX-6: every packet of a type full but the last."""
    if not counts:
        return
    full = per if per is not None else counts[0]
    if any(c != full for c in counts[:-1]) or counts[-1] > full:
        raise SiftqualError(f"{what} packets not filled in order: counts {counts}")


def parse_output(
    frames: Iterable[bytes],
    cfg: PipelineConfig | None = None,
    first_identification: int | None = 0,
) -> list[ParsedOutputFrame]:
    """Decode and validate transmitter output (REQ-TX-1..8) into frames.

    Checks every packet's Ethernet/IPv4/UDP form (IPv4 checksum, DF, TTL 64,
    UDP checksum 0, lengths, zero padding), the payload header (magic,
    version, type), ``seq`` continuity and type order within a frame, record
    indices, FRAME_END consistency, ``frame_count`` continuity across frames
    and IPv4 identification continuity, starting at ``first_identification``
    (None: from whatever the first packet carries).  With ``cfg`` the
    addresses, ports and REQ-TX-6 packet fill are checked against the
    registers.  Any violation raises :class:`SiftqualError`.
    """
    kp_per = match_per = None
    if cfg is not None:
        kp_per = records_per_packet(cfg.tx_max_payload, RECORD_BYTES)
        match_per = records_per_packet(cfg.tx_max_payload, MATCH_BYTES)
    expect_id = first_identification
    out: list[ParsedOutputFrame] = []
    cur: _Open | None = None
    for k, eth in enumerate(frames):
        bad = _complaint(k)
        try:
            u = UdpFrame.unpack(eth)
        except ValueError as exc:
            raise bad(str(exc)) from None
        ip, udp = u.ip, u.udp
        if ip.ihl != 5 or ip.tos != 0 or ip.ttl != 64 or ip.flags_fragment != IP_FLAG_DF:
            raise bad("IPv4 header is not IHL 5, DSCP/ECN 0, TTL 64, DF (REQ-TX-3)")
        if ip.protocol != IPPROTO_UDP:
            raise bad("not UDP")
        if ones_complement_sum(eth[ETH_HEADER_LEN : ETH_HEADER_LEN + 20]) != 0xFFFF:
            raise bad("bad IPv4 header checksum")
        if len(eth) != max(ETH_MIN_FRAME, ETH_HEADER_LEN + ip.total_length):
            raise bad(f"{len(eth)} bytes but IPv4 total length {ip.total_length} (REQ-TX-2)")
        if any(u.pad):
            raise bad("padding is not zero")
        if udp.length != ip.total_length - 20:
            raise bad("UDP length does not match IPv4 total length")
        if udp.checksum != 0:
            raise bad("UDP checksum is not 0 (REQ-TX-4)")
        if cfg is not None and (
            u.eth.dst != cfg.tx_dst_mac
            or u.eth.src != cfg.tx_src_mac
            or ip.src != cfg.tx_src_ip
            or ip.dst != cfg.tx_dst_ip
            or udp.src_port != cfg.tx_src_port
            or udp.dst_port != cfg.tx_dst_port
        ):
            raise bad("addresses or ports differ from the tx_* registers")
        if expect_id is not None and ip.identification != expect_id:
            raise bad(f"IPv4 identification {ip.identification}, expected {expect_id}")
        expect_id = (ip.identification + 1) & _U16_MAX
        p = u.payload
        if len(p) < HEADER_BYTES:
            raise bad(f"payload of {len(p)} bytes is shorter than the header")
        magic, version, ptype, fcount, bid, seq, count, first, flags = _HEADER.unpack_from(p)
        if magic != MAGIC:
            raise bad(f"bad magic 0x{magic:04x}")
        if version != VERSION:
            raise bad(f"unsupported version {version}")
        if ptype not in TYPE_NAMES:
            raise bad(f"unknown packet type {ptype}")
        if cur is None:
            if seq != 0:
                raise bad(f"frame starts with seq {seq}")
            if out and fcount != (out[-1].frame_count + 1) & _U16_MAX:
                raise bad(f"frame_count {fcount} after {out[-1].frame_count}")
            cur = _Open(fcount, bid, flags)
        elif (fcount, bid, flags) != (cur.frame_count, cur.block_id, cur.flags):
            raise bad("frame_count/block_id/frame_flags change inside a frame")
        elif seq != cur.seq:
            raise bad(f"seq {seq}, expected {cur.seq}")
        if ptype < cur.last_type:
            raise bad(f"{TYPE_NAMES[ptype]} after {TYPE_NAMES[cur.last_type]} (REQ-TX-1)")
        cur.last_type = ptype
        cur.seq = (seq + 1) & _U16_MAX
        cur.idents.append(ip.identification)
        body = p[HEADER_BYTES:]
        if ptype == KEYPOINTS:
            if count < 1 or len(body) != count * RECORD_BYTES or first != cur.n_records:
                raise bad("KEYPOINTS count/first/length inconsistent")
            cur.records.append(body)
            cur.n_records += count
            cur.counts[KEYPOINTS].append(count)
            continue
        if ptype == MATCHES:
            if count < 1 or len(body) != count * MATCH_BYTES or first != cur.n_matches:
                raise bad("MATCHES count/first/length inconsistent")
            cur.matches.append(body)
            cur.n_matches += count
            cur.counts[MATCHES].append(count)
            continue
        if count != 1 or first != 0 or len(body) != FRAME_END_BYTES:
            raise bad("FRAME_END count/first/length not 1/0/16")
        kp_in, kp_sup, kp_over, kp_stored, n_match, prev, reserved = _FRAME_END.unpack(body)
        if reserved != 0:
            raise bad("FRAME_END reserved field not 0")
        if kp_stored != _sat16(cur.n_records) or n_match != _sat16(cur.n_matches):
            raise bad(
                f"FRAME_END says {kp_stored} keypoints/{n_match} matches, "
                f"packets carried {cur.n_records}/{cur.n_matches}"
            )
        try:
            _check_fill(cur.counts[KEYPOINTS], kp_per, "KEYPOINTS")
            _check_fill(cur.counts[MATCHES], match_per, "MATCHES")
        except SiftqualError as exc:
            raise bad(str(exc)) from None
        records = np.frombuffer(b"".join(cur.records), dtype=np.uint8)
        out.append(
            ParsedOutputFrame(
                frame_count=cur.frame_count,
                block_id=cur.block_id,
                flags=cur.flags,
                records=records.reshape(-1, RECORD_BYTES).copy(),
                matches=unpack_matches(b"".join(cur.matches)),
                kp_in=kp_in,
                kp_suppressed=kp_sup,
                kp_over_limit=kp_over,
                kp_stored=kp_stored,
                n_matches=n_match,
                prev_stored=prev,
                packets=len(cur.idents),
                identifications=cur.idents,
            )
        )
        cur = None
    if cur is not None:
        raise SiftqualError(f"output ends inside frame {cur.frame_count} (no FRAME_END)")
    return out
