"""Campaigns: killed and resumed, on Dask, replayed, and the CLI's errors (REQ-FI-7)."""

from __future__ import annotations

import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from siftqual.fault_injection.faults import Fault, write_csv

from .conftest import SHAPE_ARGS, Built

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

CLI = [sys.executable, "-m", "siftqual.cli"]


def campaign(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    r = subprocess.run(
        [*CLI, "campaign", *SHAPE_ARGS, "--quiet", *args], capture_output=True, text=True
    )
    if check:
        assert r.returncode == 0, r.stderr[-2000:]
    return r


def outcomes(db: Path) -> dict[int, str]:
    con = sqlite3.connect(db)
    try:
        return dict(con.execute("SELECT id, outcome FROM results"))
    finally:
        con.close()


def count(db: Path) -> int:
    try:
        con = sqlite3.connect(db)
        try:
            return con.execute("SELECT COUNT(*) FROM results").fetchone()[0]
        finally:
            con.close()
    except sqlite3.Error:
        return 0


def test_killed_and_resumed_equals_uninterrupted(base: Built, tmp_path: Path) -> None:
    """A campaign killed half-way and resumed loses nothing, repeats nothing and
    ends with the outcomes of an uninterrupted run of the same seed (REQ-FI-7)."""
    n = 120
    whole = tmp_path / "whole.sqlite"
    campaign("--n", str(n), "--seed", "9", "--db", str(whole), "-j", "2")
    cut = tmp_path / "cut.sqlite"
    p = subprocess.Popen(
        [
            *CLI,
            "campaign",
            *SHAPE_ARGS,
            "--quiet",
            "--n",
            str(n),
            "--seed",
            "9",
            "--db",
            str(cut),
            "-j",
            "1",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.time() + 300
    while count(cut) < n // 4 and p.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait()
    half = count(cut)
    assert 0 < half < n, "killed in the middle"
    r = campaign("--n", str(n), "--seed", "9", "--db", str(cut), "--resume", "-j", "2")
    assert f"{n} injections, {half} done" in r.stderr
    got, want = outcomes(cut), outcomes(whole)
    assert len(got) == n and got == want
    again = campaign("--n", str(n), "--seed", "9", "--db", str(cut), "--resume")
    assert "injections in" not in again.stdout  # nothing left to run
    assert (cut.with_suffix(".json")).is_file()


def test_dask_local_cluster_equals_local_run(base: Built, tmp_path: Path) -> None:
    """The same campaign on a dask.distributed LocalCluster has the same outcomes (REQ-FI-7)."""
    local, dask = tmp_path / "local.sqlite", tmp_path / "dask.sqlite"
    campaign("--n", "40", "--seed", "3", "--db", str(local), "-j", "2")
    campaign("--n", "40", "--seed", "3", "--db", str(dask), "-j", "2", "--dask", "local")
    assert outcomes(dask) == outcomes(local)


def test_dask_jobqueue_cluster_spec_equals_local_run(base: Built, tmp_path: Path) -> None:
    """--dask SPEC.yaml: the campaign's chunks on a dask-jobqueue cluster (its local
    stand-in runs each batch job's script as a process) give the same outcomes."""
    spec = tmp_path / "cluster.yaml"
    spec.write_text("scheduler: jobqueue-local\njobs: 2\nwait: 300\ncluster: {memory: 2GB}\n")
    local, dask = tmp_path / "local.sqlite", tmp_path / "dask.sqlite"
    campaign("--n", "30", "--seed", "4", "--db", str(local), "-j", "2")
    campaign("--n", "30", "--seed", "4", "--db", str(dask), "-j", "2", "--dask", str(spec))
    assert outcomes(dask) == outcomes(local)


def test_replay_a_fault_list(base: Built, tmp_path: Path) -> None:
    """A fault list written outside the project replays with the outcomes its faults
    must have (REQ-FI-2, REQ-FI-4)."""
    ram = next(s for s in base.table.sites if s.structure == "ring_buffer" and s.kind == "mem")
    # The engine's state (the ctrl struct's low 2 bits): idle 0 -> 3, no state.
    state = base.site("u_engine.u_ctrl_reg.g_plain.q_q")
    csv = tmp_path / "faults.csv"
    csv.write_text(
        "site,bits,cycle\n"
        f"{ram.path}[{ram.depth - 1}],5,100\n"  # unused word: latent
        f"{state},0;1,0\n"  # illegal engine state: crash
        f"{ram.path}[0],0,0\n"  # overwritten before read: masked
    )
    db = tmp_path / "replay.sqlite"
    campaign("--faults", str(csv), "--db", str(db))
    assert outcomes(db) == {0: "latent", 1: "crash", 2: "masked"}
    out = tmp_path / "again.csv"
    write_csv(out, [Fault(0, ram.path, 3, (1, 2), 7)], {ram.path: ram.depth})
    assert out.read_text().splitlines()[1] == f"{ram.path}[3],1;2,7"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--faults", "/nonexistent.csv"], "/nonexistent.csv"),
        (["--n", "0"], "--n"),
        (["--margin", "2"], "--margin"),
        (["--sites", "nonsense"], "--sites"),
        (["--variant", "gold"], "--variant"),
        (["--resume", "--db", "/tmp/siftqual-no-such.sqlite"], "no campaign to resume"),
        (["--hang-factor", "0.5"], "hang-factor"),
    ],
)
def test_user_mistakes_are_one_line_errors(args: list[str], message: str) -> None:
    """A bad option or file: one line on stderr, status 2, no traceback (REQ-FI-7)."""
    r = campaign(*args, check=False)
    assert r.returncode == 2
    err = r.stderr.strip().splitlines()
    assert err and message in err[-1] and "Traceback" not in r.stderr


def test_an_existing_campaign_is_not_overwritten(base: Built, tmp_path: Path) -> None:
    """Without --resume a database that holds a campaign is refused (REQ-FI-7)."""
    db = tmp_path / "c.sqlite"
    campaign("--n", "5", "--db", str(db))
    r = campaign("--n", "5", "--db", str(db), check=False)
    assert r.returncode == 2 and "--resume" in r.stderr
    r = campaign("--n", "5", "--db", str(db), "--seed", "2", "--resume", check=False)
    assert r.returncode == 2 and "seed" in r.stderr


def test_list_sites(base: Built) -> None:
    """--list-sites prints every site with its class and protection (REQ-FI-1)."""
    r = campaign("--list-sites")
    lines = r.stdout.splitlines()
    assert lines[-1] == f"{len(base.table.sites)} sites, {base.table.total_bits} bits"
    assert any(line.startswith("g_way[0].u_ram.g_plain.u_ram.mem ") for line in lines)


def test_side_by_side_report(base: Built, hardened: Built, tmp_path: Path) -> None:
    """Base and hardened campaigns in columns; the hardened protected sites show no
    SDC and no uncorrectable error, the base ones do show SDC (REQ-FI-6, REQ-HARD-4)."""
    b, h = tmp_path / "base.sqlite", tmp_path / "hard.sqlite"
    campaign("--n", "60", "--db", str(b), "-j", "2")
    campaign("--variant", "hardened", "--protection", "tmr", "ecc", "--n", "60", "--db", str(h))
    r = subprocess.run(
        [*CLI, "campaign-report", str(b), str(h), "-o", str(tmp_path / "rep")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    import json

    rep = json.loads((tmp_path / "rep" / "campaigns.json").read_text())
    base_c, hard_c = rep["campaigns"]
    assert hard_c["label"] == "hardened (ecc+tmr sites)"
    assert base_c["statistics"]["counts"]["sdc"] > 0
    assert hard_c["zero_claims"]["sdc"]["count"] == 0
    assert hard_c["zero_claims"]["detected_uncorrectable"]["count"] == 0
    assert hard_c["statistics"]["counts"]["detected_corrected"] > 0
    md = (tmp_path / "rep" / "campaigns.md").read_text()
    assert "| sdc |" in md and "FIT (leo)" in md
