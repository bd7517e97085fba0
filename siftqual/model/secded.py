"""Hsiao SECDED codes of the hardened matching core (dut/SPEC.md REQ-HARD-3).

Bit-exact model of ``dut/prim/rtl/prim_secded_pkg.sv`` (the construction),
``prim_secded_enc`` and ``prim_secded_dec``: a (k + r, k) code whose
codeword is ``check << k | data``; data bit i has the i-th odd-weight column
of weight >= 3 (weight 3 first, then 5, ..., each in increasing numeric
order), check bit b the unit column ``1 << b``.  The core uses (80, 72) for
the 25 lanes of a bank record, (72, 64) for the 2 lanes of a FIFO entry and
(21, 15) for the feature budget's side RAM word (a band and a score).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

#: (data bits, check bits) of the two lane codes of the core.
BANK_LANE = (72, 8)
FIFO_LANE = (64, 8)
BUDGET_LANE = (15, 6)
#: Lanes per stored word: 1800 = 25 x 72, 128 = 2 x 64, 15 = 3 + 12 (one lane).
BANK_LANES = 25
FIFO_LANES = 2
BUDGET_LANES = 1


@cache
def columns(k: int, r: int) -> tuple[int, ...]:
    """The H columns of the k data bits."""
    cols = [v for w in range(3, r + 1, 2) for v in range(1 << r) if v.bit_count() == w]
    if k > len(cols):
        raise ValueError(f"{k} data bits need more than {r} check bits")
    return tuple(cols[:k])


def encode(data: int, k: int = 72, r: int = 8) -> int:
    """The codeword of ``data`` (k bits)."""
    chk = 0
    for i, col in enumerate(columns(k, r)):
        if data >> i & 1:
            chk ^= col
    return chk << k | data


def syndrome(code: int, k: int = 72, r: int = 8) -> int:
    """H times the codeword: 0 for a codeword."""
    data, chk = code & ((1 << k) - 1), code >> k
    return (encode(data, k, r) >> k) ^ chk


@dataclass(frozen=True)
class Decoded:
    """What prim_secded_dec outputs."""

    data: int  #: corrected data bits (uncorrected on a double error)
    code: int  #: corrected codeword (the input on a double error)
    single: bool  #: one bit was wrong and is corrected
    double: bool  #: two or more bits were wrong: detected, not corrected


def decode(code: int, k: int = 72, r: int = 8) -> Decoded:
    """Correct a single error, detect a double one."""
    s = syndrome(code, k, r)
    flip = 0
    if s:
        cols = columns(k, r)
        if s in cols:
            flip = 1 << cols.index(s)
        elif s.bit_count() == 1:
            flip = 1 << (k + s.bit_length() - 1)
    fixed = code ^ flip
    return Decoded(fixed & ((1 << k) - 1), fixed, flip != 0, s != 0 and flip == 0)


def encode_word(word: int, lanes: int, k: int = 72, r: int = 8) -> int:
    """A stored word: ``lanes`` codewords, lane 0 in the low bits."""
    out = 0
    for lane in range(lanes):
        out |= encode(word >> (lane * k) & ((1 << k) - 1), k, r) << (lane * (k + r))
    return out


def decode_word(code: int, lanes: int, k: int = 72, r: int = 8) -> tuple[int, bool, bool]:
    """(corrected word, some lane corrected, some lane uncorrectable)."""
    word, single, double = 0, False, False
    for lane in range(lanes):
        d = decode(code >> (lane * (k + r)) & ((1 << (k + r)) - 1), k, r)
        word |= d.data << (lane * k)
        single |= d.single
        double |= d.double
    return word, single, double
