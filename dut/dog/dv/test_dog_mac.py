"""dog_mac: the symmetric kernel sum of one pass, sum_u K[u] win[u], exact (REQ-DOG-4).

dog_mac_tb.sv runs every kernel of REQ-DOG-3 at the input widths the passes
use, side by side on one window: K_init on 8 bits (the grey) and 18 (its
vertical sums), K_1..K_5 on 12 (U8.4) and K_5 on 22 (the widest vertical
sums: the result fills 32 bits).  Random windows, all-maximum windows (the
bound of the result's width) and 0/maximum mixes, with random valid:
valid_o is valid_i three clocks later and sum_o then equals the Python sum
of that window with the taps of ``siftqual/model/constants.py``.  The taps
reach the simulator as JSON (importing numpy there costs seconds).
"""

from __future__ import annotations

import json
import os
import random
from pathlib import Path

import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.ground import sources as manifest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "dog_mac_tb"
SRCS = [*manifest.sources("siftqual:dog:pyramid"), DV / "dog_mac_tb.sv"]
#: What dog_mac needs: linted alone, dog_pkg's constants would all be unused.
OWN = [p for p in SRCS if p.stem == "dog_mac"]
#: dog_mac_tb's cases: (kernel, input bits); 0 is K_init, i is K_i.
CASES = [(0, 8), (0, 18), (1, 12), (2, 12), (3, 12), (4, 12), (5, 12), (5, 22)]
MAX_R, MAX_W = 6, 22
LATENCY = 3
CYCLES = 3000
TAPS_ENV = "DOG_MAC_TAPS"


def _taps() -> list[tuple[int, ...]]:
    """Each case's full kernel, from the model's constants."""
    from siftqual.model.constants import K_INIT, K_LAYER

    return [K_INIT if k == 0 else K_LAYER[k] for k, _ in CASES]


@watchdog.test(cycles=watchdog.bound(CYCLES + 20))
async def random_windows(dut) -> None:  # noqa: ANN001
    """REQ-DOG-3, REQ-DOG-4: every valid window's sum in each case, three clocks later."""
    taps = json.loads(os.environ[TAPS_ENV])
    rng = random.Random(29)
    top = (1 << MAX_W) - 1
    await clock.start(dut, clock.PULSE, ("valid_i", "win_i"))
    sent: list[tuple[int, list[int]]] = []  # per period: valid, each case's expected sum
    checked = 0
    for t in range(CYCLES + LATENCY + 1):
        await FallingEdge(dut.clk_i)
        if t >= LATENCY:
            valid, sums = sent[t - LATENCY]
            v, s = int(dut.valid_o.value), int(dut.sum_o.value)
            assert v == (0xFF if valid else 0), f"period {t}: valid_o {v:#x}, valid_i {valid}"
            for c, want in enumerate(sums if valid else ()):
                got = (s >> (32 * c)) & 0xFFFFFFFF
                assert got == want, f"period {t} case {CASES[c]}: sum_o {got}, expected {want}"
                checked += 1
        mode = rng.random()
        if mode < 0.05:
            win = [top] * (2 * MAX_R + 1)
        elif mode < 0.1:
            win = [rng.choice((0, top)) for _ in range(2 * MAX_R + 1)]
        else:
            win = [rng.getrandbits(MAX_W) for _ in range(2 * MAX_R + 1)]
        valid = int(t < CYCLES and rng.random() < 0.8)
        dut.win_i.value = sum(v << (MAX_W * j) for j, v in enumerate(win))
        dut.valid_i.value = valid
        sums = []
        for (_, in_w), k in zip(CASES, taps, strict=True):
            r = len(k) // 2
            vals = [w & ((1 << in_w) - 1) for w in win[MAX_R - r : MAX_R + r + 1]]
            sums.append(sum(a * b for a, b in zip(k, vals, strict=True)))
        sent.append((valid, sums))
    assert checked > CYCLES * len(CASES) // 2


def test_dog_mac() -> None:
    """REQ-DOG-3, REQ-DOG-4: each kernel at each pass's input width against a Python sum."""
    env = {TAPS_ENV: json.dumps(_taps())}
    build.run(TOP, SRCS, "test_dog_mac", DV, extra_env=env, n_tests=1)


def test_lint() -> None:
    """REQ-DOG-3: Verilator -Wall clean, dog_mac alone at each kernel and width."""
    for (_, in_w), k in zip(CASES, _taps(), strict=True):
        r = len(k) // 2
        half = sum(t << (10 * u) for u, t in enumerate(k[r:]))
        build.lint(
            "dog_mac", OWN, {"R": r, "InW": in_w, "TapW": 10, "Taps": f"{10 * (r + 1)}'h{half:x}"}
        )
