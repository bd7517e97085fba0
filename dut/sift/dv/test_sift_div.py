"""sift_div and sift_div_round: exact quotients at a fixed latency (REQ-KP-5, REQ-DESC-4).

sift_div_tb runs both on the same start: ``min(floor(num/den), 255)`` and the
SPEC's ``div_round`` saturated to 6 signed bits, against Python on corners
(zero, the largest operands, exact halves of both signs, saturation) and
random operands, each division QW clocks long whatever its data, with
starts while busy ignored.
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
TOP = "sift_div_tb"
SRCS = manifest.sources("siftqual:sift:div_tb")
QW, RQW = 8, 6
CASES = 400


def div_round(a: int, b: int) -> int:
    """The SPEC's rounded quotient, halves away from zero."""
    mag = (2 * abs(a) + abs(b)) // (2 * abs(b))
    return mag if (a < 0) == (b < 0) or a == 0 else -mag


def expected(num: int, den: int, a: int, b: int) -> tuple[int, int]:
    lim = (1 << (RQW - 1)) - 1
    q = div_round(a, b)
    q = max(-lim, min(lim, q))
    return min(num // den, (1 << QW) - 1), q


def _operands(rng: random.Random) -> list[tuple[int, int, int, int]]:
    corners = [
        (0, 1, 0, 1), ((1 << 20) - 1, 1, -(1 << 15), 1), ((1 << 20) - 1, 4095, 32767, -2048),
        (255 * 7, 7, 3, 2), (256 * 7, 7, -3, 2), (5, 2, 5, -2), (1, 4095, -5, -2),
        (4095 * 255, 4095, 1, 2047), (4095 * 256 - 1, 4095, -1, 2), (6, 12, 7, 7),
    ]  # fmt: skip
    out = list(corners)
    for _ in range(CASES - len(corners)):
        den = rng.choice([rng.randint(1, 15), rng.randint(1, 4095)])
        b = rng.choice([rng.randint(-8, 8) or 1, rng.randint(-2048, 2047) or 1])
        a = rng.randint(-32 * abs(b), 32 * abs(b))
        a = max(-(1 << 15), min((1 << 15) - 1, a))
        out.append((rng.randint(0, (1 << 20) - 1) >> rng.randint(0, 12), den, a, b))
    return out


@watchdog.test(cycles=watchdog.bound(CASES * (QW + 4) + 50))
async def quotients(dut) -> None:  # noqa: ANN001
    """Every quotient exact, done QW clocks after start, starts while busy ignored."""
    rng = random.Random(7)
    await clock.start(dut, clock.PULSE, ("start_i", "num_i", "den_i", "a_i", "b_i"))
    for num, den, a, b in _operands(rng):
        await FallingEdge(dut.clk_i)
        dut.start_i.value = 1
        dut.num_i.value, dut.den_i.value = num, den
        dut.a_i.value, dut.b_i.value = a, b
        await FallingEdge(dut.clk_i)
        # A start while busy (other operands) must change nothing.
        dut.num_i.value, dut.a_i.value = 0, 0
        cycles = 1
        while not int(dut.done_o.value):
            assert int(dut.busy_o.value) == 1, f"busy low before done, cycle {cycles}"
            assert cycles <= QW, "no done after QW clocks"
            await FallingEdge(dut.clk_i)
            dut.start_i.value = 0
            cycles += 1
        assert cycles == QW + 1, f"done after {cycles - 1} clocks, not {QW}"
        assert int(dut.r_done_o.value) == 0, "the rounding divider has QW - 1 quotient bits"
        want_q, want_r = expected(num, den, a, b)
        assert int(dut.quot_o.value) == want_q, f"{num}/{den}: {int(dut.quot_o.value)} != {want_q}"
        assert dut.q_o.value.to_signed() == want_r, f"div_round({a},{b}) != {want_r}"


def test_sift_div() -> None:
    """REQ-KP-5, REQ-DESC-4: both dividers exact on corners and random operands."""
    build.run(TOP, SRCS, "test_sift_div", DV)


@pytest.mark.parametrize(
    "params", [{"NumW": 57, "DenW": 48, "QW": 13}, {"NumW": 8, "DenW": 8, "QW": 2}]
)
def test_sift_div_lint(params: dict[str, int]) -> None:
    """Verilator -Wall clean at the normalisation's widths and the smallest."""
    build.lint("sift_div", manifest.sources("siftqual:sift:prims"), params)


def test_sift_div_round_lint() -> None:
    """Verilator -Wall clean at the refinement's widths."""
    build.lint(
        "sift_div_round", manifest.sources("siftqual:sift:prims"), {"AW": 20, "BW": 17, "QW": 4}
    )
