"""match_engine: search of the previous bank (REQ-MATCH-4..7) against matcher.search/Matcher."""

from __future__ import annotations

import random
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cocotb
import numpy as np
import pytest
from cocotb.triggers import FallingEdge, Timer

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.match.dv import match_dv
from siftqual.model.config import PipelineConfig
from siftqual.model.constants import DESC_LEN
from siftqual.model.matcher import Matcher, search

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "match_engine"
SRCS = match_dv.sources()
PARAMS = [{"LimitMax": 64, "P": 4}, {"LimitMax": 64, "P": 1}]
L1_LATENCY = 3  # match_l1_dist at the default StageLevels 3
INF = (1 << 21) - 1
REC_BITS = 1800


@dataclass
class Result:
    match: bool
    d1: int
    j1: int
    d2: int  #: -1: none
    fields: tuple[int, ...]  #: slot, prev_slot, x, y, prev_x, prev_y, distance
    cycles: int  #: from the accepting cycle to res_valid_o


class Bench:
    """The engine with a behavioural bank: rows of P records, one-cycle registered read."""

    def __init__(self, dut: Any, p: int) -> None:
        self.dut = dut
        self.p = p
        self.bank: list[int] = []
        self.garbage = random.Random(99)
        cocotb.start_soon(self._ram())

    def load(self, recs: np.ndarray) -> None:
        self.bank = [match_dv.rec_int(r) for r in recs]

    def _row(self, r: int) -> int:
        word = 0
        for w in range(self.p):
            j = r * self.p + w
            # Slots beyond prev_count hold stale records: they must not count.
            rec = self.bank[j] if j < len(self.bank) else self.garbage.getrandbits(REC_BITS)
            word |= rec << (REC_BITS * w)
        return word

    async def _ram(self) -> None:
        pending: int | None = None
        while True:
            await FallingEdge(self.dut.clk_i)
            if pending is not None:
                self.dut.rd_data_i.value = pending
            pending = (
                self._row(int(self.dut.rd_row_o.value)) if int(self.dut.rd_en_o.value) else None
            )

    def config(self, cfg: PipelineConfig) -> None:
        self.dut.prev_count_i.value = len(self.bank)
        self.dut.match_threshold_i.value = cfg.match_threshold
        self.dut.ratio_enable_i.value = int(cfg.ratio_enable)
        self.dut.ratio_q8_i.value = cfg.ratio_q8

    async def query(self, record: np.ndarray, slot: int) -> Result:
        """One search, called on a falling edge; returns on a falling edge."""
        dut = self.dut
        assert int(dut.q_ready_o.value) == 1, "engine not idle"
        dut.q_valid_i.value = 1
        dut.q_record_i.value = match_dv.rec_int(record)
        dut.q_slot_i.value = slot
        await FallingEdge(dut.clk_i)
        dut.q_valid_i.value = 0
        cycles = 1
        while not int(dut.res_valid_o.value):
            assert int(dut.q_ready_o.value) == 0, "ready while searching"
            await FallingEdge(dut.clk_i)
            cycles += 1
            assert cycles < 10 * len(self.bank) + 50, "no result"
        raw = int(dut.res_data_o.value)
        # match_t: six u16 fields from bit 127 down, then the u32 distance.
        fields = (*((raw >> (32 + 16 * i)) & 0xFFFF for i in range(5, -1, -1)), raw & 0xFFFFFFFF)
        d2 = int(dut.res_d2_o.value)
        res = Result(
            bool(int(dut.res_match_o.value)),
            int(dut.res_d1_o.value),
            int(dut.res_j1_o.value),
            -1 if d2 == INF else d2,
            fields,
            cycles,
        )
        assert int(dut.q_ready_o.value) == 1, "not ready with the result"
        return res


def _cfg(**kw: Any) -> PipelineConfig:
    return PipelineConfig(width=256, height=192, feature_limit=4096, suppress_radius=0, **kw)


