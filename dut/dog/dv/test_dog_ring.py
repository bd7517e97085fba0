"""dog_ring: the line buffers of a vertical pass (REQ-DOG-4 storage, REQ-SYS-2).

NSlots rows of Depth values: a write lands in its slot only, a read returns
the addressed column of every slot one clock after re_i and holds while
re_i is low; a depth that is no power of two (144, octave 0 of 144x80)
keeps every address.  Same-cycle read and write of one column is not
exercised: dog_vpass never does it and the target RAMs differ there.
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
TOP = "dog_ring"
SRCS = manifest.sources("siftqual:dog:pyramid")
#: What the module needs: linted alone, dog_pkg's constants would all be unused.
OWN = [p for p in SRCS if p.stem in ("dog_ring",)]
#: K_4's ring (2R = 10 rows, no power of two) at octave 0 of 144x80 (no power of two).
PARAMS = [{"Width": 12, "Depth": 144, "NSlots": 10}]
INPUTS = ("we_i", "wslot_i", "waddr_i", "wdata_i", "re_i", "raddr_i")
CYCLES = 3000


@watchdog.test()
async def random_traffic(dut) -> None:  # noqa: ANN001
    """REQ-DOG-4 storage: random writes and reads against a model, rdata_o every clock."""
    p = build.params()
    width, depth, slots = p["Width"], p["Depth"], p["NSlots"]
    watchdog.expect(watchdog.bound(CYCLES + slots * depth), "fill and traffic")
    rng = random.Random(depth * slots)
    clock.start_clock(dut)
    clock.idle(dut, INPUTS)
    # The arrays have no reset: fill them first so every read has a defined word.
    mem = [[rng.getrandbits(width) for _ in range(depth)] for _ in range(slots)]
    for s in range(slots):
        for a in range(depth):
            await FallingEdge(dut.clk_i)
            dut.we_i.value, dut.wslot_i.value = 1, s
            dut.waddr_i.value, dut.wdata_i.value = a, mem[s][a]
    await FallingEdge(dut.clk_i)
    dut.we_i.value = 0
    held: list[int] | None = None  # what rdata_o shows from the next edge on
    reads = 0
    mask = (1 << width) - 1
    for cyc in range(CYCLES):
        await FallingEdge(dut.clk_i)
        v = int(dut.rdata_o.value)
        got = [(v >> (width * s)) & mask for s in range(slots)]
        if held is not None:
            assert got == held, f"cycle {cyc}: rdata_o {got}, expected {held}"
        we, re = rng.random() < 0.6, rng.random() < 0.6
        ws, waddr, raddr = rng.randrange(slots), rng.randrange(depth), rng.randrange(depth)
        if we and re and waddr == raddr:
            waddr = (waddr + 1) % depth
        wdata = rng.getrandbits(width)
        dut.we_i.value, dut.wslot_i.value = int(we), ws
        dut.waddr_i.value, dut.wdata_i.value = waddr, wdata
        dut.re_i.value, dut.raddr_i.value = int(re), raddr
        if re:
            held = [mem[s][raddr] for s in range(slots)]  # read before this edge's write
            reads += 1
        if we:
            mem[ws][waddr] = wdata
    assert reads > CYCLES // 2


def test_dog_ring() -> None:
    """REQ-DOG-4 storage: a ring of 10 slots of 144 columns (neither a power of two)."""
    for p in PARAMS:
        build.run(TOP, SRCS, "test_dog_ring", DV, p, n_tests=1)


def test_lint() -> None:
    """REQ-DOG-4 storage: Verilator -Wall clean at the shapes the passes use."""
    for p in [
        *PARAMS,
        {"Width": 8, "Depth": 2048, "NSlots": 6},
        {"Width": 12, "Depth": 16, "NSlots": 4},
        {"Width": 12, "Depth": 16, "NSlots": 12},
    ]:
        build.lint(TOP, OWN, p)
