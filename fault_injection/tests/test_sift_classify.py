"""The keypoint core's effects and their outcome classes, on constructed harness results.

No RTL: golden and faulty keypoint streams are built beat by beat (REQ-KPS-1
frames of REQ-REC records) and judged by sift_judge (REQ-FI-4, REQ-FI-6).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from siftqual.fault_injection.blocks.sift import ENGINES, Plugin, SiftWorkload
from siftqual.fault_injection.blocks.sift_judge import (
    EFFECTS,
    EOF,
    KP,
    KP_OVERFLOW,
    SOF,
    classify,
    effect,
    record_key,
)
from siftqual.fault_injection.blocks.sift_results import (
    BEAT,
    SiftRaw,
    layer_stimulus,
    read_beats_file,
)
from siftqual.fault_injection.blocks.sift_results import EOF as EOF_MARK
from siftqual.fault_injection.blocks.sift_results import SOF as SOF_MARK
from siftqual.fault_injection.plugin import choice
from siftqual.ground.blocks import campaign_choices
from siftqual.ground.outcomes import FAILURES, Outcome

STATUS = (5, 1, 0, 0) + (0,) * 8  # dropped per octave, lost, det_overflow


def record(octave: int, x: int, y: int, desc: int = 7, second: int = 0) -> int:
    """A record's data: descriptor value q[0], position, octave, second orientation."""
    return desc | x << 1768 | y << 1779 | octave << 1790 | second << 1799


def beats(*frames: tuple[int, list[tuple[int, int]], int, tuple[int, ...]]) -> np.ndarray:
    """A stream of frames: (SOF data, [(record, score)], EOF flags, counters at EOF)."""
    rows = []
    for sof, recs, eof, status in frames:
        rows.append((SOF, sof, 0, STATUS))
        rows += [(KP, d, s, STATUS) for d, s in recs]
        rows.append((EOF, eof, 0, status))
    out = np.zeros(len(rows), BEAT)
    for n, (kind, data, score, status) in enumerate(rows):
        out[n]["kind"], out[n]["score"], out[n]["cycle"] = kind, score, 100 * n
        out[n]["data"] = np.frombuffer(data.to_bytes(228, "little"), "<u4")
        out[n]["status"] = status
    return out


RECS = [(record(0, 40, 50), 90), (record(0, 40, 50, 9, 1), 90), (record(1, 20, 30), 80)]
GOLDEN = beats((0x100, RECS, KP_OVERFLOW, STATUS), (0x201, RECS[:2], KP_OVERFLOW, STATUS))
FINAL = STATUS


def raw(stream: np.ndarray | None, final: tuple[int, ...] = FINAL, state_eq: bool = True):
    """A finished run that delivered ``stream`` (None: the golden stream)."""
    return SiftRaw(0, "done", 900, stream is None, state_eq, False, stream, final)


def moved(n: int) -> tuple[int, ...]:
    return (STATUS[0] + n, *STATUS[1:])


