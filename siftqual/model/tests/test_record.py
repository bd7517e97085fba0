"""REQ-REC-1, REQ-REC-2: the 1800-bit keypoint record and its byte/hex form."""

from __future__ import annotations

import numpy as np
import pytest

from siftqual.model.record import (
    RECORD_BITS,
    RECORD_BYTES,
    from_hex,
    pack,
    to_hex,
    unpack,
)

#: REQ-REC-1 table, written out here: field -> (lsb, width).
FIELDS = {
    "x": (1768, 11),
    "y": (1779, 11),
    "octave": (1790, 2),
    "orient": (1792, 5),
    "polarity": (1797, 1),
    "flagged": (1798, 1),
    "second": (1799, 1),
}


def _pack_one(desc=None, x=0, y=0, octave=0, theta_k=0, polarity=0, flagged=0, second=0):
    d = np.zeros((1, 136), np.int64) if desc is None else np.asarray(desc, np.int64)[None]
    return pack(
        d,
        np.array([x]),
        np.array([y]),
        np.array([octave]),
        np.array([theta_k]),
        np.array([polarity]),
        np.array([flagged]),
        np.array([second]),
    )


def _as_int(rec: np.ndarray) -> int:
    return int.from_bytes(bytes(rec), "big")


def test_sizes():
    """REQ-REC-1, REQ-REC-2: 1800 bits = 225 bytes; 136 x 13 = 1768 descriptor bits."""
    assert RECORD_BITS == 1800 and RECORD_BYTES == 225 and 136 * 13 == 1768
    rec = _pack_one()
    assert rec.shape == (1, 225) and rec.dtype == np.uint8
    assert not rec.any()


@pytest.mark.parametrize("name", list(FIELDS))
def test_field_bit_positions(name):
    """REQ-REC-1: each field alone occupies exactly its bit range (int.from_bytes, big)."""
    pos, width = FIELDS[name]
    arg = "theta_k" if name == "orient" else name
    for b in range(width):
        v = 1 << b
        rec = _pack_one(**{arg: v << 3 if name == "orient" else v})[0]
        assert _as_int(rec) == 1 << (pos + b), (name, b)
    vmax = (1 << width) - 1
    rec = _pack_one(**{arg: (vmax << 3) | 7 if name == "orient" else vmax})[0]
    assert _as_int(rec) == vmax << pos


def test_descriptor_bit_positions():
    """REQ-REC-1: q_j occupies bits 13j+12 .. 13j."""
    rng = np.random.default_rng(0)
    for j in list(range(136)):
        d = np.zeros(136, np.int64)
        v = int(rng.integers(1, 8192))
        d[j] = v
        n = _as_int(_pack_one(desc=d)[0])
        assert n == v << (13 * j), j
        assert (n >> (13 * j)) & 0x1FFF == v
    d = np.full(136, 8191)
    assert _as_int(_pack_one(desc=d)[0]) == (1 << 1768) - 1


def test_all_fields_at_once_read_back_from_integer():
    """REQ-REC-1: random records, every field read back from the big integer's bit ranges."""
    rng = np.random.default_rng(1)
    n = 200
    desc = rng.integers(0, 8192, (n, 136))
    desc[0], desc[1] = 0, 8191
    f = {
        "x": rng.integers(0, 2048, n),
        "y": rng.integers(0, 2048, n),
        "octave": rng.integers(0, 4, n),
        "theta_k": rng.integers(0, 256, n),
        "polarity": rng.integers(0, 2, n),
        "flagged": rng.integers(0, 2, n),
        "second": rng.integers(0, 2, n),
    }
    for key, hi in (("x", 2047), ("y", 2047), ("octave", 3), ("theta_k", 255)):
        f[key][0], f[key][1] = 0, hi
    recs = pack(
        desc, f["x"], f["y"], f["octave"], f["theta_k"], f["polarity"], f["flagged"], f["second"]
    )
    for r in range(n):
        v = _as_int(recs[r])
        assert v >> 1799 == f["second"][r]
        for j in range(136):
            assert (v >> (13 * j)) & 0x1FFF == desc[r, j]
        for name, (pos, width) in FIELDS.items():
            want = f["theta_k"][r] >> 3 if name == "orient" else f[name][r]
            assert (v >> pos) & ((1 << width) - 1) == want, name
    # unpack is the inverse
    u = unpack(recs)
    assert len(u) == n
    assert np.array_equal(u.desc, desc)
    for name in ("x", "y", "octave", "polarity", "flagged", "second"):
        assert np.array_equal(getattr(u, name), f[name]), name
    assert np.array_equal(u.orient, f["theta_k"] >> 3)
    # and pack(unpack(.)) gives the same bytes
    again = pack(u.desc, u.x, u.y, u.octave, u.orient << 3, u.polarity, u.flagged, u.second)
    assert np.array_equal(again, recs)


