"""match_kp_filter: framing, repair, suppression, limit, slots, bank writes.

REQ-KPS-1..3, REQ-MATCH-1..3.

The reference is MatchCore (framing and repair) and matcher.select inside it
(suppression and limit); the engine and the transmitter are emulated.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cocotb
import numpy as np
import pytest
from cocotb.triggers import FallingEdge, Timer

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.match.dv import match_dv
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Beat, Kind, MatchCore
from siftqual.model.matcher import select

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "match_kp_filter"
SRCS = match_dv.sources()
PARAMS = [{"LimitMax": 64}]


@dataclass
class Seen:
    """What the filter did, as the emulated engine and transmitter saw it."""

    writes: list[tuple[int, int, int]] = field(default_factory=list)  #: bank, slot, record
    queries: list[tuple[int, int]] = field(default_factory=list)  #: slot, record
    closes: list[tuple[int, ...]] = field(default_factory=list)
    errors: int = 0
    sofs: int = 0


class Bench:
    """Emulated banks (the read-back one cycle after fetch_o, as match_top's),
    engine (random latency, sometimes not ready) and close handshake."""

    def __init__(self, dut: Any, seed: int) -> None:
        self.dut = dut
        self.rng = random.Random(seed)
        self.seen = Seen()
        self.busy = 0  # engine cycles left; res_valid when it reaches 1
        self.close_wait = -1
        self.bank: dict[tuple[int, int], int] = {}
        self.fetch: tuple[int, int] | None = None  # read-back due next cycle
        dut.q_ready_i.value = 1
        dut.fetch_valid_i.value = 0
        dut.fetch_data_i.value = 0
        dut.kp_score_i.value = 0
        dut.res_valid_i.value = 0
        dut.close_done_i.value = 0
        dut.kp_valid_i.value = 0
        dut.kp_kind_i.value = 0
        dut.kp_data_i.value = 0
        cocotb.start_soon(self._loop())

    def clear(self) -> None:
        """Forget everything (after a reset)."""
        self.seen = Seen()
        self.busy = 0
        self.close_wait = -1
        self.bank = {}
        self.fetch = None

    async def _loop(self) -> None:
        dut, rng = self.dut, self.rng
        while True:
            await FallingEdge(dut.clk_i)
            seen = self.seen
            if int(dut.stream_err_o.value):
                seen.errors += 1
            if int(dut.sof_o.value):
                seen.sofs += 1
            if int(dut.wr_en_o.value):
                w = (int(dut.cur_bank_o.value), int(dut.wr_slot_o.value), int(dut.wr_data_o.value))
                seen.writes.append(w)
                self.bank[w[:2]] = w[2]
            # Bank read-back: the word of the slot asked for in the previous cycle.
            dut.fetch_valid_i.value = int(self.fetch is not None)
            if self.fetch is not None:
                dut.fetch_data_i.value = self.bank.get(self.fetch, 0)
            self.fetch = None
            if int(dut.fetch_o.value):
                self.fetch = (int(dut.cur_bank_o.value), int(dut.fetch_slot_o.value))
            # Engine: a result pulse ends a search; a new one starts on a handshake.
            dut.res_valid_i.value = int(self.busy == 1)
            if self.busy:
                self.busy -= 1
                dut.q_ready_i.value = int(self.busy == 0)
            else:
                ready = rng.random() < 0.8
                dut.q_ready_i.value = int(ready)
                if ready and int(dut.q_valid_o.value):
                    seen.queries.append((int(dut.q_slot_o.value), int(dut.q_record_o.value)))
                    self.busy = rng.randint(1, 6)
                    dut.q_ready_i.value = 1  # high in the accepting cycle only
            # Transmitter: close_done a few cycles after close.
            dut.close_done_i.value = 0
            if int(dut.close_o.value):
                if self.close_wait < 0:
                    self.close_wait = rng.randint(0, 5)
                    seen.closes.append(
                        (
                            int(dut.meta_o.value),
                            int(dut.kp_in_o.value),
                            int(dut.kp_suppressed_o.value),
                            int(dut.kp_over_limit_o.value),
                            int(dut.kp_stored_o.value),
                            int(dut.prev_count_o.value),
                            int(dut.cur_bank_o.value),
                        )
                    )
                    assert int(dut.kp_ready_o.value) == 0
                if self.close_wait == 0:
                    dut.close_done_i.value = 1
                    self.close_wait = -1
                else:
                    self.close_wait -= 1


def expected(beats: list[Beat], cfg: PipelineConfig, limit_max: int) -> tuple[MatchCore, Seen]:
    """What the filter must do on ``beats``: from MatchCore's frames."""
    core = MatchCore(cfg, feature_limit_max=limit_max)
    core.feed_all(beats)
    exp = Seen(errors=core.counters["kp_stream_errors"])
    prev_count = 0
    for n, fr in enumerate(core.frames):
        tx = fr.tx
        meta = (tx.frame_count << 32) | (tx.block_id << 16) | tx.flags
        exp.closes.append(
            (meta, tx.kp_in, tx.kp_suppressed, tx.kp_over_limit, tx.kp_stored, prev_count, n % 2)
        )
        for i, s in fr.admitted:
            exp.writes.append((n % 2, s, match_dv.rec_int(fr.inputs[i])))
        for s, rec in enumerate(fr.stored):  # read back from the bank: unflagged
            if prev_count:
                exp.queries.append((s, match_dv.rec_int(rec)))
        prev_count = tx.kp_stored
    return core, exp


def clustered(rng: np.random.Generator, n: int, span: int) -> tuple[np.ndarray, np.ndarray]:
    """Coordinates in a few clusters so that suppression happens at every radius."""
    cx, cy = rng.integers(0, 2048 - span, 2)
    return cx + rng.integers(0, span, n), cy + rng.integers(0, span, n)


def frame_records(rng: np.random.Generator, n: int, span: int = 40) -> np.ndarray:
    x, y = clustered(rng, n, span)
    return match_dv.records(match_dv.rand_desc(rng, n), x, y, rng)


async def run_stream(
    bench: Bench,
    beats: list[Beat],
    cfg: PipelineConfig,
    seed: int,
    gap: float = 0.3,
) -> None:
    """Reset, stream ``beats``, compare everything with the model."""
    dut = bench.dut
    limit_max = build.params()["LimitMax"]
    cfg, _ = cfg.clamped()
    cfg = cfg.replace(feature_limit=min(cfg.feature_limit, limit_max))
    dut.cfg_i.value = match_dv.cfg_int(cfg)
    clock.hold_reset(dut)
    await Timer(3, unit="ns")
    bench.clear()
    clock.release_reset(dut)
    await FallingEdge(dut.clk_i)
    # A beat waits for the budget's scan (feature_limit slots once full), the read-back
    # and the emulated engine (up to 6 cycles, ready 80 %), and the gaps.
    per_beat = (14 + cfg.feature_limit) / (1 - gap)
    watchdog.expect(watchdog.bound(len(beats) * per_beat + 20), f"{len(beats)} beats")
    await match_dv.drive_beats(dut, beats, random.Random(seed), gap)
    _, exp = expected(beats, cfg, limit_max)
    # The last frame's searches run after its EOF (the watchdog bounds them too).
    while len(bench.seen.closes) < len(exp.closes) or not int(dut.kp_ready_o.value):
        await FallingEdge(dut.clk_i)
    for _ in range(20):
        await FallingEdge(dut.clk_i)
    got = bench.seen
    for k, (g, e) in enumerate(zip(got.closes, exp.closes, strict=False)):
        assert g == e, f"frame {k}: close (meta, in, supp, over, stored, prev, bank) {g} != {e}"
    assert len(got.closes) == len(exp.closes), f"{len(got.closes)} closes, model {len(exp.closes)}"
    for k, (g, e) in enumerate(zip(got.writes, exp.writes, strict=False)):
        assert g == e, f"bank write {k}: (bank, slot) {g[:2]} vs {e[:2]}, data equal {g[2] == e[2]}"
    assert len(got.writes) == len(exp.writes)
    assert got.queries == exp.queries, "queries to the engine differ"
    assert got.errors == exp.errors, f"{got.errors} stream errors, model {exp.errors}"
    assert int(dut.kp_ready_o.value) == 1 and int(dut.close_o.value) == 0


@watchdog.test()
async def suppression_and_limit(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-2, REQ-MATCH-3, REQ-MATCH-1: every radius 0..15 on clustered keypoints,
    limits below, at and above the count (and above LimitMax); fates, slots, bank
    writes and bank alternation equal matcher.select / MatchCore."""
    await clock.start(dut)
    bench = Bench(dut, 1)
    rng = np.random.default_rng(1)
    for radius in range(16):
        limit = [1, 5, 12, 64, 100, 20][radius % 6]
        frames = [
            frame_records(rng, int(rng.integers(0, 40)), span=10 + 4 * radius) for _ in range(3)
        ]
        cfg = PipelineConfig(width=256, height=192, suppress_radius=radius, feature_limit=limit)
        await run_stream(bench, match_dv.kp_beats(frames), cfg, seed=radius)


@watchdog.test()
async def select_corners(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-2, REQ-MATCH-3: distance exactly r and r+1 in x, y and diagonal (r^2
    boundary: (3,4) at r = 5 suppressed, (4,4) not); the history holds the last 16
    candidates, not suppressed ones, also once the bank is full; exactly the limit;
    everything suppressed."""
    await clock.start(dut)
    bench = Bench(dut, 2)
    rng = np.random.default_rng(2)
    base = 1000
    pts = [
        (0, 0),
        (5, 0),
        (0, 6),
        (3, 4),
        (50, 50),
        (54, 54),  # r = 5: (5,0) and (3,4) suppressed
    ]
    # 17 far-apart stored points, then one near the second (the oldest still in
    # the 16-deep history: suppressed) and one near the first (out of it: stored).
    ring = [(100 * k, 1500) for k in range(17)]
    pts += [*ring, (101, 1501), (1, 1501)]
    x = np.array([base + a for a, _ in pts]) % 2048
    y = np.array([b for _, b in pts])
    recs = match_dv.records(match_dv.rand_desc(rng, len(pts)), x, y, rng)
    fate, _ = select(x, y, np.zeros(len(x), np.int64), 0, 30, 5)
    assert fate[1] == 1 and fate[3] == 1 and fate[2] == 0
    assert fate[-2] == 1 and fate[-1] == 0
    cfg = PipelineConfig(width=256, height=192, suppress_radius=5, feature_limit=30)
    await run_stream(bench, match_dv.kp_beats([recs]), cfg, seed=1)
    # Exactly the limit, then one more; frozen history after the frame is full.
    n = 12
    same = match_dv.records(match_dv.rand_desc(rng, n), np.arange(n) * 40, np.zeros(n, int), rng)
    more = np.concatenate([same, same[:2]])  # last two: one near history -> suppressed
    for limit in (n, n - 1):
        cfg = PipelineConfig(width=256, height=192, suppress_radius=2, feature_limit=limit)
        await run_stream(bench, match_dv.kp_beats([same, more]), cfg, seed=limit)
    # Everything suppressed after the first.
    pile = match_dv.records(match_dv.rand_desc(rng, 20), np.full(20, 7), np.full(20, 9), rng)
    cfg = PipelineConfig(width=256, height=192, suppress_radius=1, feature_limit=64)
    await run_stream(bench, match_dv.kp_beats([pile, pile]), cfg, seed=3)


@watchdog.test()
async def second_orientations(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-2, REQ-ORI-5: a KP with bit 1799 set takes the decision of the KP
    before it and stays out of the history: after a candidate, after a suppressed
    KP, as the frame's first KP (compared), in a run of seconds, with 16 places and
    their seconds in the history; random marks on clustered streams at every radius."""
    await clock.start(dut)
    bench = Bench(dut, 11)
    rng = np.random.default_rng(11)
    # kp 1 follows a candidate at its own place; kp 3 follows kp 2, which kp 0
    # suppresses; kp 5 is a second in a run of seconds.
    x = np.array([10, 10, 12, 500, 900, 900, 901])
    y = np.array([10, 10, 11, 500, 900, 900, 900])
    sec = np.array([0, 1, 0, 1, 0, 1, 1])
    frame = match_dv.records(match_dv.rand_desc(rng, x.size), x, y, rng, sec)
    first = match_dv.records(match_dv.rand_desc(rng, 2), [5, 6], [5, 5], rng, [1, 1])
    fate, _ = select(x, y, np.zeros(x.size, np.int64), 0, 64, 3, sec)
    assert fate.tolist() == [0, 0, 1, 1, 0, 0, 0]
    # 16 places each with its second, then one next to the first place: suppressed.
    hx = np.append(np.repeat(np.arange(16) * 100, 2), 1)
    hsec = np.append(np.tile([0, 1], 16), 0)
    hist = match_dv.records(match_dv.rand_desc(rng, hx.size), hx, np.full(hx.size, 1500), rng, hsec)
    cfg = PipelineConfig(width=256, height=192, suppress_radius=3, feature_limit=64)
    await run_stream(bench, match_dv.kp_beats([frame, first, hist]), cfg, seed=11)
    # Random marks (a third of the KPs) on clustered streams, every radius, small limits.
    for radius in range(0, 16, 3):
        frames = []
        for _ in range(3):
            n = int(rng.integers(1, 40))
            cx, cy = clustered(rng, n, 10 + 4 * radius)
            marks = (rng.random(n) < 0.35).astype(np.int64)
            frames.append(match_dv.records(match_dv.rand_desc(rng, n), cx, cy, rng, marks))
        limit = [64, 7, 20][radius % 3]
        cfg = PipelineConfig(width=256, height=192, suppress_radius=radius, feature_limit=limit)
        await run_stream(bench, match_dv.kp_beats(frames), cfg, seed=100 + radius)


@watchdog.test()
async def feature_budget(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-3, REQ-KPS-1: random scores (with ties) over 8 bands of rows; every
    limit from 1 to LimitMax; bands starved, crowded and empty; the victim, the
    guarantee, the slot writes and the read-back order equal the model's."""
    await clock.start(dut)
    bench = Bench(dut, 7)
    rng = np.random.default_rng(7)
    limit_max = build.params()["LimitMax"]
    # (limit, rows, spread): spread keypoints cover every band evenly, which
    # with limit < 8 leaves a full bank with no victim (every band at G = 1).
    cases = [
        (1, 0, False),
        (16, 192, False),
        (17, 1088, False),
        (40, 192, False),
        (limit_max, 1088, False),
        (33, 0, False),
        (64, 2048, False),
        (5, 192, True),
        (7, 1088, True),
    ]
    for k, (limit, rows, spread) in enumerate(cases):
        frames, scores = [], []
        for _ in range(3):
            n = int(rng.integers(limit // 2, 2 * limit + 20))
            # most keypoints in the top rows, a few below, some bands empty
            u = rng.random(n) ** (1 if spread else 2)
            y = np.minimum((u * max(rows, 64)).astype(np.int64), 2047)
            x = rng.integers(0, 2048, n)
            frames.append(match_dv.records(match_dv.rand_desc(rng, n), x, y, rng))
            scores.append(match_dv.rand_scores(rng, n, levels=[4096, 16][k % 2]))
        cfg = PipelineConfig(width=256, height=192, suppress_radius=k % 3, feature_limit=limit)
        beats = match_dv.kp_beats(frames, scores=scores, rows=rows)
        await run_stream(bench, beats, cfg, seed=k)
    # Each band in turn holds the whole bank: its counter reaches limit_max (and the
    # next frame's start clears it).
    frames, scores = [], []
    rows = 1024
    for b in [*range(8), 0]:
        n = limit_max + 9
        y = rng.integers(b * rows // 8, (b + 1) * rows // 8, n)
        x = rng.integers(0, 2048, n)
        frames.append(match_dv.records(match_dv.rand_desc(rng, n), x, y, rng))
        scores.append(match_dv.rand_scores(rng, n, levels=4096))
    cfg = PipelineConfig(width=256, height=192, suppress_radius=0, feature_limit=limit_max)
    await run_stream(bench, match_dv.kp_beats(frames, scores=scores, rows=rows), cfg, seed=99)


@watchdog.test()
async def malformed_streams(dut) -> None:  # noqa: ANN001
    """REQ-KPS-1, REQ-KPS-2, REQ-KPS-4: KP/EOF before any SOF, KP/EOF after EOF, reserved
    beats (also inside a frame), SOF inside a frame (closes it with its own SOF flags,
    then opens the new one), empty frames, EOF flags OR-ed into the SOF's (a dropped
    EOF's never); each repaired event counts once, nothing hangs."""
    await clock.start(dut)
    bench = Bench(dut, 3)
    rng = np.random.default_rng(3)
    a, b, c = (frame_records(rng, k) for k in (7, 0, 9))
    rsv = Beat(Kind.RESERVED, record=bytes(225))
    beats = [
        Beat.kp(a[0]),
        Beat.eof(0x0010),  # outside a frame: dropped, its flags too
        rsv,
        Beat.sof(5, 6, 1),
        *(Beat.kp(r) for r in a[:4]),
        rsv,
        *(Beat.kp(r) for r in a[4:]),
        Beat.sof(6, 7, 0),  # closes frame 5 with flags 1
        *(Beat.kp(r) for r in c),
        Beat.eof(0xA5A4),
        Beat.kp(c[0]),
        Beat.eof(0x0004),
        Beat.sof(7, 8, 2),
        Beat.eof(0x5A5B),  # empty frame, flags 0x5A5B
        Beat.sof(11, 12, 0xFFFF),
        *(Beat.kp(r) for r in c),
        Beat.eof(0xFFFF),
        Beat.sof(8, 9, 0x0100),
        Beat.sof(9, 10, 0),  # closes an empty frame with flags 0x0100
        *(Beat.kp(r) for r in a),
        # SOFs that close a frame with every SOF field bit 1, then 0: the held SOF
        # (the frame that opens after the close) takes every value of its fields
        Beat.sof(0xFFFF, 0xFFFF, 0xFFFF, 0xFFF),
        *(Beat.kp(r) for r in c),
        Beat.sof(0, 0, 0, 0),
        *(Beat.kp(r) for r in a),
        Beat.sof(0x5555, 0xAAAA, 0x5555, 0xAAA),
        *(Beat.kp(r) for r in c),
        Beat.sof(0xAAAA, 0x5555, 0xAAAA, 0x555),
        *(Beat.kp(r) for r in a),
        Beat.sof(10, 11, 3),  # stream ends inside a frame: never closed
    ]
    del b
    cfg = PipelineConfig(width=256, height=192, suppress_radius=2, feature_limit=40)
    await run_stream(bench, beats, cfg, seed=4, gap=0.0)
    assert int(dut.frame_open_o.value) == 1


@watchdog.test()
async def reset_mid_frame(dut) -> None:  # noqa: ANN001
    """REQ-KPS-3: a reset in the middle of a frame (during a search) returns every state to
    its reset value: no frame open, prev_valid 0, bank 0; the next stream is exact."""
    await clock.start(dut)
    rng = np.random.default_rng(4)
    frames = [frame_records(rng, 20, 2000) for _ in range(2)]
    cfg = PipelineConfig(width=256, height=192, suppress_radius=1, feature_limit=64)
    bench = Bench(dut, 5)
    dut.cfg_i.value = match_dv.cfg_int(cfg)
    beats = match_dv.kp_beats(frames)
    watchdog.expect(watchdog.bound(len(beats) * 10), f"{len(beats) - 8} beats before the reset")
    await match_dv.drive_beats(dut, beats[: len(beats) - 8])
    assert int(dut.prev_valid_o.value) == 1 and int(dut.frame_open_o.value) == 1
    clock.hold_reset(dut)
    await Timer(2, unit="ns")
    for sig in ("prev_valid_o", "frame_open_o", "cur_bank_o", "close_o", "prev_count_o"):
        assert int(getattr(dut, sig).value) == 0, f"{sig} not reset"
    assert int(dut.kp_ready_o.value) == 1
    await run_stream(bench, match_dv.kp_beats(frames), cfg, seed=6)


def test_match_kp_filter() -> None:
    """REQ-KPS-1..3, REQ-MATCH-1..3."""
    for p in PARAMS:
        build.run(TOP, SRCS, "test_match_kp_filter", DV, p)


def test_lint() -> None:
    """Verilator -Wall clean (REQ-KPS-1..3, REQ-MATCH-1..3), also with Tmr = 1 (REQ-HARD-1)."""
    for p in [{}, *PARAMS, {"LimitMax": 64, "Tmr": 1}]:
        build.lint(TOP, SRCS, p)