@pytest.mark.parametrize(
    ("r", "name", "outcome"),
    [
        (SiftRaw(0, "crash:11", 0), "crash", Outcome.CRASH),
        (SiftRaw(0, "exit:2", 0), "crash", Outcome.CRASH),
        (SiftRaw(0, "hang", 99_000), "hang", Outcome.HANG),
        (raw(None), "none", Outcome.MASKED),
        (raw(None, state_eq=False), "none", Outcome.LATENT),
        # The second frame never ends, or is gone, or its SOF names another frame.
        (raw(GOLDEN[:-1]), "stream", Outcome.SDC),
        (raw(GOLDEN[:4]), "stream", Outcome.SDC),
        (
            raw(beats((0x100, RECS, 32, STATUS), (0x301, RECS[:2], 32, STATUS))),
            "stream",
            Outcome.SDC,
        ),
        (raw(np.concatenate([GOLDEN[:5], GOLDEN[2:3], GOLDEN[5:]])), "stream", Outcome.SDC),
        # A descriptor value changed, counters as golden: a silent record.
        (
            raw(
                beats(
                    (0x100, [(record(0, 40, 50, 8), 90), *RECS[1:]], 32, STATUS),
                    (0x201, RECS[:2], 32, STATUS),
                )
            ),
            "records",
            Outcome.SDC,
        ),
        # A record lost with nothing moved.
        (
            raw(beats((0x100, RECS[1:], 32, STATUS), (0x201, RECS[:2], 32, STATUS))),
            "records",
            Outcome.SDC,
        ),
        # The EOF lost its KP_OVERFLOW: the frame claims to be whole.
        (
            raw(beats((0x100, RECS, 0, STATUS), (0x201, RECS[:2], 32, STATUS))),
            "records",
            Outcome.SDC,
        ),
        # A record lost in a frame the golden run flags already, the drop counter
        # moving over it: the consumer sees the flag it always sees, records.
        (
            raw(beats((0x100, RECS[1:], 32, moved(1)), (0x201, RECS[:2], 32, moved(1))), moved(1)),
            "records",
            Outcome.SDC,
        ),
        # Only a counter after the last EOF: an alarm with nothing behind it.
        (
            raw(GOLDEN.copy(), (*STATUS[:4], 1, *STATUS[5:])),
            "flagged",
            Outcome.DETECTED_UNCORRECTABLE,
        ),
    ],
)
def test_effect_and_outcome(r: SiftRaw, name: str, outcome: Outcome) -> None:
    """REQ-FI-4: each keypoint-level effect maps to the outcome class its rule names."""
    e = effect(r, GOLDEN, FINAL)
    assert (e.name, classify(e, r.state_eq)) == (name, outcome)
    assert (classify(e, r.state_eq) in FAILURES) == (name != "none")


def test_a_frame_the_upset_flags_is_detected() -> None:
    """Against a golden run whose frames are whole: a record lost in a frame whose EOF
    gains KP_OVERFLOW is flagged, detected_uncorrectable; a second frame silently
    wrong makes the run records, sdc (REQ-FI-4, REQ-KP-7)."""
    clean = beats((0x100, RECS, 0, STATUS), (0x201, RECS[:2], 0, STATUS))
    one = raw(beats((0x100, RECS[1:], 32, moved(1)), (0x201, RECS[:2], 0, moved(1))), moved(1))
    e = effect(one, clean, FINAL)
    assert (e.name, e.frames, e.flagged, classify(e, True)) == (
        "flagged", 0b1, 0b1, Outcome.DETECTED_UNCORRECTABLE,
    )  # fmt: skip
    two = raw(beats((0x100, RECS[1:], 32, moved(1)), (0x201, RECS[:1], 0, moved(1))), moved(1))
    e = effect(two, clean, FINAL)
    assert (e.name, e.frames, e.flagged, classify(e, True)) == ("records", 0b11, 0b1, Outcome.SDC)


def test_counts_of_lost_extra_changed() -> None:
    """Records are named by octave, position and second orientation: one lost, one gained
    elsewhere, one with another descriptor; frame 1 intact (REQ-REC-1)."""
    got = [(record(0, 40, 50, 8), 90), (record(2, 11, 12), 70), RECS[2]]
    e = effect(raw(beats((0x100, got, 32, STATUS), (0x201, RECS[:2], 32, STATUS))), GOLDEN, FINAL)
    assert (e.name, e.frames, e.flagged, e.golden) == ("records", 0b1, 0, 3)
    assert (e.lost, e.extra, e.changed, e.octaves) == (1, 1, 1, 0b101)
    assert record_key(record(3, 5, 6, second=1)) == (3, 5, 6, 1)
    assert EFFECTS[-1] == "none" and len(set(EFFECTS)) == len(EFFECTS)


