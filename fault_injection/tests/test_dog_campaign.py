"""The pyramid's campaigns: golden run, known outcomes, early decisions, the CLI.

Each known fault is chosen by what the design does, not by trying; the
comments say why it must end as asserted.  RAM faults take their cycles from
the golden run's access trace (REQ-FI-4, REQ-FI-5, REQ-FI-9).
"""

from __future__ import annotations

import itertools
import json
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from siftqual.dut.dog.dv.dog_compare import first_mismatch
from siftqual.dut.dog.dv.dog_harness import parse_result
from siftqual.fault_injection import faults as faultlib
from siftqual.fault_injection import simulator
from siftqual.fault_injection.blocks.dog import greys
from siftqual.fault_injection.blocks.dog_judge import classify, effect, keypoint_effect, layer_names
from siftqual.fault_injection.campaign import CampaignSpec, execute, prepare
from siftqual.fault_injection.simulator import FaultLine
from siftqual.ground.outcomes import Outcome
from siftqual.model.pyramid import build_pyramid

from .dog_fixtures import DOG, DOG_WORKLOAD, DogBuilt, dog_built

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

CLI = [sys.executable, "-m", "siftqual.cli"]
RING = "g_oct[0].u_octave.g_layer[1].u_blur.u_vpass.u_ring.g_slot[0].mem"


@pytest.fixture(scope="session")
def dog(tmp_path_factory: pytest.TempPathFactory) -> DogBuilt:
    return dog_built(tmp_path_factory)


