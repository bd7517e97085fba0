"""The front end's campaigns: golden run, known outcomes, early decisions, the CLI.

Each known fault is chosen by what the design does, not by trying; the
comments say why it must end as asserted.  RAM faults take their cycles
from the golden run's access trace, the fields of a packed state struct
their bits from the netlist (REQ-FI-4, REQ-FI-5).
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

from siftqual.dut.frontend.dv import frontend_harness
from siftqual.fault_injection import faults as faultlib
from siftqual.fault_injection.blocks.frontend_judge import classify, effect
from siftqual.fault_injection.simulator import FaultLine
from siftqual.ground.outcomes import Outcome

from .conftest import FRONTEND, FRONTEND_WORKLOAD, FrontendBuilt

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

CLI = [sys.executable, "-m", "siftqual.cli"]


def campaign(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    r = subprocess.run([*CLI, "campaign", "--quiet", *args], capture_output=True, text=True)
    if check:
        assert r.returncode == 0, r.stderr[-2000:]
    return r


def test_golden_run_is_the_frontend_harness_run(frontend: FrontendBuilt, tmp_path: Path) -> None:
    """The injection harness replays the workload as frontend_tb.cpp does: the same
    frames (metadata, cycles, pixels), counters and cycles (REQ-FI-4: the golden run
    of the same workload)."""
    g = frontend.golden
    assert (g.frames_b, g.frames_f) == (3, 3)
    w = FRONTEND_WORKLOAD
    exe = frontend_harness.build(w.width, w.height)
    ref = frontend_harness.run(exe, FRONTEND.stimulus(w), tmp_path, 10 * g.cycles)
    got = frontend_harness.parse_result(frontend.golden_file.with_suffix(".frames").read_bytes())
    assert ref.total_cycles == got.total_cycles == g.cycles - 1  # edges, counted from 0
    assert ref.counters == got.counters
    assert list(got.counters.values()) == g.registers
    assert got.counters["rx_frames"] == 3 and got.counters["rx_frames_flagged"] == 0
    for a, b in zip(ref.bayer + ref.rgb, got.bayer + got.rgb, strict=True):
        assert (a.frame_count, a.block_id, a.flags, a.sof_cycle, a.eof_cycle) == (
            b.frame_count,
            b.block_id,
            b.flags,
            b.sof_cycle,
            b.eof_cycle,
        )
        assert np.array_equal(a.pixels, b.pixels)


def _line(
    fe: FrontendBuilt, i: int, site: str, word: int, bits: tuple[int, ...], cycle: int
) -> FaultLine:
    return FaultLine(i, fe.index(site), word, bits, cycle)


def test_known_outcomes(frontend: FrontendBuilt, tmp_path: Path) -> None:
    """masked, latent, SDC of RGB pixels, frame lost, metadata, counters, flagged and
    hang, each from a fault whose effect the design fixes (REQ-FI-4, REQ-FI-5, REQ-FI-8)."""
    fe = frontend
    ring, raw = "u_rx.u_ram.mem", "u_bayer.u_raw.mem"
    ring_acc = fe.trace(ring, 100)
    first_read = next(e for e, k in ring_acc if k == "R")
    last_read = max(e for e, k in ring_acc if k == "R")
    # A line-buffer column's write followed by its read, in the middle of the
    # second frame.
    raw_acc = fe.trace(raw, 100)
    pairs = [e for (e, k), (_, k2) in itertools.pairwise(raw_acc) if (k, k2) == ("W", "R")]
    mid = min(pairs, key=lambda e: abs(e - fe.golden.cycles // 2))
    frames = frontend_harness.parse_result(fe.golden_file.with_suffix(".frames").read_bytes())
    push, pop = frames.bayer[0].eof_cycle, frames.rgb[0].eof_cycle  # frame 0's metadata queued
    assert push < pop
    frame2 = (frames.bayer[1].sof_cycle + frames.bayer[1].eof_cycle) // 2
    q = "u_rx.u_block.q"
    cases = [
        # Ring byte 100 right after the receiver has read it out (the pixel is
        # delivered): the next packet's data overwrites it before any read.
        (ring, 100, (3,), first_read, "none", Outcome.MASKED),
        # The same byte after its last read: nothing touches it again.
        (ring, 100, (3,), last_read, "none", Outcome.LATENT),
        # The demosaic's mosaic-row buffer, column 100, just after a row wrote
        # it: bit 15 is that row's pixel, which the window takes as its centre
        # when the next row arrives and (written back) as its north row after
        # that.  RGB and grey of two output rows, three columns, at most six
        # pixels; the receiver's mosaic is intact.
        (raw, 100, (15,), mid, "pixels", Outcome.SDC),
        # The block engine forgets that the second block is open: its further
        # payloads and trailer are dropped as "no leader", the frame is never
        # delivered, the third comes with frame_count 1.
        (q, 0, (fe.bit(q, "open"),), frame2, "frame_lost", Outcome.SDC),
        # The second frame's missing-data flag raised: delivered flagged, as bad.
        (q, 0, (fe.bit(q, "flags"),), frame2, "flagged", Outcome.DETECTED_UNCORRECTABLE),
        # The queued metadata of frame 0, between the receiver's last pixel and
        # the demosaic's: bit 16 is its block_id's bit 0 (block 1 -> 0).
        ("meta_q", 0, (16,), (push + pop) // 2, "metadata", Outcome.SDC),
        # The rx_frames counter (word 15) off by 16 from the start: frames right.
        ("u_rx.u_cnt.cnt_q", 15, (4,), 1000, "counters", Outcome.SDC),
        # The ring's write pointer gains its wrap bit: the ring looks full
        # forever, s_tready stays low after the frame in flight, the capture
        # never ends.
        ("u_rx.wptr_q", 0, (15,), frame2, "hang", Outcome.HANG),
    ]
    lines = [_line(fe, i, s, w, b, c) for i, (s, w, b, c, _, _) in enumerate(cases)]
    res = fe.run(lines, tmp_path)
    for i, (site, _, _, _, eff, outcome) in enumerate(cases):
        r = res[i]
        assert (effect(r).name, classify(r)) == (eff, outcome), (site, r)
    assert res[0].early and res[0].cycles == first_read  # decided from the trace
    assert res[1].early
    px = res[2]
    assert px.px_mosaic == 0 and 1 <= px.px_rgb <= 6 and px.px_grey <= 6
    assert (px.mosaic.silent, px.rgb.silent) == (0, 1) and effect(px).stage == "rgb"
    lost = res[3]
    assert (lost.mosaic.lost, lost.rgb.lost) == (1, 1)
    assert lost.registers[9] > fe.golden.registers[9]  # rx_no_leader counted the drops
    assert res[4].mosaic.flagged == res[4].rgb.flagged == 1
    assert (res[5].mosaic.meta, res[5].rgb.meta) == (0, 1)
    assert res[6].frames_eq and res[6].registers[15] == fe.golden.registers[15] + 16


def test_early_decisions_equal_full_runs(frontend: FrontendBuilt, tmp_path: Path) -> None:
    """Checkpoint and RAM-trace decisions give the outcome and frame-level effect of a
    run to the end (REQ-FI-5)."""
    fe = frontend
    sites = fe.table.sites
    # Uniform draws are mostly the ring (RAM-trace decisions); the flops' end
    # at checkpoints where the state rejoined the golden run's, or run on.
    drawn = faultlib.generate(sites, 16, fe.golden.cycles, 5) + faultlib.generate(
        [s for s in sites if s.kind == "ff"], 24, fe.golden.cycles, 6
    )
    lines = [FaultLine(i, fe.index(f.site), f.word, f.bits, f.cycle) for i, f in enumerate(drawn)]
    fast = fe.run(lines, tmp_path / "fast")
    full = fe.run(lines, tmp_path / "full", converge=False)
    # The packet queue's end-of-stream bits (512 flops) keep a flip until their
    # slot is next written, so about half the flop draws run to the end.
    assert sum(r.early for r in fast.values()) >= 15
    assert sum(r.early and r.cycles % fe.golden.interval == 0 for r in fast.values()) >= 5
    assert len({effect(r).name for r in full.values()}) >= 4
    assert not any(r.early for r in full.values())
    for i in fast:
        assert classify(fast[i]) == classify(full[i]), (drawn[i], fast[i], full[i])
        assert effect(fast[i]) == effect(full[i]), drawn[i]


def _rows(db: Path) -> list[tuple]:
    con = sqlite3.connect(db)
    try:
        return con.execute(
            "SELECT f.site, r.outcome, e.effect FROM faults f JOIN results r ON r.id = f.id"
            " JOIN effects e ON e.id = f.id ORDER BY f.id"
        ).fetchall()
    finally:
        con.close()


def test_small_campaign(frontend: FrontendBuilt, tmp_path: Path) -> None:
    """40 injections end to end: the database, the summary and the report agree, every
    effect maps to its outcome class; a resume has nothing left (REQ-FI-6, REQ-FI-7)."""
    db, summary = tmp_path / "fe.sqlite", tmp_path / "fe-summary.json"
    r = campaign("--block", "frontend", "--n", "40", "--seed", "1", "-j", "2", "--db", str(db))
    r = campaign(
        "--block", "frontend", "--n", "40", "--seed", "1", "--db", str(db), "--resume",
        "--summary", str(summary),
    )  # fmt: skip
    assert "injections in" not in r.stdout and "frame-level effect" in r.stdout
    s = json.loads(summary.read_text())
    st, fe = s["statistics"], s["frontend"]
    assert s["campaign"]["block"] == "frontend" and s["campaign"]["injections_done"] == 40
    assert sum(st["counts"].values()) == 40 == sum(fe["effects"].values())
    assert s["site_table"]["selected_bits"] == frontend.table.total_bits
    want = {
        "pixels": ["sdc"],
        "none": ["latent", "masked"],
        "frame_lost": ["sdc"],
        "metadata": ["sdc"],
        "counters": ["sdc"],
        "flagged": ["detected_uncorrectable"],
        "hang": ["hang"],
    }
    for name, outcomes in fe["outcome_of"].items():
        assert set(outcomes) <= set(want[name]), name
    rows = _rows(db)
    assert len(rows) == 40
    failures = sum(1 for _, o, _ in rows if o in ("sdc", "hang", "crash", "detected_uncorrectable"))
    assert st["failure"]["k"] == failures
    rep = subprocess.run(
        [*CLI, "campaign-report", str(db), "-o", str(tmp_path / "rep")],
        capture_output=True,
        text=True,
    )
    assert rep.returncode == 0, rep.stderr
    c = json.loads((tmp_path / "rep" / "campaigns.json").read_text())["campaigns"][0]
    assert c["label"] == "frontend" and c["statistics"]["counts"] == st["counts"]
    assert c["frontend"]["effects"] == fe["effects"]
    assert "frame-level effects" in (tmp_path / "rep" / "campaigns.md").read_text()


def test_part_and_class_selection(frontend: FrontendBuilt, tmp_path: Path) -> None:
    """--block bayer --sites memory draws only the demosaic's line buffers (REQ-FI-2)."""
    db = tmp_path / "bayer.sqlite"
    campaign("--block", "bayer", "--sites", "memory", "--n", "12", "--seed", "2", "--db", str(db))
    sites = {site for site, _, _ in _rows(db)}
    assert sites and sites <= {"u_bayer.u_raw.mem", "u_bayer.u_row.mem"}
    con = sqlite3.connect(db)
    meta = dict(con.execute("SELECT key, value FROM meta"))
    con.close()
    assert json.loads(meta["block"]) == "bayer" and json.loads(meta["classes"]) == ["memory"]


