"""The fast transport end to end: match_tb_top's DPI source and sink against MatchCore.

Full-rate streams go through the C queues (no Python per clock); every output
Ethernet frame must equal ``MatchCore(cfg).feed_all(beats)`` byte for byte,
with and without backpressure, and the status counters read through the
register queue must equal ``MatchCore.counters``.  REQ-KPS-1, REQ-MATCH-1..8,
REQ-TX-1..9, REQ-STAT-1, REQ-REG-1, REQ-REG-2.
"""

from __future__ import annotations

import os
from typing import Any

import cocotb
import pytest
from cocotb.triggers import RisingEdge, with_timeout

from siftqual.bench.match import workload
from siftqual.ground.regmap import COUNTER_REGS, REG, config_writes
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Beat, MatchCore
from siftqual.model.tx_fields import first_difference
from siftqual.uvm_env.fastpath.bridge import FastPath, lib

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

LIMIT_MAX, WAYS = 4096, 1
CFG = PipelineConfig(width=2048, height=1088)


async def program(fp: FastPath, cfg: PipelineConfig) -> None:
    for addr, value in config_writes(cfg):
        fp.reg.write(addr, value)


async def counters(fp: FastPath) -> dict[str, int]:
    return {k: await fp.reg.read(REG[r]) for k, r in COUNTER_REGS.items()}


async def stream(fp: FastPath, cfg: PipelineConfig, beats: list[Beat], what: str) -> MatchCore:
    """Program ``cfg``, push every beat at once, collect the model's number of frames."""
    model = MatchCore(cfg, feature_limit_max=LIMIT_MAX)
    expected = model.feed_all(beats)
    await program(fp, cfg)
    fp.src.push(beats)
    got = [await with_timeout(fp.eth.frame(), 200, "ms") for _ in expected]
    await with_timeout(fp.src.drained(), 1, "ms")
    diff = first_difference(expected, got)
    assert diff is None, f"{what}: {diff}"
    assert fp.eth.pending() == 0, f"{what}: {fp.eth.pending()} frames beyond the model's"
    got_c = await counters(fp)
    assert got_c == model.counters, f"{what}: counters {got_c} != model {model.counters}"
    fp.dut._log.info(
        f"{what}: {len(got)} frames equal, counters equal, {fp.cycles()} cycles so far"
    )
    return model


@cocotb.test()
async def bit_exact(dut: Any) -> None:
    """REQ-KPS-1, REQ-MATCH-1..8, REQ-TX-1..8, REQ-STAT-1: three frames of the bench
    workload (every keypoint of frames 1 and 2 matched) through the DPI source and
    sink with no backpressure; bytes and counters equal MatchCore."""
    fp = FastPath(dut)
    await fp.reset()
    assert await fp.reg.read(REG["ID"]) == 0x53510001
    await stream(fp, CFG.replace(feature_limit=120), workload(120, frames=3), "no stall")


@cocotb.test()
async def stall(dut: Any) -> None:
    """REQ-TX-9: the same streams with the sink stalling 45 % and 90 % of the cycles
    (seeded): nothing lost or reordered."""
    fp = FastPath(dut)
    for pct, seed in ((45, 3), (90, 11)):
        await fp.reset()
        fp.eth.set_stall(pct, seed)
        await stream(fp, CFG.replace(feature_limit=60), workload(60, 3, seed=pct), f"{pct} %")


@cocotb.test()
async def registers(dut: Any) -> None:
    """REQ-REG-1, REQ-REG-2, REQ-MATCH-2, REQ-MATCH-3, REQ-TX-6: written registers take
    effect (suppression radius, limit, ratio test, smallest payload), read back as
    held after saturation, and a saturating write counts in CFG_CLAMPED; a change
    queued between frames applies from the next SOF."""
    fp = FastPath(dut)
    await fp.reset()
    # The grid is 4 px apart: radius 5 suppresses every second keypoint of a row.
    cfg = CFG.replace(
        suppress_radius=5, feature_limit=25, ratio_enable=True, ratio_q8=200, tx_max_payload=241
    )
    model = await stream(fp, cfg, workload(70, 2, seed=5), "radius 5, limit 25")
    assert model.counters["kp_suppressed"] > 0 and model.counters["kp_over_limit"] > 0
    assert await fp.reg.read(REG["FEATURE_LIMIT"]) == 25
    assert await fp.reg.read(REG["SUPPRESS_RADIUS"]) == 5
    assert await fp.reg.read(REG["TX_MAX_PAYLOAD"]) == 241
    assert await fp.reg.read(REG["CTRL"]) == 1

    # A saturating write: held value is the bound, counted once.
    await fp.reset()
    fp.reg.write(REG["FEATURE_LIMIT"], 100_000)
    assert await fp.reg.read(REG["FEATURE_LIMIT"]) == LIMIT_MAX
    assert await fp.reg.read(REG["CFG_CLAMPED"]) == 1

    # A write queued after a frame's beats applies from the next frame on.
    await fp.reset()
    first, second = CFG.replace(feature_limit=40), CFG.replace(feature_limit=10)
    beats = workload(40, 2, seed=9)
    half = len(beats) // 2
    model = MatchCore(first, feature_limit_max=LIMIT_MAX)
    expected = model.feed_all(beats[:half])
    await program(fp, first)
    fp.src.push(beats[:half])
    got = [await with_timeout(fp.eth.frame(), 100, "ms") for _ in expected]
    # Frame 2 under the second configuration; the model keeps its transmitter state.
    fp.reg.write(REG["FEATURE_LIMIT"], 10)
    fp.src.push(beats[half:])
    model.cfg = model.matcher.cfg = model.tx.cfg = second
    expected += model.feed_all(beats[half:])
    got += [await with_timeout(fp.eth.frame(), 100, "ms") for _ in expected[len(got) :]]
    assert first_difference(expected, got) is None, first_difference(expected, got)
    assert await fp.reg.read(REG["KP_STORED"]) == 40 + 10


