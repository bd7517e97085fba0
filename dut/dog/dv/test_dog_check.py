"""The pyramid bench's checker fails on what it must catch (no simulation).

dog_check.check is fed the records a perfect dog_pyramid would give (the
model's values, packed as the ports carry them, one value per period and
stream at a fixed latency) and then the same records with one fault each:
a Gaussian value, a DoG value, a position, a missing or an extra value, an
extra frame, a missing err_sof_o pulse.  Each must fail with a message
naming the frame, the layer, the row and the column.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from siftqual.dut.dog.dv import dog_check as dck
from siftqual.dut.dog.dv import dog_dv as ddv
from siftqual.model.pyramid import build_pyramid

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

#: Small enough to pack in a moment; the checker takes any size.
W, H = 32, 16
#: (period offset, stream) -> (row, col, G, D) of one frame's values.
Values = dict[tuple[int, tuple[int, int]], tuple[int, int, int, int]]


def _frame_values(grey: np.ndarray) -> Values:
    """A perfect pyramid's outputs of one frame: stream n's value j at 1 + 100*n + j."""
    octs = build_pyramid(grey)
    out: Values = {}
    for n, (k, i) in enumerate(ddv.STREAMS):
        g, wk = octs[k].gauss[i].ravel(), W >> k
        d = octs[k].dog[i - 1].ravel() if i else np.zeros_like(g)
        for j in range(g.size):
            out[(1 + 100 * n + j, (k, i))] = (j // wk, j % wk, int(g[j]), int(d[j]))
    return out


def _raw(sch: ddv.Schedule, frames: list[Values], err: list[int]) -> ddv.Raw:
    """Pack per-frame values (offsets from each frame's first pixel) as the ports show them."""
    roww, colw = (H - 1).bit_length(), (W - 1).bit_length()
    per: dict[int, dict[tuple[int, int], tuple[int, int, int, int]]] = {}
    for sent, vals in zip(sch.sent, frames, strict=True):
        for (off, s), v in vals.items():
            per.setdefault(sent.first + off, {})[s] = v
    raw = ddv.Raw(err_periods=err)
    for p in sorted(per):
        v = g = d = r = c = 0
        for (k, i), (row, col, gv, dv) in per[p].items():
            n = k * ddv.N_GAUSS + i
            v |= 1 << n
            g |= gv << (ddv.GW * n)
            r |= row << (roww * n)
            c |= col << (colw * n)
            if i:
                d |= (dv & 0x1FFF) << (ddv.DW * (k * (ddv.N_GAUSS - 1) + i - 1))
        raw.periods.append(p)
        raw.valid.append(v)
        for lst, val, bits in ((raw.gauss, g, 288), (raw.dog, d, 260)):
            lst.append(format(val, f"0{bits}b"))
        raw.row.append(format(r, f"0{24 * roww}b"))
        raw.col.append(format(c, f"0{24 * colw}b"))
    return raw


@pytest.fixture(scope="module")
def case() -> tuple[ddv.Schedule, list[Values]]:
    rng = np.random.default_rng(5)
    greys = [rng.integers(0, 256, (H, W)).astype(np.uint8) for _ in range(2)]
    sch = ddv.schedule([ddv.Frame(g, f"random {n}") for n, g in enumerate(greys)], W, H)
    return sch, [_frame_values(g) for g in greys]


def test_perfect_records_pass(case: tuple[ddv.Schedule, list[Values]]) -> None:
    """REQ-DOG-1..5, REQ-SYS-2: the model's own values at a fixed latency pass, latencies read."""
    sch, frames = case
    res = dck.check(sch, _raw(sch, frames, []), W, H)
    assert dck.latencies(sch, res, [0, 1])[(3, 5)] == 1 + 100 * 23


def _bump_g(v: Values) -> None:
    key = next(k for k, x in v.items() if k[1] == (3, 2) and x[:2] == (1, 3))
    row, col, g, d = v[key]
    v[key] = (row, col, g ^ 1, d)


def _bump_d(v: Values) -> None:
    key = next(k for k, x in v.items() if k[1] == (1, 4) and x[:2] == (0, 15))
    row, col, g, d = v[key]
    v[key] = (row, col, g, d - 1)


def _move(v: Values) -> None:
    key = next(k for k, x in v.items() if k[1] == (2, 0) and x[:2] == (2, 3))
    row, _, g, d = v[key]
    v[key] = (row, 4, g, d)


def _drop_last(v: Values) -> None:
    del v[max(k for k in v if k[1] == (0, 5))]


def _extra(v: Values) -> None:
    last = max(k for k in v if k[1] == (2, 3))
    v[(last[0] + 1, (2, 3))] = (4, 0, 0, 0)


@pytest.mark.parametrize(
    ("fault", "words"),
    [
        (_bump_g, ["frame 1", "G[3][2] row 1 col 3"]),
        (_bump_d, ["frame 1", "D[1][3] row 0 col 15"]),
        (_move, ["frame 1", "G[2][0]", "row 2 col 4, expected row 2 col 3"]),
        (_drop_last, ["frame 1", "G[0][5]", "511 of 512 values"]),
        (_extra, ["frame 1", "G[2][3]", "33 of 32 values"]),
    ],
)
def test_a_fault_is_named(
    case: tuple[ddv.Schedule, list[Values]], fault: Callable[[Values], None], words: list[str]
) -> None:
    """REQ-DOG-1..5: a wrong value, position or count in frame 1 fails, named precisely."""
    sch, frames = case
    bad = dict(frames[1])
    fault(bad)
    with pytest.raises(AssertionError) as e:
        dck.check(sch, _raw(sch, [frames[0], bad], []), W, H)
    for w in words:
        assert w in str(e.value), str(e.value)


def test_extra_frame_and_err_sof(case: tuple[ddv.Schedule, list[Values]]) -> None:
    """REQ-DOG-1..5: a frame of values more than were sent fails, and an err_sof_o pulse."""
    sch, frames = case
    with pytest.raises(AssertionError, match="belong to no frame"):
        shifted = {(k[0] + 2000, k[1]): v for k, v in frames[1].items()}
        dck.check(sch, _raw(sch, [frames[0], {**frames[1], **shifted}], []), W, H)
    with pytest.raises(AssertionError, match="err_sof_o in periods"):
        dck.check(sch, _raw(sch, frames, [40]), W, H)