def test_byte_zero_holds_top_bits():
    """REQ-REC-2: byte 0 = bits 1799..1792: second, flagged, polarity, orientation."""
    rec = _pack_one(theta_k=0b10110 << 3, polarity=1, flagged=1)[0]
    assert rec[0] == 0b0111_0110
    assert _pack_one(second=1)[0][0] == 0b1000_0000
    rec = _pack_one(x=1)[0]  # bit 1768 = bit 0 of byte 224 - 1768 // 8 = byte 3
    assert rec[224 - 1768 // 8] == 1 and rec.sum() == 1
    rec = _pack_one(desc=np.eye(136, dtype=np.int64)[0])[0]  # bit 0: last byte
    assert rec[224] == 1 and rec.sum() == 1


def test_orientation_field_is_theta_k_shifted():
    """REQ-REC-1: bits 1796..1792 hold theta_k >> 3 (32 levels)."""
    for tk in range(256):
        rec = _pack_one(theta_k=tk)[0]
        assert (_as_int(rec) >> 1792) & 31 == tk >> 3


def test_hex_is_450_digits_msb_first():
    """REQ-REC-2: hex text is the 225 bytes, most significant first: 450 digits."""
    rng = np.random.default_rng(2)
    recs = pack(
        rng.integers(0, 8192, (5, 136)),
        rng.integers(0, 2048, 5),
        rng.integers(0, 2048, 5),
        rng.integers(0, 4, 5),
        rng.integers(0, 256, 5),
        rng.integers(0, 2, 5),
        rng.integers(0, 2, 5),
    )
    for rec in recs:
        text = to_hex(rec)
        assert len(text) == 450 and text == text.lower()
        assert int(text, 16) == _as_int(rec)
        assert text == format(_as_int(rec), "0450x")
        assert np.array_equal(from_hex(text), rec)
        assert np.array_equal(from_hex(text.upper()), rec)


def test_from_hex_rejects_malformed():
    """REQ-REC-2: a hex record is exactly 450 hex digits."""
    good = "00" * 225
    for bad in ("00" * 224, "00" * 226, good[:-1], "zz" + good[2:]):
        with pytest.raises(ValueError):
            from_hex(bad)


@pytest.mark.parametrize(
    "field,value",
    [
        ("x", 2048),
        ("x", -1),
        ("y", 2048),
        ("y", -1),
        ("octave", 4),
        ("octave", -1),
        ("theta_k", 256),
        ("theta_k", -1),
        ("polarity", 2),
        ("flagged", 2),
        ("flagged", -1),
    ],
)
def test_out_of_range_fields_raise(field, value):
    """REQ-REC-1: a value that does not fit its field is refused, never truncated."""
    with pytest.raises(ValueError):
        _pack_one(**{field: value})


@pytest.mark.parametrize("v", [8192, -1, 65535])
def test_out_of_range_descriptor_raises(v):
    """REQ-REC-1: descriptor values are 13 bits."""
    d = np.zeros(136, np.int64)
    d[17] = v
    with pytest.raises(ValueError):
        _pack_one(desc=d)


def test_bad_shapes_raise():
    """REQ-REC-1, REQ-REC-2: 136 descriptor values per record; 225 bytes per record."""
    with pytest.raises(ValueError):
        pack(np.zeros((1, 135), np.int64), *([np.zeros(1, np.int64)] * 6))
    with pytest.raises(ValueError):
        unpack(np.zeros((1, 224), np.uint8))
    with pytest.raises(ValueError):
        unpack(np.zeros(225, np.uint8))


def test_unpack_empty_batch():
    """REQ-REC-2: zero records (a (0, 225) byte array) unpack to zero records."""
    assert len(unpack(np.zeros((0, 225), np.uint8))) == 0


def test_pack_empty_batch():
    """REQ-REC-1, REQ-KPS-1: a frame with no keypoints packs to a (0, 225) array.

    REQ-KPS-1 makes "SOF, EOF" a legal frame; the pipeline packs every frame's
    detections, so pack must accept N = 0.
    """
    z = np.zeros(0, np.int64)
    recs = pack(np.zeros((0, 136), np.int64), z, z, z, z, z, z)
    assert recs.shape == (0, 225)
    assert len(unpack(recs)) == 0
