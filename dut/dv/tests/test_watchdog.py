"""The simulated-time watchdog fails a hung design's test in seconds of wall clock.

A deliberately broken copy of match_tx (the KEYPOINTS loop bound ``<``
turned into ``<=``, so a job sends empty KEYPOINTS packets for ever) is
written into a build folder of its own (:data:`BROKEN_BUILD`, never the
tree's RTL, never the cache of a real build) and built there, and one cocotb
test of the transmitter runs on it.  The copy is rewritten only when it
changes, so a second run reuses the build like any cached one.
Without the watchdog the test would wait for the job's end until the
job's wall-clock timeout; with it the test fails, by the watchdog, quickly.
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest
from cocotb_tools.check_results import get_results

from siftqual.dut.dv import watchdog
from siftqual.ground import sources as manifest
from siftqual.ground.cocotb_build import build_and_test
from siftqual.ground.paths import REPO_ROOT

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

TX_DV = REPO_ROOT / "dut" / "match" / "dv"
#: The loop bound of the KEYPOINTS packets in match_tx's packet plan.
GOOD = "kp_next < (CntW + 1)'(n_rec_q)"
BROKEN = "kp_next <= (CntW + 1)'(n_rec_q)"
#: The broken copy and its build (an output folder, like every build).
BROKEN_BUILD = REPO_ROOT / "build" / "sim" / "match_tx-broken-loop"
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
    broken = text.replace(GOOD, BROKEN)
    if not copy.exists() or copy.read_text() != broken:  # rewriting would force a rebuild
        copy.write_text(broken)
    return [copy if s == tx else s for s in srcs]


def test_a_looping_transmitter_fails_by_the_watchdog() -> None:
    """REQ-TX-1: an RTL change that makes the transmitter loop fails its test by the
    watchdog (a bound scaled to the frame's bytes), well inside the wall-clock budget."""
    t0 = time.monotonic()
    # The runner exits when a test failed: here that is the expected outcome.
    with pytest.raises(SystemExit):
        build_and_test(
            "match_tx",
            broken_sources(BROKEN_BUILD / "rtl"),
            "test_match_tx",
            TX_DV,
            testcase="empty_frame",
            seed=1,
            results_name="results.xml",
            build_dir=BROKEN_BUILD,
        )
    elapsed = time.monotonic() - t0
    xml = BROKEN_BUILD / "results.xml"
    assert get_results(xml) == (1, 1)
    text = xml.read_text()
    assert "WatchdogExpired" in text and "watchdog of empty_frame" in text, text
    # The bound is the frame's: 74 bytes, so a few thousand cycles, not the setup bound.
    cycle = int(re.search(r"not complete at cycle (\d+)", text).group(1))
    assert cycle < watchdog.SETUP_CYCLES, text
    assert elapsed < WALL_S, f"{elapsed:.0f} s to fail by the watchdog"
