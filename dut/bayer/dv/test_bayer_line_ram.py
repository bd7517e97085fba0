"""bayer_line_ram: the line buffers of the demosaic (REQ-BAYER-2, REQ-SYS-2 storage).

A write is seen by every later read, a read is registered (rdata_o one clock
after re_i) and held while re_i is low; a depth that is no power of two
(W = 144) keeps every address.  Same-cycle read and write of one address is
not exercised: bayer_demosaic never does it and the target RAMs differ there.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.ground import sources as manifest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "bayer_line_ram"
SRCS = manifest.sources("siftqual:bayer:demosaic")
PARAMS = [{"Width": 24, "Depth": 144}]
INPUTS = ("we_i", "waddr_i", "wdata_i", "re_i", "raddr_i")
CYCLES = 6000


@watchdog.test(cycles=watchdog.bound(CYCLES))
async def random_traffic(dut) -> None:  # noqa: ANN001
    """Random writes and reads against a model; rdata_o checked every clock."""
    p = build.params()
    width, depth = p["Width"], p["Depth"]
    rng = random.Random(5)
    # The array has no reset: fill it first so every read has a defined word.
    clock.start_clock(dut)
    clock.idle(dut, INPUTS)
    mem = [rng.getrandbits(width) for _ in range(depth)]
    for a, v in enumerate(mem):
        await FallingEdge(dut.clk_i)
        dut.we_i.value, dut.waddr_i.value, dut.wdata_i.value = 1, a, v
    await FallingEdge(dut.clk_i)
    dut.we_i.value = 0
    held: int | None = None  # the word rdata_o shows from the next edge on
    reads = 0
    for cyc in range(CYCLES):
        await FallingEdge(dut.clk_i)
        got = int(dut.rdata_o.value)
        if held is not None:
            assert got == held, f"cycle {cyc}: rdata_o {got:#x}, expected {held:#x}"
        we, re = rng.random() < 0.5, rng.random() < 0.6
        waddr, raddr = rng.randrange(depth), rng.randrange(depth)
        if we and re and waddr == raddr:
            waddr = (waddr + 1) % depth
        wdata = rng.getrandbits(width)
        dut.we_i.value, dut.waddr_i.value, dut.wdata_i.value = int(we), waddr, wdata
        dut.re_i.value, dut.raddr_i.value = int(re), raddr
        if re:
            held = mem[raddr]  # read before this edge's write lands
            reads += 1
        if we:
            mem[waddr] = wdata
    assert reads > CYCLES // 2


def test_bayer_line_ram() -> None:
    """REQ-BAYER-2 storage: the line RAM at the odd frame width."""
    for p in PARAMS:
        build.run(TOP, SRCS, "test_bayer_line_ram", DV, p, n_tests=1)


def test_lint() -> None:
    """Verilator -Wall clean at the shapes bayer_demosaic uses."""
    for p in [*PARAMS, {"Width": 16, "Depth": 2048}, {"Width": 24, "Depth": 2048}]:
        build.lint(TOP, SRCS, p)
