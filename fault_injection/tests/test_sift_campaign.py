"""The keypoint core's campaigns: golden run against the model, known outcomes, the CLI.

Each known fault is chosen by what the design does, not by trying; the
comments say why it must end as asserted.  Ring faults take their cycles
from the golden run's access trace, reorder-store faults from the order the
store is read in (REQ-FI-4, REQ-FI-5).
"""

from __future__ import annotations

import itertools
import json
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from siftqual.fault_injection.blocks.dog import greys
from siftqual.fault_injection.blocks.sift import ENGINES
from siftqual.fault_injection.blocks.sift_judge import EOF, KP, KP_OVERFLOW, SOF, classify, effect
from siftqual.fault_injection.blocks.sift_results import beat_data
from siftqual.fault_injection.simulator import FaultLine
from siftqual.ground.outcomes import Outcome
from siftqual.model.keypoint_stream import keypoint_stream
from siftqual.model.match_core import sof_data

from .sift_fixtures import SIFT_WORKLOAD, SiftBuilt, sift_built

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

CLI = [sys.executable, "-m", "siftqual.cli"]
RING = "g_oct[0].u_octave.g_win[1].u_win.u_ring.g_slot[0].mem"


@pytest.fixture(scope="session")
def sift(tmp_path_factory: pytest.TempPathFactory) -> SiftBuilt:
    return sift_built(tmp_path_factory)


def model_stream() -> tuple[list[tuple[int, int, int]], list[int]]:
    """The model's keypoint stream of the workload: (kind, data, score) beats, and the
    keypoints the credit rule dropped per octave over every frame."""
    w = SIFT_WORKLOAD
    contrast = w.config().contrast_threshold
    out: list[tuple[int, int, int]] = []
    dropped = [0] * 4
    for n, g in enumerate(greys(w)):
        ks = keypoint_stream(g, contrast, w.width, w.height, ENGINES)
        out.append((SOF, sof_data(n, n + 1, 0, w.height), 0))
        recs = zip(ks.records, ks.det.score.tolist(), strict=True)
        out += [(KP, int.from_bytes(bytes(r), "big"), int(s)) for r, s in recs]
        out.append((EOF, KP_OVERFLOW if sum(ks.dropped) else 0, 0))
        dropped = [a + b for a, b in zip(dropped, ks.dropped, strict=True)]
    return out, dropped


@pytest.mark.slow  # the pyramid's and the core's harness builds (about 10 min cold)
def test_golden_run_is_the_model(sift: SiftBuilt) -> None:
    """The harness's golden run gives every beat of the model's keypoint stream of the
    workload, bit for bit, and the model's drops in the counters; every octave has
    records (REQ-FI-3, REQ-KP-1..7, REQ-ORI, REQ-DESC, REQ-REC-1, REQ-KPS-1)."""
    g = sift.golden
    got = [(int(b["kind"]), beat_data(b), int(b["score"])) for b in g.beats]
    want, dropped = model_stream()
    assert len(got) == len(want)
    for n, (a, b) in enumerate(zip(got, want, strict=True)):
        assert a == b, f"beat {n}: kind {a[0]}/{b[0]}"
    assert g.status == (*dropped, 0, 0, 0, 0, 0, 0, 0, 0)
    octaves = {d >> 1790 & 3 for k, d, _ in got if k == KP}
    assert octaves == {0, 1, 2, 3}
    assert len(g.checkpoints) == g.cycles // g.interval


def _pairs(acc: list[tuple[int, str]], first: str, then: str) -> list[int]:
    return [e for (e, k), (_, k2) in itertools.pairwise(acc) if (k, k2) == (first, then)]


def _second_orientation(sift: SiftBuilt, octave: int) -> tuple[int, int]:
    """(store word, cycle) of frame 0's first second-orientation record of ``octave``
    that leaves right after its first record.  The store takes the first record into
    its head and keeps the second in its entry {seq, 1} until the first leaves, then
    reads it (sift_reorder.sv); seq counts the octave's posted keypoints from reset.
    An octave-1 record waits thousands of cycles for octave 0's bound (the merger),
    its second long written: struck 20 cycles before the first record's beat, the
    entry is read after the flip."""
    beats = sift.golden.beats
    end = int(np.flatnonzero(beats["kind"] == EOF)[0])
    seq = 0
    for n in range(1, end):
        d = beat_data(beats[n])
        if d >> 1790 & 3 != octave:
            continue
        if d >> 1799 & 1:
            prev = beats[n - 1]
            same = beat_data(prev) >> 1768 & 0x3FFFFF == d >> 1768 & 0x3FFFFF
            if same and int(beats[n]["cycle"]) - int(prev["cycle"]) <= 2:
                return 2 * (seq - 1) + 1, int(prev["cycle"]) - 20
        else:
            seq += 1
    raise AssertionError(f"no second orientation in octave {octave} of frame 0")