def test_replay_a_frontend_fault_list(frontend: FrontendBuilt, tmp_path: Path) -> None:
    """A fault list of front-end sites replays with the outcomes its faults must have
    (REQ-FI-2)."""
    first_read = next(e for e, k in frontend.trace("u_rx.u_ram.mem", 7) if k == "R")
    csv = tmp_path / "faults.csv"
    csv.write_text(
        "site,bits,cycle\n"
        f"u_rx.u_ram.mem[7],0,{first_read}\n"  # read out, overwritten next: masked
        "u_rx.wptr_q,15,40000\n"  # the ring looks full for ever: hang
    )
    db = tmp_path / "replay.sqlite"
    campaign("--block", "frontend", "--faults", str(csv), "--db", str(db))
    assert [(o, e) for _, o, e in _rows(db)] == [("masked", "none"), ("hang", "hang")]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--block", "frontend", "--variant", "hardened"], "one variant"),
        (["--block", "frontend", "--sites", "configuration", "--n", "3"], "no fault site"),
        (["--block", "nowhere"], "--block"),
    ],
)
def test_frontend_mistakes_are_one_line_errors(
    frontend: FrontendBuilt, tmp_path: Path, args: list[str], message: str
) -> None:
    """A front-end option that cannot apply: one line on stderr, status 2 (REQ-FI-7)."""
    r = campaign(*args, "--db", str(tmp_path / "x.sqlite"), check=False)
    assert r.returncode == 2
    err = r.stderr.strip().splitlines()
    assert err and message in err[-1] and "Traceback" not in r.stderr
