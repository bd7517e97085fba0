"""prim_tmr_reg: the TMR register primitive of the hardened variant (REQ-HARD-1, REQ-HARD-2).

The cocotb tests strike one or two of the three copies (opened to VPI by
prim_dv's control file) and check the vote, the mismatch flag and the
repair on the next clock through a holding feedback path (d_i = q_o).
"""

from __future__ import annotations

import random

import pytest
from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.prim.dv import prim_dv

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

TOP = "prim_tmr_reg"
SRCS = prim_dv.sources(TOP)
WIDTH = 8
RESET = 0xA5


async def _start(dut) -> None:  # noqa: ANN001
    await clock.start(dut, clock.PULSE, ("d_i",))


def _copies(dut) -> list:  # noqa: ANN001
    return [getattr(dut.g_tmr, f"q{i}_q") for i in range(3)]


@watchdog.test(cycles=watchdog.bound(200))
async def follows_d(dut) -> None:  # noqa: ANN001
    """REQ-HARD-1: reset value, then q_o is d_i one clock later, mismatch_o low (any Tmr)."""
    await _start(dut)
    assert int(dut.q_o.value) == RESET and int(dut.mismatch_o.value) == 0
    rng = random.Random(1)
    for _ in range(200):
        v = rng.getrandbits(WIDTH)
        dut.d_i.value = v
        await FallingEdge(dut.clk_i)
        assert int(dut.q_o.value) == v and int(dut.mismatch_o.value) == 0


@watchdog.test(cycles=watchdog.bound(60 * 3))
async def struck_copy_outvoted_and_repaired(dut) -> None:  # noqa: ANN001
    """REQ-HARD-1: any upset of one copy (every bit pattern, every copy) is outvoted at
    once, mismatch_o is high in that cycle only, and the holding register (d_i = q_o)
    reloads the voted value into the struck copy on the next clock."""
    if not build.params().get("Tmr"):
        return
    await _start(dut)
    rng = random.Random(2)
    for trial in range(60):
        good = rng.getrandbits(WIDTH)
        dut.d_i.value = good
        await FallingEdge(dut.clk_i)
        copy = trial % 3
        mask = rng.randrange(1, 1 << WIDTH)
        _copies(dut)[copy].value = good ^ mask
        await ReadOnly()
        assert int(dut.q_o.value) == good, f"trial {trial}: vote lost"
        assert int(dut.mismatch_o.value) == 1, f"trial {trial}: mismatch not flagged"
        await FallingEdge(dut.clk_i)
        dut.d_i.value = int(dut.q_o.value)  # the register holds: its own vote fed back
        await RisingEdge(dut.clk_i)
        await ReadOnly()
        assert [int(c.value) for c in _copies(dut)] == [good] * 3, f"trial {trial}: not repaired"
        assert int(dut.mismatch_o.value) == 0
        await FallingEdge(dut.clk_i)


@watchdog.test(cycles=watchdog.bound(2))
async def two_copies_struck(dut) -> None:  # noqa: ANN001
    """REQ-HARD-1: upsets of two copies in different bits are still outvoted bit by bit;
    the same bit in two copies wins the vote (the limit of TMR), but is flagged."""
    if not build.params().get("Tmr"):
        return
    await _start(dut)
    good = 0x3C
    dut.d_i.value = good
    await FallingEdge(dut.clk_i)
    c = _copies(dut)
    c[0].value = good ^ 0x01
    c[2].value = good ^ 0x80
    await ReadOnly()
    assert int(dut.q_o.value) == good and int(dut.mismatch_o.value) == 1
    await FallingEdge(dut.clk_i)
    c[0].value = good ^ 0x10
    c[1].value = good ^ 0x10
    await ReadOnly()
    assert int(dut.q_o.value) == good ^ 0x10 and int(dut.mismatch_o.value) == 1


def test_prim_tmr_reg() -> None:
    """REQ-HARD-1: the primitive with Tmr = 1 (struck copies) and Tmr = 0 (plain flop)."""
    for tmr in (1, 0):
        prim_dv.run(
            TOP, SRCS, "test_prim_tmr_reg", {"Width": WIDTH, "ResetValue": RESET, "Tmr": tmr}
        )


def test_lint() -> None:
    """REQ-HARD-1: Verilator -Wall clean, both ways, and a 1-bit register."""
    for p in ({"Width": 8, "Tmr": 1}, {"Width": 8, "Tmr": 0}, {"Width": 1, "Tmr": 1}):
        build.lint(TOP, SRCS, p)
