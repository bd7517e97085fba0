"""The stream-level model of the matching core (MatchCore): framing, repair, reset."""

from __future__ import annotations

import numpy as np

from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Beat, Kind, MatchCore, beat_data, eof_data, sof_data
from siftqual.model.record import pack, unpack
from siftqual.model.tx import parse_output

CFG = PipelineConfig(width=128, height=64)


def records(n: int, seed: int = 0, x0: int = 0) -> list[bytes]:
    rng = np.random.default_rng(seed)
    desc = rng.integers(0, 500, (n, 136))
    idx = np.arange(n)
    z = np.zeros(n, np.int64)
    return [bytes(r) for r in pack(desc, x0 + idx * 8, z + 5, z, z, z, z)]


def frame(fc: int, recs: list[bytes]) -> list[Beat]:
    return [Beat.sof(fc, fc + 1), *[Beat.kp(r) for r in recs], Beat.eof()]


def test_well_formed_stream() -> None:
    """REQ-KPS-1: SOF, KP..., EOF per frame; a frame without keypoints is SOF, EOF."""
    core = MatchCore(CFG)
    out = core.feed_all(frame(0, records(3)) + frame(1, []) + frame(2, records(3)))
    frames = parse_output(out)
    assert [f.frame_count for f in frames] == [0, 1, 2]
    assert [f.kp_stored for f in frames] == [3, 0, 3]
    assert core.counters["kp_stream_errors"] == 0 and core.counters["frames_out"] == 3
    # frame 2 is matched against the empty frame 1: no matches
    assert frames[2].matches.shape[0] == 0


def test_malformed_stream_is_repaired_and_counted() -> None:
    """REQ-KPS-2: stray KP/EOF dropped, a SOF closes an open frame, kind 3 dropped; each counts."""
    r = records(4)
    beats = [Beat.kp(r[0]), Beat.eof(), Beat(Kind.RESERVED)]  # three errors, no frame
    beats += [Beat.sof(0, 1), Beat.kp(r[0]), Beat.kp(r[1])]  # frame 0, never closed by EOF
    beats += [Beat.sof(1, 2), Beat.kp(r[0]), Beat(Kind.RESERVED), Beat.eof()]  # closes frame 0
    core = MatchCore(CFG)
    frames = parse_output(core.feed_all(beats))
    assert core.counters["kp_stream_errors"] == 5
    assert [(f.frame_count, f.kp_in) for f in frames] == [(0, 2), (1, 1)]
    assert frames[1].matches.shape[0] == 1 and frames[1].matches[0, 6] == 0


def test_reset_is_a_fresh_core() -> None:
    """REQ-KPS-3: after reset nothing is remembered: no previous bank, identification 0."""
    r = records(3)
    core = MatchCore(CFG)
    core.feed_all(frame(0, r))
    fresh = MatchCore(CFG)  # reset = a new core
    out = fresh.feed_all(frame(0, r))
    assert parse_output(out)[0].matches.shape[0] == 0
    assert out == MatchCore(CFG).feed_all(frame(0, r))


def test_beat_words() -> None:
    """REQ-KPS-1: the SOF data word carries flags, block_id, frame_count; KP the record."""
    assert sof_data(0x1234, 0x5678, 0x9ABC) == 0x1234_5678_9ABC
    rec = records(1)[0]
    assert beat_data(Beat.kp(rec)).to_bytes(225, "big") == rec
    assert beat_data(Beat.eof()) == 0
    # REQ-KPS-4: EOF carries the frame's final flags where SOF has its own
    assert beat_data(Beat.eof(0x8011)) == eof_data(0x8011) == 0x8011
    assert beat_data(Beat.sof(1, 2, 0x8011)) & 0xFFFF == beat_data(Beat.eof(0x8011))


def _flags_stream(sof_flags: int, eof_flags: int, seed: int) -> list[Beat]:
    """Two frames: the first clean, the second with the given SOF and EOF flags."""
    a, b = records(5, seed), records(6, seed + 1, x0=3)
    return [
        *frame(0, a),
        Beat.sof(1, 2, sof_flags),
        *(Beat.kp(r) for r in b),
        Beat.eof(eof_flags),
    ]


def test_late_flags_reach_header_and_records() -> None:
    """REQ-KPS-4: a frame's flags are SOF | EOF: in every header of the frame and in bit
    1798 of every record sent, the bank's records unchanged; the decisions and the
    matches do not depend on them."""
    clean = MatchCore(CFG)
    clean_out = parse_output(clean.feed_all(_flags_stream(0, 0, 3)))
    for sof_flags, eof_flags in ((0, 0x11), (0x4, 0), (0x4, 0x3), (0x1F, 0x1F), (0, 0x8000)):
        core = MatchCore(CFG)
        out = parse_output(core.feed_all(_flags_stream(sof_flags, eof_flags, 3)))
        want = sof_flags | eof_flags
        assert [f.flags for f in out] == [0, want]
        sent = unpack(out[1].records)
        assert (sent.flagged == 1).all() and (unpack(out[0].records).flagged == 0).all()
        # Only bit 1798 differs from the clean run: same slots, matches, counters.
        recs = out[1].records.copy()
        recs[:, 0] &= 0xBF
        assert np.array_equal(recs, clean_out[1].records)
        assert np.array_equal(out[1].matches, clean_out[1].matches)
        assert core.counters == clean.counters
        # The stream's records (the bank's) stay as the detector sent them.
        fr = core.frames[1]
        assert (unpack(fr.inputs).flagged == 0).all()
        assert fr.tx.flags == want


def test_late_flags_of_a_record_already_flagged() -> None:
    """REQ-KPS-4: a record sent with bit 1798 set keeps it, flags or not (an OR)."""
    rec = bytearray(records(1)[0])
    rec[0] |= 0x40
    out = parse_output(MatchCore(CFG).feed_all([Beat.sof(0, 1), Beat.kp(bytes(rec)), Beat.eof()]))
    assert out[0].flags == 0 and unpack(out[0].records).flagged.tolist() == [1]


def test_implicit_close_uses_the_open_frames_sof_flags() -> None:
    """REQ-KPS-2, REQ-KPS-4: a SOF closing an open frame closes it with that frame's SOF
    flags only; the new SOF's flags belong to the new frame."""
    r = records(3)
    beats = [Beat.sof(0, 1, 0x2), *(Beat.kp(x) for x in r), Beat.sof(1, 2, 0x10)]
    beats += [*(Beat.kp(x) for x in r), Beat.eof(0x1)]
    beats += [Beat.sof(2, 3), *(Beat.kp(x) for x in r), Beat.sof(3, 4, 0x8)]
    core = MatchCore(CFG)
    out = parse_output(core.feed_all([*beats, Beat.eof()]))
    assert [f.flags for f in out] == [0x2, 0x11, 0, 0x8]
    assert [unpack(f.records).flagged.tolist() for f in out] == [[1] * 3, [1] * 3, [0] * 3, []]
    assert core.counters["kp_stream_errors"] == 2
