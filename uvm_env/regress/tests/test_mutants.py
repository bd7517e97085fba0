"""RTL mutants fail the regression: what the RTL checks, the regression checks.

Each test copies ``dut/`` into a folder of its own, makes one mutant there and
runs ``siftqual regress --rtl-root`` on one entry of the smoke profile, as
``make qualify`` builds it (so the mutant never touches the tree's RTL or a real
build's cache):

* a parameter-legality check that fires at legal parameters (an elaboration
  ``$fatal``) fails the build, not only warns (``-Werror-USERFATAL``);
* a broken assertion stops the simulation and fails the testcase (``--assert``);
* a handshake that never completes (``eth_udp_tx`` or ``gvsp_rx`` never
  ready) ends the pyuvm flood or fuzz test by the progress watchdog within
  seconds of simulated stall, not at the deadline of its long stimulus
  (nightly: a build of match_top or frontend_top).
"""

from __future__ import annotations

import json
import shutil
import time
from pathlib import Path

import pytest

from siftqual.uvm_env.regress import cli

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

REPO = Path(__file__).resolve().parents[3]


def mutant(tmp_path: Path, rel: str, good: str, bad: str) -> Path:
    """A copy of dut/ in ``tmp_path`` with ``good`` replaced by ``bad`` once in ``rel``."""
    rtl = tmp_path / "dut"
    shutil.copytree(REPO / "dut", rtl, ignore=shutil.ignore_patterns("__pycache__", "dv"))
    path = rtl / rel
    text = path.read_text()
    assert text.count(good) == 1, f"{good!r} is no longer in {rel} once"
    path.write_text(text.replace(good, bad))
    return rtl


def regress(rtl: Path, out: Path, entry: str, testcase: str) -> tuple[int, list[dict]]:
    """One testcase of one entry at seed 1 on ``rtl``: exit status and result rows."""
    rc = cli.main(
        [
            *("--test", entry, "--testcase", testcase, "--seed", "1", "-j", "1"),
            *("--no-rerun", "--rtl-root", str(rtl), "--out", str(out)),
        ]
    )
    return rc, json.loads((out / "summary.json").read_text())["results"]


#: kp_filter mutants: (name, original, mutant, the job's statuses, its log must say one of).
KP_FILTER_MUTANTS = [
    # REQ-SYS-1: the LimitMax check made to reject the legal 64: the elaboration $fatal
    # is an error, and the job an error naming the build.
    (
        "parameter_check",
        "if (LimitMax < 2 || (LimitMax & (LimitMax - 1)) != 0) begin : g_bad_limit",
        "if (LimitMax < 128 || (LimitMax & (LimitMax - 1)) != 0) begin : g_bad_limit",
        ("error",),
        ("%Error-USERFATAL", "is not a power of two"),
    ),
    # REQ-MATCH-3: the legal-state assertion without StIdle fires in the first cycle
    # after reset: the testcase fails and its log names the assertion.
    (
        "assertion",
        "state_q inside {StIdle, StBeat,",
        "state_q inside {StBeat,",
        ("fail", "error"),
        ("State_A", "illegal state"),
    ),
]


@pytest.mark.parametrize(
    "good, bad, statuses, says",
    [m[1:] for m in KP_FILTER_MUTANTS],
    ids=[m[0] for m in KP_FILTER_MUTANTS],
)
def test_a_kp_filter_mutant_fails_the_smoke_entry(
    tmp_path: Path, good: str, bad: str, statuses: tuple[str, ...], says: tuple[str, ...]
) -> None:
    """REQ-SYS-1, REQ-MATCH-3: a broken parameter check fails the build, a broken
    assertion the testcase, on the smoke entry kp_filter as make qualify builds it."""
    rtl = mutant(tmp_path, "match/rtl/match_kp_filter.sv", good, bad)
    rc, rows = regress(rtl, tmp_path / "out", "kp_filter", "suppression_and_limit")
    assert rc == 1
    (row,) = rows
    assert row["status"] in statuses, row
    logs = [Path(row["log"]), *(tmp_path / "out" / "builds").glob("*.log")]
    text = "".join(f.read_text(errors="replace") for f in logs if f.is_file())
    assert any(s in text for s in says), text[-2000:]


#: Handshake mutants: (name, file, original, mutant, entry, testcase).
STALL_MUTANTS = [
    # REQ-TX-1, REQ-KPS-1: eth_udp_tx never ready: match_top's output stalls, its input
    # fills and stops; KeypointFloodTest has 65,569 beats and a deadline of millions of
    # cycles.
    (
        "eth_udp_tx",
        "eth/rtl/eth_udp_tx.sv",
        "assign s_tready_o = int_ready_q && (state_q == StPayload || state_q == StDrop);",
        "assign s_tready_o = 1'b0;",
        "uvm_smoke",
        "KeypointFloodTest",
    ),
    # REQ-RX-18: the receiver never ready: no byte of the fuzzed stream is ever taken.
    (
        "gvsp_rx",
        "rx/rtl/gvsp_rx.sv",
        "assign s_tready_o = in_frame || (ring_ok && desc_ok);",
        "assign s_tready_o = 1'b0;",
        "uvm_frontend_smoke",
        "FrontendFuzzTest",
    ),
]


@pytest.mark.slow  # a build of match_top or frontend_top from the mutated copy (minutes)
@pytest.mark.parametrize(
    "rel, good, bad, entry, testcase",
    [m[1:] for m in STALL_MUTANTS],
    ids=[m[0] for m in STALL_MUTANTS],
)
def test_a_stalled_handshake_ends_by_the_progress_watchdog(
    tmp_path: Path, rel: str, good: str, bad: str, entry: str, testcase: str
) -> None:
    """REQ-TX-1, REQ-KPS-1, REQ-RX-18: a ready that never rises fails the pyuvm test by
    the progress watchdog within a few windows, in seconds of wall time."""
    rtl = mutant(tmp_path, rel, good, bad)
    t0 = time.monotonic()
    rc, rows = regress(rtl, tmp_path / "out", entry, testcase)
    wall = time.monotonic() - t0
    assert rc == 1
    (row,) = rows
    assert row["status"] in ("fail", "error"), row
    text = row["message"] + Path(row["log"]).read_text(errors="replace")
    assert "no progress" in text, row
    assert wall < 600, f"{wall:.0f} s"
