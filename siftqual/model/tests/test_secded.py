"""The SECDED model (siftqual/model/secded.py) against the code's properties."""

from __future__ import annotations

import random

import pytest

from siftqual.model import secded


@pytest.mark.parametrize(("k", "r"), [secded.BANK_LANE, secded.FIFO_LANE])
def test_columns_distinct_odd(k: int, r: int) -> None:
    """REQ-HARD-3: Hsiao columns: distinct, odd weight >= 3, none a check-bit column."""
    cols = secded.columns(k, r)
    assert len(set(cols)) == k
    assert all(c.bit_count() % 2 == 1 and c.bit_count() >= 3 for c in cols)
    # Minimum total weight: every weight-3 column before any weight-5 one.
    assert sum(c.bit_count() == 3 for c in cols) == min(k, 56)


@pytest.mark.parametrize(("k", "r"), [secded.BANK_LANE, secded.FIFO_LANE])
def test_every_single_error_corrected(k: int, r: int) -> None:
    """REQ-HARD-3: every single-bit error of random codewords is corrected."""
    rng = random.Random(k)
    for _ in range(20):
        data = rng.getrandbits(k)
        code = secded.encode(data, k, r)
        assert secded.decode(code, k, r) == secded.Decoded(data, code, False, False)
        for b in range(k + r):
            d = secded.decode(code ^ (1 << b), k, r)
            assert d == secded.Decoded(data, code, True, False), b


@pytest.mark.parametrize(("k", "r"), [secded.BANK_LANE, secded.FIFO_LANE])
def test_every_double_error_detected(k: int, r: int) -> None:
    """REQ-HARD-3: every pair of bit errors (exhaustive over the lane) is detected, not
    miscorrected: flagged double, data and codeword passed through unchanged."""
    data = random.Random(r * k).getrandbits(k)
    code = secded.encode(data, k, r)
    n = k + r
    for a in range(n):
        for b in range(a + 1, n):
            bad = code ^ (1 << a) ^ (1 << b)
            d = secded.decode(bad, k, r)
            assert d.double and not d.single and d.code == bad, (a, b)


def test_word_lanes() -> None:
    """REQ-HARD-3: a bank record is 25 (80, 72) lanes (2000 bits), a FIFO entry 2 (72, 64)
    lanes; one error per lane is corrected in every lane at once."""
    rng = random.Random(3)
    rec = rng.getrandbits(1800)
    code = secded.encode_word(rec, secded.BANK_LANES)
    assert code < 1 << 2000
    bad = code
    for lane in range(secded.BANK_LANES):
        bad ^= 1 << (lane * 80 + rng.randrange(80))
    assert secded.decode_word(bad, secded.BANK_LANES) == (rec, True, False)
    ent = rng.getrandbits(128)
    code = secded.encode_word(ent, secded.FIFO_LANES, *secded.FIFO_LANE)
    assert code < 1 << 144
    assert secded.decode_word(code ^ 3, secded.FIFO_LANES, *secded.FIFO_LANE)[2]
    assert secded.encode(0) == 0  # unwritten (zero) RAM scrubs clean