def campaign(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    r = subprocess.run(
        [*CLI, "campaign", "--block", "dog", "--quiet", *args], capture_output=True, text=True
    )
    if check:
        assert r.returncode == 0, r.stderr[-2000:]
    return r


@pytest.mark.slow  # two harness builds (2 to 6 min cold): the nightly set
def test_golden_run_is_the_model(dog: DogBuilt, tmp_path: Path) -> None:
    """The injection harness's golden run delivers every layer of every frame as the
    model computes it, and both builds agree on it (REQ-FI-3, REQ-FI-4, REQ-DOG-1..5)."""
    g = dog.golden
    assert g.sofs == [0, 15360, 30720] and g.lasts == [15359, 30719, 46079] and g.errs == []
    assert g.frames_file is not None
    res = parse_result(g.frames_file.read_bytes())
    assert first_mismatch([build_pyramid(x) for x in greys(DOG_WORKLOAD)], res) is None
    assert len(g.checkpoints) == g.cycles // g.interval
    writable = {b.exe: b for b in dog.binaries.values() if b.writable}
    assert writable  # the layer outputs' registers need the second build
    (other,) = writable.values()
    g2 = simulator.run_golden(DOG, other, dog.stimulus, tmp_path / "golden-rw.bin")
    assert (g2.cycles, g2.final_hash) == (g.cycles, g.final_hash)


def _pairs(acc: list[tuple[int, str]], first: str, then: str) -> list[int]:
    return [e for (e, k), (_, k2) in itertools.pairwise(acc) if (k, k2) == (first, then)]


@pytest.mark.slow  # two harness builds (2 to 6 min cold): the nightly set
def test_known_outcomes(dog: DogBuilt, tmp_path: Path) -> None:
    """masked, latent, layer corruption with changed keypoints, a flagged (abandoned)
    frame, a stream error, a single DoG value, and the watchdog, each from a fault
    whose effect the design fixes (REQ-FI-4, REQ-FI-5, REQ-FI-9)."""
    g = dog.golden
    acc = dog.trace(RING, 50)  # column 50 of layer 1's first ring slot in octave 0
    sof1 = g.sofs[1]
    in_frame1 = [e for e in _pairs(acc, "W", "R") if sof1 < e < g.sofs[2]]
    col = dog.index("u_init.u_vpass.col_q")
    row20 = sof1 + 20 * DOG_WORKLOAD.width
    cases = [
        # The word between a row's write and its first read, frame 1: bit 11 of
        # a U8.4 value is 128 grey levels, which every later layer of the
        # octave and the octaves below blur; two keypoints shift.
        (dog.index(RING), 50, (11,), in_frame1[len(in_frame1) // 2], "layers", Outcome.SDC),
        # Right after a read that the ring's next row overwrites: masked from the trace.
        (dog.index(RING), 50, (11,), _pairs(acc, "R", "W")[2], "none", Outcome.MASKED),
        # After its last access: nothing reads it again.
        (dog.index(RING), 50, (11,), max(e for e, _ in acc) + 1, "none", Outcome.LATENT),
        # K_init's column counter 100 -> 36 in row 20 of frame 1: the frame
        # needs 64 more pixels than come, frame 2's s_sof_i abandons it and
        # err_sof_o says so; frame 2 is exact.
        (col, 0, (6,), row20 + 100, "flagged", Outcome.DETECTED_UNCORRECTABLE),
        # 10 -> 74: the frame ends 64 pixels early, silently, its rows shifted.
        (col, 0, (6,), row20 + 10, "stream", Outcome.SDC),
        # Octave 0's D output register: one D[0][0] value, G intact (a site
        # only the writable build reaches).
        (dog.index("g_oct[0].u_octave.m_dog_o"), 0, (12,), sof1 + 5000, "layers", Outcome.SDC),
        # K_init's tail row 96 -> 32 after the last pixel: rows 29..95 again.
        (dog.index("u_init.u_vpass.tv_q"), 0, (6,), g.lasts[2] + 5, "stream", Outcome.SDC),
    ]
    lines = [FaultLine(i, s, w, b, c) for i, (s, w, b, c, _, _) in enumerate(cases)]
    res = dog.run(lines, tmp_path)
    for i, (*_, name, outcome) in enumerate(cases):
        assert (effect(res[i]).name, classify(res[i])) == (name, outcome), (i, res[i])
    bit11 = effect(res[0])
    assert bit11.first_layer == "G[0][1]" and bit11.frames == 0b10 and bit11.octaves == 0b1111
    assert keypoint_effect(res[0], dog.layers).name == "changed"
    assert res[1].early and res[1].cycles == lines[1].cycle  # decided at the fault, no fork
    assert res[2].early and not res[2].state_eq
    flagged = res[3]
    assert flagged.marks == 0b10 and {d.frame for d in flagged.diffs} == {1}
    # A raster prefix of each layer, or nothing of the deepest ones: never a whole frame.
    assert all(d.cut or d.lost for d in flagged.diffs) and any(d.lost for d in flagged.diffs)
    assert keypoint_effect(flagged, dog.layers).name == "unusable"
    assert res[4].marks == 0 and any(d.cut for d in res[4].diffs)
    one = effect(res[5])
    assert (layer_names(one.layers), one.values) == (["D[0][0]"], 1)
    assert keypoint_effect(res[5], dog.layers).name == "same"
    assert res[6].cycles > g.cycles
    # With a watchdog of the golden run plus 5,000 cycles the rerun tail is a hang.
    hang = dog.run([lines[6]], tmp_path, max_cycles=g.cycles + 5000)[6]
    assert (hang.status, classify(hang)) == ("hang", Outcome.HANG)


@pytest.mark.slow  # two harness builds (2 to 6 min cold): the nightly set
def test_early_decisions_equal_full_runs(dog: DogBuilt, tmp_path: Path) -> None:
    """Checkpoint and RAM-trace decisions, and the golden future taken at a converged
    checkpoint after outputs differed, give the outcome, the layer-level and the
    keypoint-level effect of a run to the end (REQ-FI-5, REQ-FI-9)."""
    sites = dog.table.sites
    drawn = faultlib.generate(sites, 8, dog.golden.cycles, 5) + faultlib.generate(
        [s for s in sites if s.kind == "ff"], 6, dog.golden.cycles, 6
    )
    lines = [FaultLine(i, dog.index(f.site), f.word, f.bits, f.cycle) for i, f in enumerate(drawn)]
    fast = dog.run(lines, tmp_path / "fast")
    full = dog.run(lines, tmp_path / "full", converge=False)
    assert sum(r.early for r in fast.values()) >= 8
    # Some runs corrupted layers and still ended early: the golden future.
    assert any(r.early and not r.out_eq for r in fast.values())
    assert not any(r.early for r in full.values())
    assert {effect(r).name for r in full.values()} >= {"none", "layers"}
    for i in fast:
        assert classify(fast[i]) == classify(full[i]), (drawn[i], fast[i], full[i])
        assert effect(fast[i]) == effect(full[i]), drawn[i]
        assert fast[i].diffs == full[i].diffs, drawn[i]
        kf, kl = keypoint_effect(fast[i], dog.layers), keypoint_effect(full[i], dog.layers)
        assert kf == kl, drawn[i]


def _rows(db: Path) -> list[tuple]:
    con = sqlite3.connect(db)
    try:
        return con.execute(
            "SELECT f.site, f.word, f.bits, f.cycle, r.outcome, e.effect, e.first_layer,"
            " e.n_values, e.kp_effect FROM faults f JOIN results r ON r.id = f.id"
            " JOIN effects e ON e.id = f.id ORDER BY f.id"
        ).fetchall()
    finally:
        con.close()


@pytest.mark.slow  # two harness builds (2 to 6 min cold): the nightly set
def test_small_campaign(dog: DogBuilt, tmp_path: Path) -> None:
    """20 injections end to end, twice with one seed (the command with two harness
    processes, then in process with one): the same faults and outcomes; masked and
    corrupting upsets both found; the database, summary and printed tables agree; a
    resume has nothing left (REQ-FI-6, REQ-FI-7, REQ-FI-9)."""
    a, b, summary = tmp_path / "a.sqlite", tmp_path / "b.sqlite", tmp_path / "a.json"
    r = campaign("--n", "20", "--seed", "4", "-j", "2", "--db", str(a), "--summary", str(summary))
    assert "layer-level effect" in r.stdout and "keypoints (corrupting)" in r.stdout
    p = prepare(CampaignSpec(block="dog", n=20, seed=4), b, resume=False)
    assert execute(p, jobs=1) == 20
    p.store.close()
    rows = _rows(a)
    assert len(rows) == 20 and rows == _rows(b)
    outcomes = {row[4] for row in rows}
    assert "masked" in outcomes and "sdc" in outcomes
    resumed = prepare(CampaignSpec(block="dog", n=20, seed=4), a, resume=True)
    assert len(resumed.faults) == 20 and execute(resumed, jobs=2) == 0
    resumed.store.close()
    s = json.loads(summary.read_text())
    st, d = s["statistics"], s["dog"]
    assert s["campaign"]["block"] == "dog" and s["campaign"]["injections_done"] == 20
    workload = {"photo": "astronaut", "frames": 3, "width": 160, "height": 96}
    assert s["campaign"]["workload"] == workload
    assert sum(st["counts"].values()) == 20 == sum(d["effects"].values())
    assert s["site_table"]["selected_bits"] == dog.table.total_bits
    assert s["throughput"]["injections"] == 20 and st["avf"]
    want = {
        "layers": ["sdc"],
        "stream": ["sdc"],
        "flagged": ["detected_uncorrectable"],
        "none": ["latent", "masked"],
        "hang": ["hang"],
    }
    for name, outs in d["outcome_of"].items():
        assert set(outs) <= set(want[name]), name
    corrupting = sum(d["effects"][e] for e in ("layers", "stream", "flagged"))
    assert sum(d["keypoints"].values()) == corrupting > 0
    assert st["failure"]["k"] == sum(1 for row in rows if row[4] not in ("masked", "latent"))


@pytest.mark.slow  # two harness builds (2 to 6 min cold): the nightly set
def test_class_selection_and_replay(dog: DogBuilt, tmp_path: Path) -> None:
    """--sites control draws only control flops; a fault list of pyramid sites replays
    with the outcomes its faults must have (REQ-FI-2, REQ-FI-9)."""
    db = tmp_path / "control.sqlite"
    p = prepare(CampaignSpec(block="dog", classes=("control",), n=6, seed=2), db, resume=False)
    assert execute(p, jobs=2) == 6
    p.store.close()
    classes = {dog.table.by_path()[row[0]].site_class for row in _rows(db)}
    assert classes == {"control"}
    acc = dog.trace(RING, 7)
    read_then_write = _pairs(acc, "R", "W")[1]
    csv = tmp_path / "faults.csv"
    csv.write_text(
        "site,bits,cycle\n"
        f"{RING}[7],11,{read_then_write}\n"  # overwritten before its next read: masked
        f"u_init.u_vpass.col_q,6,{dog.golden.sofs[1] + 20 * 160 + 100}\n"  # frame 1 abandoned
    )
    rdb = tmp_path / "replay.sqlite"
    campaign("--faults", str(csv), "--db", str(rdb))
    assert [(row[4], row[5]) for row in _rows(rdb)] == [
        ("masked", "none"),
        ("detected_uncorrectable", "flagged"),
    ]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--variant", "hardened"], "one variant"),
        (["--protection", "tmr", "--n", "3"], "no fault site"),
        (["--size", "100x96"], "REQ-SYS-1"),
    ],
)
def test_dog_mistakes_are_one_line_errors(tmp_path: Path, args: list[str], message: str) -> None:
    """A pyramid option that cannot apply: one line on stderr, status 2 (REQ-FI-7)."""
    r = campaign(*args, "--db", str(tmp_path / "x.sqlite"), check=False)
    assert r.returncode == 2
    err = r.stderr.strip().splitlines()
    assert err and message in err[-1] and "Traceback" not in r.stderr


@pytest.mark.slow
def test_dask_local_cluster_equals_local_run(dog: DogBuilt, tmp_path: Path) -> None:
    """The same seed on a Dask LocalCluster gives the local run's faults, outcomes and
    effects (REQ-FI-7, REQ-FI-9); slow: the cluster takes some 20 s to start."""
    local, remote = tmp_path / "local.sqlite", tmp_path / "dask.sqlite"
    campaign("--n", "12", "--seed", "6", "-j", "2", "--db", str(local))
    campaign("--n", "12", "--seed", "6", "-j", "2", "--dask", "local", "--db", str(remote))
    assert len(_rows(local)) == 12 and _rows(local) == _rows(remote)
