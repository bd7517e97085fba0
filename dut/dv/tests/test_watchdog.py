"""The simulated-time watchdog fails a hung design's test in seconds of wall clock.

A deliberately broken copy of match_tx (the KEYPOINTS loop bound ``<``
turned into ``<=``, so a job sends empty KEYPOINTS packets for ever) is
built from a temporary folder, never from the tree's RTL and never into the
tree's build cache, and one cocotb test of the transmitter runs on it.
Without the watchdog the test would wait for the job's end until the
job's wall-clock timeout; with it the test fails, by the watchdog, quickly.
"""

from __future__ import annotations

import time
from pathlib import Path

from siftqual.ground import sources as manifest
from siftqual.ground.cocotb_build import build_and_test
from siftqual.ground.paths import REPO_ROOT

TX_DV = REPO_ROOT / "dut" / "match" / "dv"
#: The loop bound of the KEYPOINTS packets in match_tx's packet plan.
GOOD = "kp_next < (CntW+1)'(n_rec_q)"
BROKEN = "kp_next <= (CntW+1)'(n_rec_q)"
#: Wall-clock bound of build and run together, seconds (a hang would take the job's 600 s).
WALL_S = 120


def broken_sources(folder: Path) -> list[Path]:
    """match_tx's sources with match_tx.sv replaced by the broken copy in ``folder``."""
    srcs = manifest.sources(manifest.MATCH_TOP)
    tx = next(s for s in srcs if s.name == "match_tx.sv")
    text = tx.read_text()
    assert text.count(GOOD) == 1, f"the loop bound {GOOD!r} is no longer in {tx}"
    folder.mkdir(parents=True, exist_ok=True)
    copy = folder / tx.name
    copy.write_text(text.replace(GOOD, BROKEN))
    return [copy if s == tx else s for s in srcs]


def test_a_looping_transmitter_fails_by_the_watchdog(tmp_path: Path) -> None:
    """REQ-TX-1: an RTL change that makes the transmitter loop fails its test by the
    watchdog (a bound scaled to the frame's bytes), well inside the wall-clock budget."""
    t0 = time.monotonic()
    n, failed = build_and_test(
        "match_tx",
        broken_sources(tmp_path / "rtl"),
        "test_match_tx",
        TX_DV,
        testcase="empty_frame",
        seed=1,
        results_name="results.xml",
        build_dir=tmp_path / "build",
    )
    elapsed = time.monotonic() - t0
    results = (tmp_path / "build" / "results.xml").read_text()
    assert (n, failed) == (1, 1), results
    assert "WatchdogExpired" in results and "watchdog of empty_frame" in results, results
    assert elapsed < WALL_S, f"{elapsed:.0f} s to fail by the watchdog"