async def _check_group(
    bench: Bench,
    rng: np.random.Generator,
    bank_desc: np.ndarray,
    q_desc: np.ndarray,
    cfg: PipelineConfig,
    what: str,
) -> int:
    """Search every query over the bank; compare with the model. Returns matches seen."""
    n, m = bank_desc.shape[0], q_desc.shape[0]
    bx, by = rng.integers(0, 2048, n), rng.integers(0, 2048, n)
    qx, qy = rng.integers(0, 2048, m), rng.integers(0, 2048, m)
    bench.load(match_dv.records(bank_desc, bx, by, rng))
    qrec = match_dv.records(q_desc, qx, qy, rng)
    bench.config(cfg)
    model = Matcher(cfg)
    # The limit holds every keypoint: the budget admits all, in stream order (scores and
    # bands play no part), so bank slot k is keypoint k as the bench loaded it.
    model.frame(bx, by, np.zeros(n, np.int64), 2048, bank_desc)
    fm = model.frame(qx, qy, np.zeros(m, np.int64), 2048, q_desc)
    d1, j1, d2 = search(q_desc, bank_desc)  # the function the Matcher uses, called directly
    assert (d1 == fm.d1).all()
    matched = {int(r[0]): tuple(int(v) for v in r) for r in fm.matches}
    rows = -(-n // bench.p)
    watchdog.expect(watchdog.bound(m * (rows + L1_LATENCY + 6)), f"{what}: {m} searches")
    for k in range(m):
        slot = k % 64
        res = await bench.query(qrec[k], slot)
        tag = f"{what}: query {k} over {n} slots"
        assert res.d1 == d1[k], f"{tag}: d1 {res.d1}, model {d1[k]}"
        assert res.j1 == j1[k], f"{tag}: j1 {res.j1}, model {j1[k]}"
        assert res.d2 == d2[k], f"{tag}: d2 {res.d2}, model {d2[k]}"
        assert res.match == (k in matched), f"{tag}: match {res.match}, model {k in matched}"
        if res.match:
            want = matched[k]
            assert res.fields == (slot, *want[1:]), f"{tag}: fields {res.fields}, model {want}"
        assert res.cycles == rows + L1_LATENCY + 4, f"{tag}: {res.cycles} cycles"
    return len(matched)


@watchdog.test()
async def random_banks(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-4, REQ-MATCH-5, REQ-MATCH-6, REQ-MATCH-7: random banks of every fill
    (1 slot: d2 none, partial last row, full bank) and near/far queries; d1, j1, d2 and
    the decision equal the model, latency ceil(prev_count / P) + 7."""
    p = build.params()
    P, limit = p["P"], p["LimitMax"]
    await clock.start(dut)
    bench = Bench(dut, P)
    rng = np.random.default_rng(5)
    sizes = sorted({1, 2, max(P - 1, 1), P, P + 1, limit - 1, limit, 37})
    seen = 0
    for n in sizes:
        bank = match_dv.rand_desc(rng, n)
        near = match_dv.near_desc(rng, bank[rng.integers(0, n, 6)], 40)
        far = match_dv.rand_desc(rng, 3)
        full = match_dv.rand_desc(rng, 1, sparse=False)
        queries = np.concatenate([near, far, full])
        for cfg in (
            _cfg(),
            _cfg(ratio_enable=True),
            _cfg(match_threshold=int(rng.integers(0, 1 << 18))),
        ):
            seen += await _check_group(bench, rng, bank, queries, cfg, f"n={n} {cfg.ratio_enable}")
    assert seen > 20


@watchdog.test()
async def ties(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-5: equal descriptors; the lowest slot wins, d2 = d1, across ways and rows."""
    p = build.params()
    P, limit = p["P"], p["LimitMax"]
    await clock.start(dut)
    bench = Bench(dut, P)
    rng = np.random.default_rng(6)
    a, b = match_dv.rand_desc(rng, 2)
    bank = match_dv.rand_desc(rng, limit)
    for j in (3, 5, 6, 17, limit - 1):  # same way, other ways, other rows, the last slot
        bank[j] = a
    bank[9] = b
    equidistant = a.copy()
    equidistant[0] = a[0] + 7  # distance 7 to `a`, also to a copy shifted the other way
    bank[40] = a.copy()
    bank[40][0] = a[0] + 14
    queries = np.stack([a, b, equidistant])
    await _check_group(bench, rng, bank, queries, _cfg(), "ties")
    # Whole bank equal: every slot ties.
    same = np.repeat(a[None, :], limit, axis=0)
    await _check_group(bench, rng, same, a[None, :], _cfg(ratio_enable=True), "all equal")


def _unit(v: int) -> np.ndarray:
    """A descriptor at L1 distance v from zero (values spread, each within 13 bits)."""
    d = np.zeros(DESC_LEN, np.int64)
    for i in range(DESC_LEN):
        d[i] = min(8191, v)
        v -= int(d[i])
    return d


@watchdog.test()
async def threshold_and_ratio_corners(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-6, REQ-MATCH-7: d1 at threshold-1/threshold/threshold+1; d1*256 against
    d2*ratio_q8 at equality and one off; ratio with a one-slot bank (d2 none); ratio 0."""
    p = build.params()
    await clock.start(dut)
    bench = Bench(dut, p["P"])
    rng = np.random.default_rng(7)
    zero = _unit(0)[None, :]
    # d1 = 5000 exactly: query zero, bank entry of one value 5000.
    bank = np.stack([_unit(7000), _unit(5000), _unit(9000)])
    for thr in (4999, 5000, 5001):
        await _check_group(bench, rng, bank, zero, _cfg(match_threshold=thr), f"thr {thr}")
    # d1 = 205 * 40 = 8200, d2 = 256 * 40 = 10240: d1 * 256 == d2 * 205, not a match.
    for d1 in (8199, 8200, 8201):
        bank = np.stack([_unit(10240), _unit(d1)])
        cfg = _cfg(ratio_enable=True, match_threshold=20000)
        await _check_group(bench, rng, bank, zero, cfg, f"ratio d1 {d1}")
    for q8 in (0, 255):
        cfg = _cfg(ratio_enable=True, ratio_q8=q8, match_threshold=20000)
        await _check_group(bench, rng, np.stack([_unit(100), _unit(101)]), zero, cfg, "q8")
    one = _unit(3)[None, :]
    await _check_group(bench, rng, one, zero, _cfg(ratio_enable=True, ratio_q8=0), "d2 none")
    # Largest distance: 136 * 8191 against a bank at the maximum.
    top = np.full((1, DESC_LEN), 8191)
    await _check_group(bench, rng, top, zero, _cfg(match_threshold=(1 << 18) - 1), "max")


@watchdog.test()
async def empty_bank_and_reset(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-1, REQ-KPS-3: prev_count 0 answers "no match" at once; a reset in the middle
    of a search leaves the engine idle with no result, and the next search is exact."""
    p = build.params()
    P, limit = p["P"], p["LimitMax"]
    await clock.start(dut)
    bench = Bench(dut, P)
    rng = np.random.default_rng(8)
    q = match_dv.records(match_dv.rand_desc(rng, 1), [1], [2])[0]
    bench.bank = []
    bench.config(_cfg())
    res = await bench.query(q, 0)
    assert not res.match and res.d1 == INF and res.cycles == 2
    bank = match_dv.rand_desc(rng, limit)
    bench.load(match_dv.records(bank, rng.integers(0, 2048, limit), rng.integers(0, 2048, limit)))
    bench.config(_cfg())
    dut.q_valid_i.value = 1
    dut.q_record_i.value = match_dv.rec_int(q)
    await FallingEdge(dut.clk_i)
    dut.q_valid_i.value = 0
    for _ in range(limit // P // 2):
        await FallingEdge(dut.clk_i)
    clock.hold_reset(dut)
    await Timer(3, unit="ns")
    assert int(dut.q_ready_o.value) == 1 and int(dut.rd_en_o.value) == 0
    await FallingEdge(dut.clk_i)
    clock.release_reset(dut)
    for _ in range(30):
        await FallingEdge(dut.clk_i)
        assert int(dut.res_valid_o.value) == 0, "a search cut by reset produced a result"
    await _check_group(bench, rng, bank, match_dv.near_desc(rng, bank[:3], 5), _cfg(), "after")


def test_match_engine() -> None:
    """REQ-MATCH-4..7: P = 4 and P = 1 ways."""
    for p in PARAMS:
        build.run(TOP, SRCS, "test_match_engine", DV, p)


def test_lint() -> None:
    """Verilator -Wall clean (REQ-MATCH-4..7), P = 1, 2, 4, 8 and the defaults; also with
    Tmr = 1 (REQ-HARD-1)."""
    tmr = [{"LimitMax": 64, "P": 4, "Tmr": 1}, {"Tmr": 1}]
    for p in [{}, *PARAMS, {"LimitMax": 64, "P": 2}, {"LimitMax": 64, "P": 8}, *tmr]:
        build.lint(TOP, SRCS, p)
