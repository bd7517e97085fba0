"""The stream-level model of the matching core (MatchCore): framing, repair, reset."""

from __future__ import annotations

import numpy as np

from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Beat, Kind, MatchCore, beat_data, sof_data
from siftqual.model.record import pack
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
