"""match_ecc_ram: SECDED RAM with correction, write-back and scrubber (REQ-HARD-3..6).

Upsets are injected into the RAM array itself (opened to VPI), the way a
particle would flip a stored bit; the expected stored codewords come from the
model (siftqual/model/secded.py).
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.match.dv import match_dv
from siftqual.model import secded

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "match_ecc_ram"
SRCS = match_dv.sources()
#: The FIFO's shape (Hold) and the bank's (25 lanes, no Hold), small depths.
PARAMS = [
    {"Width": 128, "Depth": 8, "Ecc": 1, "Tmr": 1, "LaneK": 64, "LaneR": 8, "Hold": 1},
    {"Width": 1800, "Depth": 16, "Ecc": 1, "Tmr": 0, "LaneK": 72, "LaneR": 8, "Hold": 0},
    # the feature budget's side RAM: one (21, 15) lane
    {"Width": 15, "Depth": 16, "Ecc": 1, "Tmr": 1, "LaneK": 15, "LaneR": 6, "Hold": 0},
]


class Bench:
    """Drives the ports on falling edges; counts the status pulses."""

    def __init__(self, dut) -> None:  # noqa: ANN001
        p = build.params()
        self.dut = dut
        self.width, self.depth, self.k = p["Width"], p["Depth"], p["LaneK"]
        self.r = p["LaneR"]
        self.lanes = self.width // self.k
        self.hold = bool(p["Hold"])
        self.corr = self.uncorr = self.sweeps = 0
        self.mem = dut.g_ecc.u_ram.mem

    async def start(self) -> None:
        d = self.dut
        d.we_i.value = 0
        d.re_i.value = 0
        d.waddr_i.value = 0
        d.raddr_i.value = 0
        d.wdata_i.value = 0
        await clock.start(d)
        # The longest test: 600 random cycles and a few sweeps over every word and lane.
        watchdog.expect(watchdog.bound(600 + 10 * self.depth + 8 * self.lanes), "the test")

    async def cycle(
        self, we: int = 0, waddr: int = 0, wdata: int = 0, re: int = 0, raddr: int = 0
    ) -> int:
        """One clock with these inputs; returns rdata_o after it."""
        d = self.dut
        d.we_i.value, d.waddr_i.value, d.wdata_i.value = we, waddr, wdata
        d.re_i.value, d.raddr_i.value = re, raddr
        await FallingEdge(d.clk_i)
        self.corr += int(d.corr_o.value)
        self.uncorr += int(d.uncorr_o.value)
        self.sweeps += int(d.sweep_o.value)
        assert int(d.tmr_err_o.value) == 0
        return int(d.rdata_o.value)

    async def idle(self, n: int) -> None:
        for _ in range(n):
            await self.cycle()

    def stored(self, a: int) -> int:
        return int(self.mem[a].value)

    def code(self, word: int) -> int:
        return secded.encode_word(word, self.lanes, self.k, self.r)


@watchdog.test()
async def fault_free(dut) -> None:  # noqa: ANN001
    """REQ-HARD-3, REQ-HARD-5: random writes and reads return the written words at the
    match_bank_ram timing; no correction is ever counted; the scrubber sweeps in the
    idle cycles; with Hold the word read last stays on rdata_o through the scrub reads."""
    b = Bench(dut)
    await b.start()
    rng = random.Random(4)
    model = dict.fromkeys(range(b.depth), 0)
    last = None
    for cyc in range(600):
        op = rng.random()
        we, re = op < 0.4, 0.3 < op < 0.7
        wa, ra = rng.randrange(b.depth), rng.randrange(b.depth)
        wd = rng.getrandbits(b.width)
        got = await b.cycle(int(we), wa, wd, int(re), ra)
        if re:
            last = model[ra]  # read-first: a write to ra in this cycle is not seen
            assert got == last, f"cycle {cyc}: read differs"
        elif b.hold and last is not None:
            assert got == last, f"cycle {cyc}: held word changed"
        if we:
            model[wa] = wd
    await b.idle(3 * b.depth)
    assert b.corr == 0 and b.uncorr == 0
    assert b.sweeps >= 3
    for a, w in model.items():
        assert b.stored(a) == b.code(w)


@watchdog.test()
async def single_error_corrected_and_written_back(dut) -> None:  # noqa: ANN001
    """REQ-HARD-3, REQ-HARD-4: a flipped stored bit in any lane reads corrected, counts one
    correction, and the free write port writes the corrected codeword back."""
    b = Bench(dut)
    await b.start()
    rng = random.Random(5)
    for trial in range(2 * b.lanes):
        a = trial % b.depth
        w = rng.getrandbits(b.width)
        await b.cycle(we=1, waddr=a, wdata=w)
        await b.idle(1)
        lane = trial % b.lanes
        bit = lane * (b.k + b.r) + rng.randrange(b.k + b.r)
        b.mem[a].value = b.stored(a) ^ (1 << bit)
        c0 = b.corr
        got = await b.cycle(re=1, raddr=a)  # rdata_o and corr_o of this read
        assert got == w, f"trial {trial}: not corrected"
        assert b.corr - c0 == 1
        await b.idle(1)  # the write port is free: write-back
        assert b.stored(a) == b.code(w), f"trial {trial}: not written back"
        await b.cycle(re=1, raddr=a)
        assert b.corr - c0 == 1  # clean now
    assert b.uncorr == 0


@watchdog.test()
async def scrubber_repairs_idle_words(dut) -> None:  # noqa: ANN001
    """REQ-HARD-5: upsets in words nobody reads are found and repaired by the scrubber
    within one sweep of idle cycles."""
    b = Bench(dut)
    await b.start()
    rng = random.Random(6)
    words = [rng.getrandbits(b.width) for _ in range(b.depth)]
    for a, w in enumerate(words):
        await b.cycle(we=1, waddr=a, wdata=w)
    await b.idle(b.depth + 2)
    c0 = b.corr
    for a in range(0, b.depth, 2):
        b.mem[a].value = b.stored(a) ^ (1 << rng.randrange(b.k + b.r))
    await b.idle(b.depth + 3)
    assert b.corr - c0 == b.depth // 2
    assert all(b.stored(a) == b.code(w) for a, w in enumerate(words))
    await b.idle(b.depth + 3)
    assert b.corr - c0 == b.depth // 2  # repaired: not counted again
    assert b.uncorr == 0


@watchdog.test()
async def double_error_flagged_never_written_back(dut) -> None:  # noqa: ANN001
    """REQ-HARD-3, REQ-HARD-6: two flipped bits in one lane are flagged uncorrectable on
    every read (user or scrub), the word goes out as stored (uncorrected) and is never
    written back, so it stays flagged."""
    b = Bench(dut)
    await b.start()
    rng = random.Random(7)
    a = 3
    w = rng.getrandbits(b.width)
    await b.cycle(we=1, waddr=a, wdata=w)
    await b.idle(1)
    bad = b.stored(a) ^ 0b101
    b.mem[a].value = bad
    u0 = b.uncorr
    got = await b.cycle(re=1, raddr=a)
    want, _, double = secded.decode_word(bad, b.lanes, b.k, b.r)
    assert double and got == want
    assert b.uncorr - u0 == 1 and b.corr == 0
    await b.idle(2 * b.depth)
    assert b.stored(a) == bad
    assert b.uncorr - u0 >= 2  # the scrubber flags it every sweep
    assert b.corr == 0


@pytest.mark.parametrize(
    "shape",
    # The 1800-bit bank shape is a long C++ build: nightly (the hardened match_top and
    # the campaigns exercise its lanes on every run of the suite).
    [
        pytest.param(0, id="fifo"),
        pytest.param(1, id="bank", marks=pytest.mark.slow),
        pytest.param(2, id="budget"),
    ],
)
def test_match_ecc_ram(shape: int) -> None:
    """REQ-HARD-3..6: the FIFO shape (2 x (72, 64), Hold, TMR), the bank shape
    (25 x (80, 72)) and the feature budget's side RAM (one (21, 15) lane) with
    injected upsets."""
    build.run(TOP, SRCS, "test_match_ecc_ram", DV, PARAMS[shape], internals=True)


def test_lint() -> None:
    """REQ-HARD-3: Verilator -Wall clean, with and without ECC."""
    for p in [*PARAMS, {"Width": 128, "Depth": 8, "Ecc": 0}]:
        build.lint(TOP, SRCS, p)
