"""prim_secded_enc / prim_secded_dec against the model (siftqual/model/secded.py), REQ-HARD-3.

The model itself is checked exhaustively (every single and double error of a
lane) in siftqual/model/tests/test_secded.py; here the RTL of both lane codes
of the core must equal it on random words, every single-bit error of some
of them and a sample of double-bit errors.
"""

from __future__ import annotations

import random

import pytest
from cocotb.triggers import Timer

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.prim.dv import prim_dv
from siftqual.model import secded

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

CODES = [secded.BANK_LANE, secded.FIFO_LANE]


@watchdog.test()
async def matches_model(dut) -> None:  # noqa: ANN001
    """REQ-HARD-3: encoder codewords, decoder corrections and flags equal the model."""
    p = build.params()
    k, r = p["K"], p["R"]
    rng = random.Random(k)
    enc = hasattr(dut, "data_i")
    if enc:
        words = [0, (1 << k) - 1, *(rng.getrandbits(k) for _ in range(500))]
        # Combinational: one word per ns, no clock.
        watchdog.expect(watchdog.bound(len(words) / clock.PERIOD_NS), f"{len(words)} words")
        for v in words:
            dut.data_i.value = v
            await Timer(1, unit="ns")
            assert int(dut.code_o.value) == secded.encode(v, k, r), hex(v)
        return
    n = k + r
    cases: list[int] = []
    for _ in range(8):
        code = secded.encode(rng.getrandbits(k), k, r)
        cases.append(code)
        cases += [code ^ (1 << b) for b in range(n)]  # every single error
        for _ in range(100):  # double errors
            a, b = rng.sample(range(n), 2)
            cases.append(code ^ (1 << a) ^ (1 << b))
    cases += [rng.getrandbits(n) for _ in range(300)]  # anything
    watchdog.expect(watchdog.bound(len(cases) / clock.PERIOD_NS), f"{len(cases)} codewords")
    for c in cases:
        dut.code_i.value = c
        await Timer(1, unit="ns")
        want = secded.decode(c, k, r)
        got = (
            int(dut.data_o.value),
            int(dut.code_o.value),
            bool(int(dut.single_o.value)),
            bool(int(dut.double_o.value)),
        )
        assert got == (want.data, want.code, want.single, want.double), hex(c)


@pytest.mark.parametrize("top", ["prim_secded_enc", "prim_secded_dec"])
@pytest.mark.parametrize(("k", "r"), CODES, ids=["80_72", "72_64"])
def test_prim_secded(top: str, k: int, r: int) -> None:
    """REQ-HARD-3: both lane codes of the core, encoder and decoder."""
    prim_dv.run(top, prim_dv.sources(top), "test_prim_secded", {"K": k, "R": r})


def test_lint() -> None:
    """REQ-HARD-3: Verilator -Wall clean at both lane codes."""
    for top in ("prim_secded_enc", "prim_secded_dec"):
        for k, r in CODES:
            build.lint(top, prim_dv.sources(top), {"K": k, "R": r})