@cocotb.test()
async def reset_mid_frame(dut: Any) -> None:
    """REQ-KPS-3: a reset while a frame is being sent (sink stalling) cuts it; after
    reset the core behaves as new (IPv4 identification, counters, no previous bank),
    so a fresh stream equals a fresh MatchCore."""
    fp = FastPath(dut)
    await fp.reset()
    fp.eth.set_stall(60, 5)
    await program(fp, CFG.replace(feature_limit=50))
    fp.src.push(workload(50, 2, seed=1))
    for _ in range(3):
        await with_timeout(fp.eth.frame(), 100, "ms")
    await fp.reset()
    assert fp.eth.pending() == 0 and fp.src.pending() == 0
    await stream(fp, CFG.replace(feature_limit=30), workload(30, 2, seed=2), "after reset")


@cocotb.test()
async def one_instance(dut: Any) -> None:
    """The ctypes view and the DPI calls share one state: the frames Python pops are
    those the DPI sink closed (the C count equals the tb top's VPI counter), and the
    C side's DPI call count moves with simulated time.  The clock edges are visible."""
    fp = FastPath(dut)
    await fp.reset()
    calls0 = fp.lib.sq_dpi_calls()
    vpi0 = int(dut.frames_done.value)  # counts since time 0, C since the reset's clear
    await stream(fp, CFG.replace(feature_limit=8), workload(8, 2), "instance")
    assert fp.lib.sq_dpi_calls() > calls0
    assert int(fp.lib.sq_eth_frames()) == int(dut.frames_done.value) - vpi0 == 7
    assert lib().sq_instance() == fp.lib.sq_instance()
    # The SV clock's edges stay visible to VPI (for checks that need a cycle).
    c = fp.cycles()
    await with_timeout(RisingEdge(dut.clk_i), 20, "ns")
    assert fp.cycles() == c + 1
    assert os.environ.get("COCOTB_TEST_MODULES", "").endswith("test_fastpath")


def test_fastpath() -> None:
    """pytest wrapper: build match_tb_top (LimitMax 4096, P 1) and run the cocotb tests."""
    from pathlib import Path

    from cocotb_tools.check_results import get_results

    from siftqual.uvm_env.fastpath.build import TB_TOP, build_dir, runner

    r = runner(LIMIT_MAX, WAYS)
    bdir = build_dir(LIMIT_MAX, WAYS)
    results = bdir / "results-test_fastpath.xml"
    results.unlink(missing_ok=True)
    r.test(
        hdl_toplevel=TB_TOP,
        test_module="test_fastpath",
        test_dir=Path(__file__).resolve().parent,
        build_dir=bdir,
        results_xml=str(results),
    )
    n_tests, n_failed = get_results(results)
    assert n_tests == 5 and n_failed == 0, f"{n_failed} of {n_tests} fast-path tests failed"


def test_lint() -> None:
    """Verilator --lint-only -Wall of match_tb_top and the RTL under it: no message but
    the testbench-only waivers of sv/match_tb_top.vlt."""
    from siftqual.ground.toolchain import run_verilator
    from siftqual.uvm_env.fastpath.build import HERE, TB_TOP, sources

    waivers = HERE / "sv" / f"{TB_TOP}.vlt"
    args = ["--lint-only", "-Wall", "--timing", "--top-module", TB_TOP, str(waivers)]
    res = run_verilator([*args, *map(str, sources())])
    assert res.returncode == 0 and "%Warning" not in res.stderr, res.stderr