def test_harness_lines_and_beats_file(tmp_path: Path) -> None:
    """The result line and the beats file of fi_sift_tb.cpp read back (REQ-FI-3)."""
    stream = GOLDEN[:4]
    with open(tmp_path / "kp-7.bin", "wb") as f:
        f.write(np.uint64(len(stream)).tobytes() + stream.tobytes())
        f.write(np.asarray(moved(2), "<u4").tobytes())
    r = SiftRaw.parse("R 7 done 1234 0 1 0 1", tmp_path)
    assert (r.fault_id, r.cycles, r.out_eq, r.state_eq, r.early) == (7, 1234, False, True, False)
    assert r.beats is not None and (r.beats == stream).all() and r.final == moved(2)
    assert not (tmp_path / "kp-7.bin").exists()  # read once, then removed
    assert SiftRaw.parse("R 3 hang 99").status == "hang"
    assert SiftRaw.parse("R 4 done 10 1 1 1 0").out_eq
    with pytest.raises(Exception, match="malformed"):
        SiftRaw.parse("R 4 done 10 1 1")
    assert read_beats_file is not None


def test_layer_stimulus_orders_beats_by_cycle_then_stream() -> None:
    """The pyramid's streams become per-cycle marks and beats in (cycle, stream) order,
    with each frame's first and last pixel marked (the core's sof_i, eof_i)."""
    s0 = (np.array([10, 11], np.uint64), np.array([3, 5], np.uint32))
    s7 = (np.array([70], np.uint64), np.array([3], np.uint32))
    streams = [s0] + [(np.zeros(0, np.uint64), np.zeros(0, np.uint32))] * 6 + [s7]
    st = layer_stimulus(streams, 8, [0], [6], [], (16, 16), 8)
    assert st.beats.tolist() == [10, 70, 11]
    assert st.marks[3] == 1 | 1 << 7 and st.marks[5] == 1
    assert st.marks[0] == SOF_MARK and st.marks[6] == EOF_MARK and len(st.marks) == 8


def test_registered_as_a_campaign_block() -> None:
    """block.yaml names the plugin: ``--block sift`` is a choice, the build takes the
    campaign's engines and the workload's size (REQ-FI-2)."""
    block, prefix = campaign_choices()["sift"]
    assert (block.name, block.top, prefix) == ("sift", "sift_core", "")
    p, _ = choice("sift")
    assert isinstance(p, Plugin) and p.Workload is SiftWorkload
    params = p.parameters("base", SiftWorkload(), {})
    assert (params["W"], params["H"]) == (224, 224)
    assert tuple(params[f"NE{k}"] for k in range(4)) == ENGINES == (2, 1, 1, 1)


def test_summary_and_printed_table() -> None:
    """The summary's ``sift`` key counts the stored rows; the table prints them."""
    p, _ = choice("sift")
    rows = [
        {"effect": "records", "frames": 0b11, "flagged": 0, "kp_golden": 5, "kp_lost": 1,
         "kp_extra": 0, "kp_changed": 2, "octaves": 0b1, "counters": 0,
         "structure": "sift_reorder_store", "outcome": "sdc"},
        {"effect": "none", "frames": 0, "flagged": 0, "kp_golden": 0, "kp_lost": 0,
         "kp_extra": 0, "kp_changed": 0, "octaves": 0, "counters": 0,
         "structure": "sift_window_rings", "outcome": "masked"},
    ]  # fmt: skip
    s = p.summarise_effects(rows)
    assert s["effects"]["records"] == 1 and s["effects"]["none"] == 1
    assert s["records"] == {"golden": 5, "lost": 1, "extra": 0, "changed": 2}
    assert s["octaves"]["0"] == 1 and s["frames"] == {"median": 2, "max": 2}
    assert s["by_structure"]["sift_reorder_store"] == {"records": 1}
    text = p.format_effects(s)
    assert "keypoint-level effect" in text and "1 lost" in text and "2 changed" in text
