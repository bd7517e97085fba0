"""The 1800-bit keypoint record (REQ-REC-1, REQ-REC-2)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .constants import DESC_BITS, DESC_LEN

RECORD_BITS = 1800
RECORD_BYTES = RECORD_BITS // 8
#: REQ-REC-1 "frame flagged": set by the matcher as a record leaves (REQ-KPS-4).
FLAGGED_BIT = 1798

# Field positions (LSB index, width) after the descriptor bits.
_FIELDS = {
    "x": (1768, 11),
    "y": (1779, 11),
    "octave": (1790, 2),
    "orient": (1792, 5),
    "polarity": (1797, 1),
    "flagged": (FLAGGED_BIT, 1),
    "second": (1799, 1),
}


@dataclass
class Records:
    """Decoded fields of N records."""

    desc: np.ndarray  #: (N, 136) uint16
    x: np.ndarray
    y: np.ndarray
    octave: np.ndarray
    orient: np.ndarray  #: theta_k >> 3
    polarity: np.ndarray
    flagged: np.ndarray
    second: np.ndarray  #: the keypoint's second orientation (REQ-ORI-5)

    def __len__(self) -> int:
        return int(self.desc.shape[0])


def _bits(values: np.ndarray, width: int) -> np.ndarray:
    """(N, width) LSB-first bits of N non-negative integers."""
    v = np.asarray(values, dtype=np.int64)
    return ((v[:, None] >> np.arange(width)) & 1).astype(np.uint8)


def pack(
    desc: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    octave: np.ndarray,
    theta_k: np.ndarray,
    polarity: np.ndarray,
    flagged: np.ndarray,
    second: np.ndarray | None = None,
) -> np.ndarray:
    """(N, 225) uint8 records, most significant byte first (REQ-REC-2).

    ``second`` (default all 0) marks the second orientations (REQ-ORI-5).
    """
    n = desc.shape[0]
    d = np.asarray(desc, dtype=np.int64)
    if d.shape != (n, DESC_LEN) or (d < 0).any() or (d >= 1 << DESC_BITS).any():
        raise ValueError("descriptor values must be (N, 136) and fit 13 bits")
    lsb = np.zeros((n, RECORD_BITS), np.uint8)
    lsb[:, : DESC_LEN * DESC_BITS] = _bits(d.ravel(), DESC_BITS).reshape(n, DESC_LEN * DESC_BITS)
    values = {
        "x": x,
        "y": y,
        "octave": octave,
        "orient": np.asarray(theta_k, dtype=np.int64) >> 3,
        "polarity": polarity,
        "flagged": flagged,
        "second": np.zeros(n, np.int64) if second is None else second,
    }
    for name, (pos, width) in _FIELDS.items():
        v = np.asarray(values[name], dtype=np.int64)
        if (v < 0).any() or (v >= 1 << width).any():
            raise ValueError(f"record field {name} does not fit {width} bits")
        lsb[:, pos : pos + width] = _bits(v, width)
    return np.packbits(lsb[:, ::-1], axis=1)


def unpack(records: np.ndarray) -> Records:
    """Decode (N, 225) uint8 records."""
    rec = np.asarray(records, dtype=np.uint8)
    if rec.ndim != 2 or rec.shape[1] != RECORD_BYTES:
        raise ValueError(f"records must be (N, {RECORD_BYTES}) bytes, got {rec.shape}")
    n = rec.shape[0]
    lsb = np.unpackbits(rec, axis=1)[:, ::-1].astype(np.int64)

    def field(pos: int, width: int) -> np.ndarray:
        return (lsb[:, pos : pos + width] << np.arange(width)).sum(axis=1)

    d = lsb[:, : DESC_LEN * DESC_BITS].reshape(n, DESC_LEN, DESC_BITS)
    desc = (d << np.arange(DESC_BITS)).sum(axis=2).astype(np.uint16)
    return Records(desc=desc, **{name: field(*pw) for name, pw in _FIELDS.items()})


def mark_flagged(records: np.ndarray, flags: int) -> np.ndarray:
    """The records as the transmitter sends them (REQ-KPS-4): a copy with bit 1798
    OR-ed with ``flags != 0``; the records given (the bank's) are left unchanged."""
    out = np.array(records, dtype=np.uint8, copy=True)
    if flags and out.size:
        # Byte 0 holds bits 1799..1792 (REQ-REC-2).
        out[:, 0] |= np.uint8(1 << (FLAGGED_BIT - (RECORD_BITS - 8)))
    return out


def to_hex(record: np.ndarray) -> str:
    """One record as 450 hex digits, most significant first."""
    return bytes(record).hex()


def from_hex(text: str) -> np.ndarray:
    """Inverse of :func:`to_hex`; raises ValueError on a malformed string."""
    raw = bytes.fromhex(text)
    if len(raw) != RECORD_BYTES:
        raise ValueError(f"a record is {RECORD_BYTES} bytes, got {len(raw)}")
    return np.frombuffer(raw, dtype=np.uint8).copy()