@pytest.mark.slow  # the pyramid's and the core's harness builds (about 10 min cold)
def test_known_outcomes(sift: SiftBuilt, tmp_path: Path) -> None:
    """A reorder-store record struck before its read changes one record; a ring word
    struck after its read and before its overwrite is masked, one after its last access
    latent; a credit-counter bit and a drop counter bit are flagged (REQ-FI-4, REQ-FI-5)."""
    acc = sift.trace(RING, 30)
    word, cycle = _second_orientation(sift, 1)
    store = sift.index("g_oct[1].u_octave.u_results.mem")
    dropped = sift.index("g_oct[0].u_octave.dropped_o")
    mid = sift.golden.cycles // 2
    cases = [
        (store, word, (0,), cycle, "records", Outcome.SDC),
        (sift.index(RING), 30, (11,), _pairs(acc, "R", "W")[3], "none", Outcome.MASKED),
        (sift.index(RING), 30, (11,), max(e for e, _ in acc) + 1, "none", Outcome.LATENT),
        # Bit 20 of octave 0's drop counter: a count no frame made, the counter the
        # consumer reads says so.
        (dropped, 0, (20,), mid, "flagged", Outcome.DETECTED_UNCORRECTABLE),
    ]
    lines = [FaultLine(i, s, w, b, c) for i, (s, w, b, c, _, _) in enumerate(cases)]
    res = sift.run(lines, tmp_path)
    for i, (*_, name, outcome) in enumerate(cases):
        e = effect(res[i], sift.golden.beats, sift.golden.status)
        assert (e.name, classify(e, res[i].state_eq)) == (name, outcome), (i, res[i], e)
    rec = effect(res[0], sift.golden.beats, sift.golden.status)
    assert (rec.frames, rec.lost, rec.extra, rec.changed, rec.octaves) == (1, 0, 0, 1, 0b10)
    assert res[1].early and res[1].cycles == lines[1].cycle  # decided at the fault, no fork
    assert res[2].early and not res[2].state_eq


def _rows(db: Path) -> list[tuple]:
    con = sqlite3.connect(db)
    try:
        return con.execute(
            "SELECT f.site, f.word, f.bits, f.cycle, r.outcome, e.effect, e.kp_lost,"
            " e.kp_changed FROM faults f JOIN results r ON r.id = f.id"
            " JOIN effects e ON e.id = f.id ORDER BY f.id"
        ).fetchall()
    finally:
        con.close()


@pytest.mark.slow  # the pyramid's and the core's harness builds (about 10 min cold)
def test_small_campaign(sift: SiftBuilt, tmp_path: Path) -> None:
    """A seeded campaign of the descriptor class end to end through the command line:
    every row has its effect, the summary's ``sift`` key counts them, the printed table
    names them, a resume has nothing left (REQ-FI-6, REQ-FI-7)."""
    db, summary = tmp_path / "s.sqlite", tmp_path / "s.json"
    args = ["campaign", "--block", "sift", "--sites", "descriptor", "--n", "12", "--seed", "3"]
    r = subprocess.run(
        [*CLI, *args, "--db", str(db), "--summary", str(summary)], capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert "keypoint-level effect" in r.stdout
    rows = _rows(db)
    assert len(rows) == 12
    classes = {sift.table.by_path()[row[0]].site_class for row in rows}
    assert classes == {"descriptor"}
    s = json.loads(summary.read_text())
    d = s["sift"]
    assert s["campaign"]["block"] == "sift" and sum(d["effects"].values()) == 12
    for name, outs in d["outcome_of"].items():
        want = {"none": {"masked", "latent"}, "records": {"sdc"}, "stream": {"sdc"}}
        want.update(flagged={"detected_uncorrectable"}, hang={"hang"}, crash={"crash"})
        assert set(outs) <= want[name], name
    again = subprocess.run(
        [*CLI, *args, "--db", str(db), "--resume"], capture_output=True, text=True
    )
    assert again.returncode == 0 and len(_rows(db)) == 12
