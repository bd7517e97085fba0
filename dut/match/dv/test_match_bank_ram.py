"""match_bank_ram: the bank and FIFO storage (REQ-MATCH-1 banks, REQ-REC-1 record width)."""

from __future__ import annotations

import random
from pathlib import Path

import cocotb
import pytest
from cocotb.triggers import RisingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.match.dv import match_dv

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "match_bank_ram"
CYCLES = 600
SRCS = match_dv.sources()
PARAMS = [{"Width": 1800, "Depth": 64}]


@watchdog.test()
async def random_traffic(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-1, REQ-REC-1: random writes and reads against a dict; registered read,
    read-first on a same-address write, rdata held while re is low."""
    p = build.params()
    width, depth = p["Width"], p["Depth"]
    watchdog.expect(watchdog.bound(depth + CYCLES), "fill and random traffic")
    rng = random.Random(7)
    clock.start_clock(dut)
    mem: dict[int, int] = {}
    dut.we_i.value = 0
    dut.re_i.value = 0
    dut.waddr_i.value = 0
    dut.raddr_i.value = 0
    dut.wdata_i.value = 0
    # Fill every address once so every read has a defined answer.
    for a in range(depth):
        v = rng.getrandbits(width)
        dut.we_i.value, dut.waddr_i.value, dut.wdata_i.value = 1, a, v
        mem[a] = v
        await RisingEdge(dut.clk_i)
    dut.we_i.value = 0
    expect: int | None = None
    held = None
    for _ in range(CYCLES):
        we, re = rng.random() < 0.5, rng.random() < 0.6
        wa, ra = rng.randrange(depth), rng.randrange(depth)
        if rng.random() < 0.2:
            wa = ra  # same address: the read returns the old word
        v = rng.getrandbits(width)
        dut.we_i.value, dut.waddr_i.value, dut.wdata_i.value = int(we), wa, v
        dut.re_i.value, dut.raddr_i.value = int(re), ra
        nxt = mem[ra] if re else held
        if we:
            mem[wa] = v
        await RisingEdge(dut.clk_i)
        held = nxt
        expect = held
        if expect is not None:
            # Values settle after the edge; read them one delta later.
            await cocotb.triggers.ReadOnly()
            assert int(dut.rdata_o.value) == expect, "read data differs from the written word"
            await cocotb.triggers.NextTimeStep()


def test_match_bank_ram() -> None:
    """REQ-MATCH-1, REQ-REC-1: the bank RAM at the record width (match_fifo uses a depth of 6)."""
    for p in PARAMS:
        build.run(TOP, SRCS, "test_match_bank_ram", DV, p)


def test_lint() -> None:
    """Verilator -Wall clean (REQ-MATCH-1 storage)."""
    for p in [*PARAMS, {"Width": 7, "Depth": 5}]:
        build.lint(TOP, SRCS, p)
