"""The matching core as one block: keypoint beats in, Ethernet frames out.

This is the predictor of ``match_top`` (dut/match): REQ-KPS-1..3 framing and
its error repair around the matcher (REQ-MATCH) and the transmitter
(REQ-TX), the frame's flags taken from SOF and EOF (REQ-KPS-4), with the
REQ-STAT counters the core's registers expose (REQ-REG-1).  It works on
decoded records, so a stream read from ``keypoints.jsonl`` or produced by a
test feeds it directly.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from .config import FEATURE_LIMIT_MAX, PipelineConfig
from .constants import SCORE_BITS
from .matcher import OVER_LIMIT, SUPPRESSED, Matcher
from .record import RECORD_BYTES, mark_flagged, unpack
from .tx import Transmitter
from .types import TxFrame

_U32 = (1 << 32) - 1

#: Status counters of the matching core, register order of REQ-REG-1.
CORE_COUNTERS = (
    "kp_in",
    "kp_suppressed",
    "kp_over_limit",
    "kp_stored",
    "matches_out",
    "frames_out",
    "tx_packets",
    "tx_bytes",
    "kp_stream_errors",
    "stat_cfg_clamped",
)


#: Hardened-variant status counters (REQ-HARD-7, registers 0x6C..0x74): the
#: model has no upsets, so it predicts 0 for them in every variant.
#: SCRUB_PASSES (0x78) depends on idle-cycle timing and is not predicted.
HARDENED_COUNTERS = ("ecc_corrected", "ecc_uncorrectable", "tmr_mismatch")


class Kind(IntEnum):
    """Beat kinds of the keypoint stream (REQ-KPS-1, REQ-KPS-2)."""

    KP = 0
    SOF = 1
    EOF = 2
    RESERVED = 3


@dataclass(frozen=True)
class Beat:
    """One beat: a record for KP, frame metadata for SOF, the late flags for EOF."""

    kind: Kind
    record: bytes = b""  #: 225 bytes, MSB first (REQ-REC-2), KP only
    score: int = 0  #: |v| (12 bits), KP only
    frame_count: int = 0  #: SOF only
    block_id: int = 0  #: SOF only
    flags: int = 0  #: SOF: the flags known at the frame's start; EOF: its final flags
    rows: int = 0  #: the frame's rows H (12 bits; 0: one band), SOF only

    @staticmethod
    def sof(frame_count: int, block_id: int, flags: int = 0, rows: int = 0) -> Beat:
        return Beat(Kind.SOF, frame_count=frame_count, block_id=block_id, flags=flags, rows=rows)

    @staticmethod
    def kp(record: bytes | np.ndarray, score: int = 0) -> Beat:
        rec = bytes(np.asarray(record, dtype=np.uint8)) if not isinstance(record, bytes) else record
        if len(rec) != RECORD_BYTES:
            raise ValueError(f"a record is {RECORD_BYTES} bytes, got {len(rec)}")
        if not 0 <= score < 1 << SCORE_BITS:
            raise ValueError(f"a score is {SCORE_BITS} bits, got {score}")
        return Beat(Kind.KP, record=rec, score=int(score))

    @staticmethod
    def eof(flags: int = 0) -> Beat:
        return Beat(Kind.EOF, flags=flags)


@dataclass
class CoreFrame:
    """What the core did with one frame."""

    tx: TxFrame
    packets: list[bytes]
    fate: np.ndarray
    d1: np.ndarray
    j1: np.ndarray
    d2: np.ndarray
    admitted: list[tuple[int, int]]  #: (beat index in the frame, slot) per bank write
    inputs: np.ndarray  #: (N, 225) the records of the frame's KP beats, in order
    #: (S, 225) the bank's records at EOF in slot order, as the detector sent them
    #: (tx.records are these as sent: bit 1798 OR-ed with the flags, REQ-KPS-4)
    stored: np.ndarray
    sof_flags: int = 0  #: the frame's SOF flags
    eof_flags: int = 0  #: its EOF's (0 when a SOF closed it, REQ-KPS-2); tx.flags is the OR


@dataclass
class _Open:
    frame_count: int
    block_id: int
    flags: int  #: the SOF's
    rows: int
    records: list[bytes] = field(default_factory=list)
    scores: list[int] = field(default_factory=list)


class MatchCore:
    """Reference model of ``match_top``; call :meth:`feed` per beat."""

    def __init__(self, cfg: PipelineConfig, feature_limit_max: int = 4096) -> None:
        requested = cfg.feature_limit
        cfg, clamped = cfg.clamped()
        if cfg.feature_limit > feature_limit_max:
            # One saturated write counts once, whichever bound it hit (REQ-REG-1).
            clamped += int(requested <= FEATURE_LIMIT_MAX)
            cfg = cfg.replace(feature_limit=feature_limit_max)
        self.cfg = cfg
        self.matcher = Matcher(cfg)
        self.tx = Transmitter(cfg)
        self.counters = dict.fromkeys(CORE_COUNTERS, 0)
        self.counters["stat_cfg_clamped"] = clamped
        #: REQ-HARD-7 counters: no upsets in the model, always 0.
        self.hardened = dict.fromkeys(HARDENED_COUNTERS, 0)
        self.frames: list[CoreFrame] = []
        self._open: _Open | None = None

    def _count(self, name: str, n: int = 1) -> None:
        self.counters[name] = min(_U32, self.counters[name] + int(n))

    def feed(self, beat: Beat) -> list[bytes]:
        """One beat; returns the Ethernet frames it causes (at EOF)."""
        out: list[bytes] = []
        if beat.kind == Kind.SOF:
            if self._open is not None:  # REQ-KPS-2: a SOF closes the open frame
                self._count("kp_stream_errors")
                out = self._close(0)  # with its SOF's flags: the new SOF's are the new frame's
            self._open = _Open(beat.frame_count, beat.block_id, beat.flags, beat.rows)
        elif beat.kind == Kind.KP and self._open is not None:
            self._open.records.append(beat.record)
            self._open.scores.append(beat.score)
        elif beat.kind == Kind.EOF and self._open is not None:
            out = self._close(beat.flags)
        else:  # KP or EOF outside a frame, or the reserved kind
            self._count("kp_stream_errors")
        return out

    def feed_all(self, beats: list[Beat]) -> list[bytes]:
        """Every beat in order; all output frames."""
        out: list[bytes] = []
        for b in beats:
            out.extend(self.feed(b))
        return out

    def _close(self, eof_flags: int) -> list[bytes]:
        """Close the open frame; its flags are SOF | EOF (REQ-KPS-4), which the
        matcher's decisions never read."""
        fr = self._open
        assert fr is not None
        self._open = None
        flags = (fr.flags | eof_flags) & 0xFFFF
        n = len(fr.records)
        recs = (
            np.frombuffer(b"".join(fr.records), dtype=np.uint8).reshape(n, RECORD_BYTES)
            if n
            else np.zeros((0, RECORD_BYTES), np.uint8)
        )
        dec = unpack(recs)
        score = np.array(fr.scores, np.int64)
        fm = self.matcher.frame(dec.x, dec.y, score, fr.rows, dec.desc, dec.second)
        stored = recs[fm.stored_idx]
        tx = TxFrame(
            frame_count=fr.frame_count,
            block_id=fr.block_id,
            flags=flags,
            records=mark_flagged(stored, flags),
            matches=fm.matches,
            kp_in=n,
            kp_suppressed=int((fm.fate == SUPPRESSED).sum()),
            kp_over_limit=int((fm.fate == OVER_LIMIT).sum()),
            prev_stored=fm.prev_stored,
        )
        packets = self.tx.send(tx)
        self._count("kp_in", n)
        self._count("kp_suppressed", tx.kp_suppressed)
        self._count("kp_over_limit", tx.kp_over_limit)
        self._count("kp_stored", tx.kp_stored)
        self._count("matches_out", tx.matches.shape[0])
        self._count("frames_out")
        self._count("tx_packets", len(packets))
        self._count("tx_bytes", sum(len(p) for p in packets))
        self.frames.append(
            CoreFrame(
                tx,
                packets,
                fm.fate,
                fm.d1,
                fm.j1,
                fm.d2,
                fm.admitted,
                recs,
                stored,
                fr.flags & 0xFFFF,
                eof_flags & 0xFFFF,
            )
        )
        return packets


def sof_data(frame_count: int, block_id: int, flags: int, rows: int = 0) -> int:
    """The 1800-bit data word of a SOF beat in the RTL (dut/match/README.md)."""
    return (
        (flags & 0xFFFF)
        | (block_id & 0xFFFF) << 16
        | (frame_count & 0xFFFF) << 32
        | (rows & 0xFFF) << 48
    )


def eof_data(flags: int) -> int:
    """The 1800-bit data word of an EOF beat in the RTL: the frame's final flags in
    bits 15..0, where SOF has its own (REQ-KPS-4, dut/match/README.md)."""
    return flags & 0xFFFF


def beat_data(beat: Beat) -> int:
    """The 1800-bit ``kp_data_i`` word of a beat as an integer (bit 0 = LSB)."""
    if beat.kind == Kind.KP:
        return int.from_bytes(beat.record, "big")
    if beat.kind == Kind.SOF:
        return sof_data(beat.frame_count, beat.block_id, beat.flags, beat.rows)
    if beat.kind == Kind.EOF:
        return eof_data(beat.flags)
    return 0
