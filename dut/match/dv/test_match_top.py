"""match_top: keypoint beats in, Ethernet frames out, bit-exact against MatchCore.

Every output Ethernet frame is compared byte for byte with the model's (the
first mismatch is reported with the image frame, the packet within it and the
byte offset and field), and the status counters read through the register
port are compared with MatchCore.counters.  REQ-KPS-1..3, REQ-MATCH-1..8,
REQ-TX-1..9, REQ-STAT-1, REQ-REG-1, REQ-REG-2, REQ-SYS-3.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cocotb
import cv2
import numpy as np
import pytest
from cocotb.handle import HierarchyArrayObject, HierarchyObject
from cocotb.triggers import FallingEdge
from skimage import data

from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.dv import build, clock, diff, regs, watchdog
from siftqual.dut.dv.axis import AxisSink
from siftqual.dut.dv.fcov import FunctionalCoverage, export_run
from siftqual.dut.match.dv import match_dv
from siftqual.ground import variants
from siftqual.ground.regmap import COUNTER_REGS, REG
from siftqual.model import secded
from siftqual.model.config import PipelineConfig
from siftqual.model.constants import DESC_LEN
from siftqual.model.match_core import Beat, Kind, MatchCore
from siftqual.model.pipeline import FramePipeline
from siftqual.model.tx import Transmitter
from siftqual.model.types import RxFrame

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

reg_read, reg_write = regs.read, regs.write

DV = Path(__file__).resolve().parent
TOP = "match_top"
SRCS = match_dv.sources()
#: Build configurations: the small ones run every test, the default build one.
BUILDS = {
    "p4": {"LimitMax": 64, "P": 4},
    "p1": {"LimitMax": 64, "P": 1},
    "default": {},
    # The hardened variant (siftqual/variants.py) with its internals open to VPI
    # for the upset tests.
    "p4-hardened": {"LimitMax": 64, "P": 4, **variants.parameters("hardened")},
}
SMALL = PipelineConfig(width=320, height=240)


# ---- the bench ---------------------------------------------------------------


class EthMonitor(AxisSink):
    """Random tready; collects Ethernet frames; checks the AXI4-Stream hold rule.

    The library's sink (siftqual.dut.dv.axis) on the ``eth_*`` ports, on its
    own falling-edge loop, seeded; a reset cuts the frame in progress.
    """

    def __init__(self, dut: Any, seed: int) -> None:
        super().__init__(dut, "eth", random.Random(seed))
        self.start()


class Predictor:
    """MatchCore with register changes that take effect at a SOF (REQ-REG-2)."""

    def __init__(self, cfg: PipelineConfig, limit_max: int) -> None:
        self.limit_max = limit_max
        self.core = MatchCore(cfg, feature_limit_max=limit_max)

    def reconfigure(self, cfg: PipelineConfig) -> None:
        """New registers from the next frame on: call right after feeding its SOF."""
        core = self.core
        new = MatchCore(cfg, feature_limit_max=self.limit_max)
        core.counters["stat_cfg_clamped"] += new.counters["stat_cfg_clamped"]
        old_tx = core.tx
        core.cfg = new.cfg
        core.matcher.cfg = new.cfg
        core.tx = Transmitter(new.cfg)
        core.tx.identification = old_tx.identification
        core.tx.packets_sent = old_tx.packets_sent
        core.tx.bytes_sent = old_tx.bytes_sent


@dataclass
class Step:
    """Part of a run: beats, then optional register writes (during the stream)."""

    beats: list[Beat]
    cfg: PipelineConfig | None = None  #: written after these beats, sampled at the next SOF


def first_mismatch(got: list[bytes], pred: Predictor) -> str | None:
    """The first output difference, named by image frame, packet, byte offset and field."""
    exp = [
        (fi, pi, pkt) for fi, fr in enumerate(pred.core.frames) for pi, pkt in enumerate(fr.packets)
    ]

    def where(k: int) -> str:
        return f"Ethernet frame {k}: image frame {exp[k][0]}, packet {exp[k][1]}"

    return diff.packets([pkt for _, _, pkt in exp], got, where)


def expect_stream(
    beats: list[Beat], cfg: PipelineConfig, p_ready: float = 1.0, gap: float = 0.0, what: str = ""
) -> None:
    """State the watchdog's bound for streaming ``beats`` and draining the output."""
    p = build.params()
    timing = match_dv.stream_timing(
        beats, cfg, int(p.get("LimitMax", 4096)), int(p.get("P", 1)), p_ready, gap
    )
    watchdog.expect(watchdog.bound(timing.cycles), what or f"{len(beats)} beats")


async def program(dut: Any, cfg: PipelineConfig) -> None:
    await regs.program(dut, cfg)


async def wait_idle(dut: Any, mon: EthMonitor, limit: int = 400_000) -> None:
    """Until no frame is open, nothing is being sent and the output has been quiet."""
    for _ in range(limit):
        status = await reg_read(dut, REG["STATUS"])
        if status & 0x5 == 0 and mon.quiet > 8 and int(dut.kp_ready_o.value):
            return
    raise AssertionError("the core did not go idle")


#: Reset in the middle of a run: low from just after a falling edge to the next one.
MID_RUN = clock.ResetShape(hold_ns=3, hold_falls=1, settle_falls=1)


async def reset(dut: Any, mon: EthMonitor | None = None) -> None:
    if mon is not None:
        mon.cut()
    await clock.reset(dut, MID_RUN, ("kp_valid_i", "reg_we_i"))


async def run_case(
    dut: Any,
    mon: EthMonitor,
    cfg: PipelineConfig,
    steps: list[Step],
    p_ready: float = 1.0,
    gap: float = 0.0,
    seed: int = 1,
    what: str = "",
    upsets: bool = False,
) -> Predictor:
    """Reset, program ``cfg``, stream the steps, compare bytes and counters.

    Also the hardened-variant registers (REQ-HARD-7): HW_VARIANT, STATUS bit 3
    clear and, unless ``upsets`` were injected, the ECC/TMR counters at the
    model's 0.
    """
    limit_max = build.params().get("LimitMax", 4096)
    await reset(dut, mon)
    mon.frames = []
    mon.p_ready = p_ready
    assert await reg_read(dut, REG["ID"]) == 0x53510001
    await program(dut, cfg)
    pred = Predictor(cfg, limit_max)
    rng = random.Random(seed)
    pending: PipelineConfig | None = None
    expect_stream([b for st in steps for b in st.beats], cfg, p_ready, gap, what)
    for st in steps:
        await match_dv.drive_beats(dut, st.beats, rng, gap)
        for b in st.beats:
            pred.core.feed(b)
            if b.kind == Kind.SOF and pending is not None:
                pred.reconfigure(pending)
                pending = None
        if st.cfg is not None:
            await program(dut, st.cfg)
            pending = st.cfg
    await wait_idle(dut, mon)
    diff = first_mismatch(mon.frames, pred)
    assert diff is None, f"{what}: {diff}"
    got = await regs.read_counters(dut)
    assert got == pred.core.counters, f"{what}: counters {got} != model {pred.core.counters}"
    assert await reg_read(dut, REG["HW_VARIANT"]) == match_dv.hw_variant()
    if not upsets:
        hard = await regs.read_hardened(dut)
        assert hard == pred.core.hardened, f"{what}: {hard} != model {pred.core.hardened}"
        assert await reg_read(dut, REG["STATUS"]) & 0x8 == 0, f"{what}: ECC fatal set"
    c = pred.core.counters
    dut._log.info(
        f"{what}: {len(mon.frames)} Ethernet frames of {c['frames_out']} image frames equal "
        f"({c['kp_stored']} keypoints, {c['matches_out']} matches); counters equal"
    )
    return pred


# ---- stimulus ----------------------------------------------------------------


def _scaled(name: str, long_side: int = 420) -> np.ndarray:
    img = getattr(data, name)()
    h, w = img.shape[:2]
    s = long_side / max(h, w)
    return cv2.resize(img, (round(w * s), round(h * s)), interpolation=cv2.INTER_AREA)


def image_stream(
    name: str, shifts: list[tuple[int, int]], cfg: PipelineConfig, block0: int = 1
) -> tuple[list[Beat], list[np.ndarray]]:
    """The model pipeline on mosaics of one photograph moved by ``shifts``; every
    detection (stored or not) becomes a KP beat in stream order (REQ-KP-6)."""
    big = _scaled(name)
    W, H = cfg.width, cfg.height
    pipe = FramePipeline(cfg)
    beats: list[Beat] = []
    matches: list[np.ndarray] = []
    for k, (dx, dy) in enumerate(shifts):
        f = np.ascontiguousarray(big[20 + dy : 20 + dy + H, 40 + dx : 40 + dx + W])
        res = pipe.process(RxFrame(k, block0 + k, k % 3, mosaic_rggb(f)))
        beats.extend(res.beats())
        matches.append(res.tx.matches)
    return beats, matches


def random_frames(
    rng: np.random.Generator,
    counts: list[int],
    span: int = 2000,
    relate: float = 0.7,
    spread: int = 30,
) -> list[np.ndarray]:
    """Frames of random descriptors, each frame's mostly noisy copies of the previous."""
    frames: list[np.ndarray] = []
    prev: np.ndarray | None = None
    for n in counts:
        d = match_dv.rand_desc(rng, n)
        if prev is not None and len(prev) and n:
            take = rng.random(n) < relate
            src = prev[rng.integers(0, len(prev), n)]
            d = np.where(take[:, None], match_dv.near_desc(rng, src, spread), d)
        x, y = rng.integers(0, span, n), rng.integers(0, span, n)
        frames.append(match_dv.records(d, x, y, rng))
        prev = d
    return frames


def unit(v: int) -> np.ndarray:
    """A descriptor at L1 distance ``v`` from zero."""
    d = np.zeros(DESC_LEN, np.int64)
    for i in range(DESC_LEN):
        d[i] = min(8191, v)
        v -= int(d[i])
    return d


def recs(descs: list[np.ndarray], rng: np.random.Generator) -> np.ndarray:
    n = len(descs)
    return match_dv.records(np.stack(descs), np.arange(n) * 37 % 2048, np.arange(n) * 11, rng)


# ---- cocotb tests ------------------------------------------------------------


@watchdog.test()
async def real_images(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-1..8, REQ-TX-1..9, REQ-STAT-1: the model pipeline's keypoint streams of
    shifted real photographs (astronaut, chelsea), over the limit, with suppression and
    output backpressure; bytes and counters equal MatchCore."""
    await clock.start(dut)
    mon = EthMonitor(dut, 1)
    limit_max = build.params().get("LimitMax", 4096)
    for name, radius, limit, p_ready in (("astronaut", 6, 48, 0.6), ("chelsea", 3, 64, 1.0)):
        cfg = SMALL.replace(
            suppress_radius=radius, feature_limit=min(limit, limit_max), ratio_enable=limit < 64
        )
        beats, matches = image_stream(name, [(0, 0), (6, 4), (9, -3)], cfg)
        pred = await run_case(dut, mon, cfg, [Step(beats)], p_ready=p_ready, what=name)
        # The whole chain's matcher agrees with the stream-level model, and matches exist.
        for got, fr in zip(matches, pred.core.frames, strict=True):
            assert (got == fr.tx.matches).all()
        assert pred.core.counters["matches_out"] > 20


@watchdog.test()
async def random_streams(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-1..8, REQ-TX-6, REQ-STAT-1: random descriptors, related frames; first
    frame, empty frames, exactly the limit, beyond it, everything suppressed; ratio test
    on and off; small tx_max_payload (one keypoint per packet) and the largest."""
    await clock.start(dut)
    mon = EthMonitor(dut, 2)
    limit_max = build.params().get("LimitMax", 4096)
    rng = np.random.default_rng(2)
    lim = min(20, limit_max)
    counts = [lim, 0, lim + 5, lim, 3, 0, 0, 17]
    frames = random_frames(rng, counts)
    # Everything after the first suppressed: one coordinate for a whole frame.
    pile = random_frames(rng, [12])[0].copy()
    pile[:, 0:4] = pile[0, 0:4]  # bytes 0..3 hold bits 1799..1768: X, Y and the flags
    frames.insert(4, pile)
    cases = [
        SMALL.replace(feature_limit=lim, suppress_radius=2, match_threshold=9000),
        SMALL.replace(feature_limit=lim, ratio_enable=True, ratio_q8=230, tx_max_payload=241),
        SMALL.replace(feature_limit=lim, suppress_radius=0, tx_max_payload=2047),
    ]
    for k, cfg in enumerate(cases):
        await run_case(
            dut,
            mon,
            cfg,
            [Step(match_dv.kp_beats(frames))],
            p_ready=0.5 if k == 1 else 1.0,
            gap=0.2,
            seed=k,
            what=f"case {k}",
        )


@watchdog.test()
async def corners(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-5, REQ-MATCH-6, REQ-MATCH-7: distances at threshold-1/threshold/
    threshold+1, equal descriptors in the bank (ties to the lowest slot, d2 = d1 fails
    the ratio test), a one-keypoint bank (d2 none passes it)."""
    await clock.start(dut)
    mon = EthMonitor(dut, 3)
    rng = np.random.default_rng(3)
    thr = 6000
    zero = unit(0)
    far = [unit(20000 + 3000 * k) for k in range(4)]
    bank = [zero, unit(40000), zero, unit(40000), *far]  # slots 0/2 and 1/3 tie
    queries = [unit(thr - 1), unit(thr), unit(thr + 1), zero, unit(40001)]
    frames = [recs(bank, rng), recs(queries, rng), recs([unit(thr)], rng), recs([zero], rng)]
    for ratio in (False, True):
        cfg = SMALL.replace(match_threshold=thr, ratio_enable=ratio, suppress_radius=0)
        await run_case(dut, mon, cfg, [Step(match_dv.kp_beats(frames))], what=f"ratio {ratio}")
    # 0 and the largest threshold.
    for t in (0, (1 << 18) - 1):
        cfg = SMALL.replace(match_threshold=t, suppress_radius=0)
        await run_case(dut, mon, cfg, [Step(match_dv.kp_beats(frames))], what=f"thr {t}")


@watchdog.test()
async def long_run(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-1, REQ-TX-1, REQ-TX-3, REQ-TX-9, REQ-KPS-4: 22 frames in a row (banks
    swap, frame n overwrites n-2, prev_count follows), frame_count/block_id wrap, IPv4
    identification continues, random backpressure and input gaps; frame flags on SOF
    only, on EOF only, on both and on neither (headers and record bit 1798)."""
    await clock.start(dut)
    mon = EthMonitor(dut, 4)
    rng = np.random.default_rng(4)
    counts = [int(c) for c in rng.integers(0, 9, 22)]
    counts[5] = 0
    frames = random_frames(rng, counts, relate=0.8)
    meta = [
        ((0xFFFE + k) & 0xFFFF, (0xFFFD + k) & 0xFFFF, k & 0x15 if k % 2 else 0) for k in range(22)
    ]
    eof_flags = [(k >> 1) & 0x0B | (0x8000 if k == 21 else 0) for k in range(22)]
    cfg = SMALL.replace(feature_limit=6, suppress_radius=1, ratio_enable=True)
    beats = match_dv.kp_beats(frames, meta, eof_flags=eof_flags)
    await run_case(dut, mon, cfg, [Step(beats)], p_ready=0.7, gap=0.3, what="22 frames")


@watchdog.test()
async def malformed(dut) -> None:  # noqa: ANN001
    """REQ-KPS-1, REQ-KPS-2, REQ-KPS-4: KP and EOF before any SOF, reserved beats in and
    out of a frame, SOF without EOF (the open frame is closed and sent with its own SOF
    flags, then the new one opens), KP after EOF, EOF flags on a frame and on dropped
    EOFs; each counted once in KP_STREAM_ERRORS, bytes equal the model."""
    await clock.start(dut)
    mon = EthMonitor(dut, 5)
    rng = np.random.default_rng(5)
    a, b, c = random_frames(rng, [6, 5, 7])
    rsv = Beat(Kind.RESERVED, record=bytes(225))
    beats = [
        Beat.kp(a[0]),
        Beat.eof(0x0001),  # dropped, its flags with it
        rsv,
        Beat.sof(0, 1),
        *(Beat.kp(r) for r in a[:3]),
        rsv,
        *(Beat.kp(r) for r in a[3:]),
        Beat.sof(1, 2, 0x0008),  # SOF without EOF: frame 0 closes unflagged
        *(Beat.kp(r) for r in b),
        Beat.eof(0x0002),  # frame 1: 0x000A
        Beat.kp(b[0]),
        Beat.eof(0x0010),  # dropped
        Beat.sof(2, 3, 4),
        Beat.sof(3, 4),  # closes an empty frame with flags 4
        *(Beat.kp(r) for r in c),
        Beat.eof(0x0001),
    ]
    cfg = SMALL.replace(feature_limit=8, suppress_radius=0)
    pred = await run_case(dut, mon, cfg, [Step(beats)], p_ready=0.6, what="malformed")
    assert pred.core.counters["kp_stream_errors"] == 8
    assert [f.tx.flags for f in pred.core.frames] == [0, 0x000A, 4, 1]


@watchdog.test()
async def reset_mid_frame(dut) -> None:  # noqa: ANN001
    """REQ-KPS-3: reset in the middle of a frame (while searching) and in the middle of a
    packet: no further output of the cut frame, the cut Ethernet frame never ends, then a
    fresh stream is exact (identification from 0, prev_valid 0, counters 0)."""
    await clock.start(dut)
    mon = EthMonitor(dut, 6)
    rng = np.random.default_rng(6)
    frames = random_frames(rng, [10, 10, 10])
    cfg = SMALL.replace(feature_limit=10, suppress_radius=0)
    beats = match_dv.kp_beats(frames)
    for cut_at in ("search", "packet"):
        await reset(dut, mon)
        mon.frames = []
        await program(dut, cfg)
        expect_stream(beats, cfg, what=f"{cut_at}: the stream up to the cut")
        if cut_at == "search":
            await match_dv.drive_beats(dut, beats[:-4])  # frame 2 open, searching
        else:
            await match_dv.drive_beats(dut, beats[:12])  # frame 0's EOF: its packets leave
            for _ in range(400):
                await FallingEdge(dut.clk_i)
            assert len(mon.cur) > 0, "not inside a packet"
        n_before = len(mon.frames)
        await reset(dut, mon)
        for _ in range(50):
            await FallingEdge(dut.clk_i)
        assert len(mon.frames) == n_before and not mon.cur, "output after reset"
        assert await reg_read(dut, REG["STATUS"]) == 0
        assert await regs.read_counters(dut) == dict.fromkeys(COUNTER_REGS, 0)
        await run_case(dut, mon, cfg, [Step(beats)], p_ready=0.8, what=f"after {cut_at}")


@watchdog.test()
async def registers_at_sof(dut) -> None:  # noqa: ANN001
    """REQ-REG-2, REQ-REG-1, REQ-SYS-3: registers written during a frame act from the next
    SOF (threshold, limit, radius, ratio, addresses, ports, payload size); a write that
    saturates counts in CFG_CLAMPED; STATUS shows frame open / prev_valid."""
    await clock.start(dut)
    mon = EthMonitor(dut, 7)
    limit_max = build.params().get("LimitMax", 4096)
    rng = np.random.default_rng(7)
    frames = random_frames(rng, [12, 12, 12, 12])
    beats = match_dv.kp_beats(frames)
    n = len(beats) // 4
    cfg0 = SMALL.replace(feature_limit=min(10, limit_max), suppress_radius=0)
    cfg1 = cfg0.replace(
        match_threshold=4000,
        feature_limit=limit_max + 1,  # saturates to LimitMax, one clamp
        suppress_radius=9,
        tx_src_mac=bytes.fromhex("0a0b0c0d0e0f"),
        tx_dst_ip=bytes([10, 1, 2, 3]),
        tx_src_port=7,
        tx_max_payload=800,
    )
    cfg2 = cfg1.replace(ratio_enable=True, ratio_q8=128, feature_limit=3, tx_max_payload=241)
    steps = [
        Step(beats[: n // 2], cfg1),  # written while frame 0 is open
        Step(beats[n // 2 : n + 3]),
        Step(beats[n + 3 : 3 * n - 1], cfg2),  # frame 2 open, its EOF not yet sent
        Step(beats[3 * n - 1 :]),
    ]
    await run_case(dut, mon, cfg0, steps, what="registers at SOF")
    assert await reg_read(dut, REG["STATUS"]) == 0b010
    assert await reg_read(dut, REG["FEATURE_LIMIT"]) == 3


@watchdog.test()
async def stream_timing(dut) -> None:  # noqa: ANN001
    """REQ-KPS-1, REQ-MATCH-3 (dut/match/README.md timing): a beat that is no candidate
    takes 2 cycles; a candidate 3 while the bank has room, once it is full 4 when the
    victim comes from the bands' held minima and feature_limit + 4 when a band lost its
    minimum since the last scan (frame 0's rising scores admit every candidate, so each
    after the first waits for a scan; frame 1's zero scores drop every one without);
    kp_ready_o stays low from EOF until the FRAME_END's last byte has left (then 2
    cycles to the next beat), the searches running in between."""
    await clock.start(dut)
    mon = EthMonitor(dut, 9)
    rng = np.random.default_rng(9)
    f0, f1 = random_frames(rng, [13, 10])
    f1[4, 0:4] = f1[3, 0:4]  # same coordinates as the keypoint before: suppressed
    scores = [np.arange(1, len(f0) + 1) * 3, np.zeros(len(f1), np.int64)]
    limit = 8
    cfg = SMALL.replace(suppress_radius=1, feature_limit=limit)
    await reset(dut, mon)
    mon.frames, mon.ends = [], []
    await program(dut, cfg)
    beats = match_dv.kp_beats([f0, f1], scores=scores)
    stamps: list[int] = []
    expect_stream(beats, cfg)
    await match_dv.drive_beats(dut, beats, stamps=stamps)
    await wait_idle(dut, mon)
    pred = Predictor(cfg, 64)
    pred.core.feed_all(beats)
    assert first_mismatch(mon.frames, pred) is None
    d = np.diff(stamps).tolist()
    n0 = len(f0)
    want0 = [2] + [2 + c for c in match_dv.budget_cycles(f0, scores[0], 0, cfg)]
    assert want0[1:] == [3] * limit + [4] + [limit + 4] * (n0 - limit - 1), want0
    assert d[: n0 + 1] == want0, f"frame 0: {d[: n0 + 1]}, expected {want0}"
    # The EOF of frame 0 holds the stream until frame 0's FRAME_END has left.
    end0 = mon.ends[len(pred.core.frames[0].packets) - 1]
    assert stamps[n0 + 2] - end0 == 2, f"SOF 1 {stamps[n0 + 2] - end0} cycles after FRAME_END"
    want1 = [2] + [2 + c for c in match_dv.budget_cycles(f1, scores[1], 0, cfg)]
    assert want1[1:] == [3] * 4 + [2] + [3] * 4 + [4], want1  # kp 4 is suppressed
    got = d[n0 + 2 : n0 + 3 + len(f1)]
    assert got == want1, f"frame 1: {got}, expected {want1}"


@watchdog.test()
async def defaults_modest(dut) -> None:  # noqa: ANN001
    """REQ-MATCH-1..8, REQ-TX-1..9, REQ-STAT-1, REQ-SYS-3: a modest real-image stream at the
    registers' reset values, which read back as REQ-SYS-3 says; a FEATURE_LIMIT write above
    LimitMax saturates and counts once.  Run on the default build (LimitMax 4096, P 1)."""
    await clock.start(dut)
    mon = EthMonitor(dut, 8)
    cfg = PipelineConfig(width=256, height=192)
    beats, _ = image_stream("astronaut", [(0, 0), (6, 4), (13, -7)], cfg)
    limit_max = build.params().get("LimitMax", 4096)
    await reset(dut, mon)
    mon.frames = []
    pred = Predictor(cfg, limit_max)  # registers untouched: the core runs at reset values
    expect_stream(beats, cfg, gap=0.1)
    await match_dv.drive_beats(dut, beats, random.Random(8), 0.1)
    pred.core.feed_all(beats)
    await wait_idle(dut, mon)
    mismatch = first_mismatch(mon.frames, pred)
    assert mismatch is None, mismatch
    assert await regs.read_counters(dut) == pred.core.counters
    # REQ-SYS-3 reset values, then one saturating write of FEATURE_LIMIT.
    values = {a: await reg_read(dut, a) for a, _ in match_dv.config_writes(cfg)}
    assert values == dict(match_dv.config_writes(cfg.replace(feature_limit=min(490, limit_max))))
    await reg_write(dut, REG["FEATURE_LIMIT"], limit_max + 1)
    assert await reg_read(dut, REG["FEATURE_LIMIT"]) == limit_max
    assert await reg_read(dut, REG["CFG_CLAMPED"]) == 1


# ---- hardened variant: upsets ----------------------------------------------------

#: Fewer prim_tmr_reg instances with Tmr = 1 than this means the hierarchy walk is
#: broken (one per fault-site class of each module: the P 4 builds have 18 to 24).
MIN_TMR_REGS = 15


def tmr_registers(dut: Any) -> list[tuple[str, Any]]:
    """Every prim_tmr_reg instance built with Tmr = 1, as (path below the top, g_tmr).

    Walks the hierarchy through cocotb handles: modules, generate blocks and
    generate arrays are descended into; a scope named ``g_tmr`` that holds
    ``q0_q`` is a register's triplicated copies.  Sorted by path, so a seeded
    choice among them does not depend on the simulator's iteration order.
    """
    scopes = (HierarchyObject, HierarchyArrayObject)
    top = dut._path + "."
    found: list[tuple[str, Any]] = []
    stack: list[Any] = [dut]
    while stack:
        for child in stack.pop():
            if not isinstance(child, scopes):
                continue
            if child._name == "g_tmr" and child._get("q0_q") is not None:
                path = child._path.removeprefix(top).removesuffix(".g_tmr")
                found.append((path, child))
            else:
                stack.append(child)
    return sorted(found, key=lambda t: t[0])


def _has(name: str) -> bool:
    """Whether the build under test sets parameter ``name`` (Tmr, Ecc)."""
    return bool(build.params().get(name, 0))


async def sample_hardened(dut: Any) -> FunctionalCoverage:
    """The functional covergroup ``hardened`` from the registers as read back.

    Every register is read, whatever the variant: one the variant does not
    have reads 0 (REQ-HARD-7).  The database goes to $SIFTQUAL_COVERAGE_DIR
    when that is set.
    """
    variant = await reg_read(dut, REG["HW_VARIANT"])
    hard = await regs.read_hardened(dut)
    scrub = await reg_read(dut, REG["SCRUB_PASSES"])
    fc = FunctionalCoverage()
    fc.sample_hardened(variant, hard["ecc_corrected"], hard["tmr_mismatch"], scrub)
    db = export_run(fc)
    dut._log.info(
        f"functional coverage hardened: HW_VARIANT {variant}, {hard}, scrub_passes {scrub}"
        + (f" -> {db}" if db is not None else "")
    )
    return fc


class Upsets:
    """Strikes one TMR copy or one stored RAM bit every few cycles while enabled.

    ``ram``: single bits of the ECC-protected bank, FIFO and budget side RAMs (needs Ecc);
    ``tmr``: one bit of one copy of a prim_tmr_reg instance, drawn from a shuffled
    deck of every instance of the design (needs Tmr; found once, by tmr_registers):
    each instance is struck once before any is struck twice, so a short run (one way,
    P 1) still reaches every voter and its mismatch flag.

    One strike per falling edge at most, GAP cycles apart: the struck copy is
    outvoted at once and reloaded at the next rising edge, so each strike makes
    exactly one cycle of TMR mismatch (TMR_MISMATCH == tmr_strikes).
    """

    #: Cycles between two strikes: randrange(*GAP).
    GAP = (20, 60)

    def __init__(self, dut: Any, seed: int, ram: bool = True, tmr: bool = True) -> None:
        self.dut = dut
        self.rng = random.Random(seed)
        self.ram, self.tmr = ram, tmr
        self.on = False
        self.tmr_strikes = 0
        self.ram_strikes = 0
        self.hit: set[tuple[str, int]] = set()  #: RAM words struck (one bit each)
        self.struck: set[str] = set()  #: TMR registers struck (paths)
        self._deck: list[tuple[str, Any]] = []
        p = build.params()
        self.ways = p["P"]
        self.bank_depth = 2 * p["LimitMax"] // p["P"]
        self.fifo_depth = p["LimitMax"]
        self.side_depth = p["LimitMax"]
        self.registers = tmr_registers(dut) if tmr else []
        if tmr:
            n = len(self.registers)
            assert n >= MIN_TMR_REGS, f"only {n} TMR registers found: hierarchy walk broken?"
            scopes = ["u_filter.", "u_engine.", "u_fifo.", "u_regs.", "u_tx.", "u_tx.u_eth_udp_tx."]
            scopes += [f"u_engine.g_way[{w}].u_l1." for w in range(self.ways)]
            if ram:  # the ECC RAMs' own registers exist only with Ecc
                scopes += [f"g_way[{w}].u_ram.g_ecc." for w in range(self.ways)]
                scopes += ["u_fifo.u_ram.g_ecc."]
            for sc in scopes:
                assert any(r.startswith(sc) for r, _ in self.registers), f"no TMR register in {sc}"
            assert any("." not in r for r, _ in self.registers), "no TMR register in match_top"
            dut._log.info(f"{n} TMR registers: {', '.join(r for r, _ in self.registers)}")
        cocotb.start_soon(self._loop())

    def _ram_strike(self) -> None:
        dut, rng = self.dut, self.rng
        pick = rng.random()
        if pick < 0.6:
            w = rng.randrange(self.ways)
            key, mem, n = f"way{w}", dut.g_way[w].u_ram.g_ecc.u_ram.mem, self.bank_depth
            bits = secded.BANK_LANES * sum(secded.BANK_LANE)
        elif pick < 0.8:
            key, mem, n = "fifo", dut.u_fifo.u_ram.g_ecc.u_ram.mem, self.fifo_depth
            bits = secded.FIFO_LANES * sum(secded.FIFO_LANE)
        else:
            key, mem, n = "side", side_ram(dut), self.side_depth
            bits = secded.BUDGET_LANES * sum(secded.BUDGET_LANE)
        a = rng.randrange(n)
        if (key, a) in self.hit:  # one upset per word: a second could make it uncorrectable
            return
        self.hit.add((key, a))
        mem[a].value = int(mem[a].value) ^ (1 << rng.randrange(bits))
        self.ram_strikes += 1

    def _tmr_strike(self) -> None:
        if not self._deck:
            self._deck = self.rng.sample(self.registers, len(self.registers))
        path, reg = self._deck.pop()
        copy = getattr(reg, f"q{self.rng.randrange(3)}_q")
        v = int(copy.value)
        copy.value = v ^ (1 << self.rng.randrange(len(copy.value)))
        self.tmr_strikes += 1
        self.struck.add(path)

    async def _loop(self) -> None:
        while True:
            for _ in range(self.rng.randrange(*self.GAP)):
                await FallingEdge(self.dut.clk_i)
            if not self.on:
                continue
            if self.tmr and (not self.ram or self.rng.random() < 0.5):
                self._tmr_strike()
            elif self.ram:
                self._ram_strike()


@watchdog.test()
async def upsets_repaired(dut) -> None:  # noqa: ANN001
    """REQ-HARD-1, REQ-HARD-3..5, REQ-HARD-7, REQ-HARD-8: with single upsets struck every
    20..60 cycles into TMR copies of the design's TMR registers (all of them found by a
    hierarchy walk; every one struck, checked) and single bits of the bank and FIFO
    RAMs while real-image frames stream, the bytes and the status counters still equal
    the model; TMR_MISMATCH counts exactly one cycle per strike (the struck copy is
    repaired on the next clock), ECC_CORRECTED counts corrections, nothing is
    uncorrectable, and after one scrub sweep no stored word holds an error.

    Each variant is struck where it is hardened: tmr the TMR copies only (ECC
    counters stay 0), ecc the RAM bits only (TMR_MISMATCH stays 0), hardened both."""
    tmr, ecc = _has("Tmr"), _has("Ecc")
    if not (tmr or ecc):
        pytest.skip("upsets_repaired needs a hardened build (Tmr or Ecc)")
    await clock.start(dut)
    mon = EthMonitor(dut, 11)
    cfg = SMALL.replace(suppress_radius=3, feature_limit=48)
    beats, _ = image_stream("astronaut", [(0, 0), (6, 4), (9, -3)], cfg)
    up = Upsets(dut, 12, ram=ecc, tmr=tmr)

    async def arm() -> None:  # after run_case's reset and register writes
        for _ in range(60):
            await FallingEdge(dut.clk_i)
        up.on = True

    cocotb.start_soon(arm())
    await run_case(dut, mon, cfg, [Step(beats)], p_ready=0.7, what="upsets", upsets=True)
    up.on = False
    hard = await regs.read_hardened(dut)
    dut._log.info(f"{up.tmr_strikes} TMR strikes, {up.ram_strikes} RAM strikes: {hard}")
    if tmr:
        missed = sorted({r for r, _ in up.registers} - up.struck)
        dut._log.info(
            f"{len(up.struck)} of {len(up.registers)} TMR registers struck; never: {missed}"
        )
        # Every one (the deck): a rate or run length change that leaves one unstruck fails.
        assert len(up.struck) == min(len(up.registers), up.tmr_strikes), missed
    assert up.tmr_strikes > 20 if tmr else up.tmr_strikes == 0
    assert up.ram_strikes > 20 if ecc else up.ram_strikes == 0
    # Without Tmr the register reads 0 (no copies to disagree).
    assert hard["tmr_mismatch"] == up.tmr_strikes
    assert hard["ecc_uncorrectable"] == 0
    # A word is counted once when its write-back finds the port free, again when
    # it does not and the word is read again; never when overwritten unread.
    # Without Ecc the register reads 0.
    assert hard["ecc_corrected"] > 0 if ecc else hard["ecc_corrected"] == 0
    assert await reg_read(dut, REG["STATUS"]) & 0x8 == 0
    passes = await reg_read(dut, REG["SCRUB_PASSES"])
    # idle: a whole sweep of the deepest RAM (bank, FIFO, budget side)
    for _ in range(2 * max(up.bank_depth, up.fifo_depth, up.side_depth) + 10):
        await FallingEdge(dut.clk_i)
    if ecc:
        assert await reg_read(dut, REG["SCRUB_PASSES"]) >= passes + 1
        for ram in EccRam.all(dut):
            for a in range(ram.depth):
                assert not ram.faulty(a), f"{ram.name} word {a} still wrong"
    else:  # no scrubber without Ecc
        assert passes == 0 and await reg_read(dut, REG["SCRUB_PASSES"]) == 0
    await sample_hardened(dut)


@dataclass(frozen=True)
class EccRam:
    """One ECC RAM of the build: its physical array and codeword geometry."""

    name: str
    mem: Any
    depth: int
    lanes: int
    lane: tuple[int, int]  #: (K, R) of one SECDED lane

    @staticmethod
    def all(dut: Any) -> list[EccRam]:
        """Every bank way RAM, the match FIFO RAM, the feature budget's side RAM."""
        p = build.params()
        bank = [
            EccRam(
                f"way {w}",
                dut.g_way[w].u_ram.g_ecc.u_ram.mem,
                2 * p["LimitMax"] // p["P"],
                secded.BANK_LANES,
                secded.BANK_LANE,
            )
            for w in range(p["P"])
        ]
        fifo = EccRam(
            "fifo",
            dut.u_fifo.u_ram.g_ecc.u_ram.mem,
            p["LimitMax"],
            secded.FIFO_LANES,
            secded.FIFO_LANE,
        )
        side = EccRam(
            "budget side",
            side_ram(dut),
            p["LimitMax"],
            secded.BUDGET_LANES,
            secded.BUDGET_LANE,
        )
        return [*bank, fifo, side]

    def double(self, addr: int, rng: random.Random) -> None:
        """Flips two bits of one lane of word ``addr``: uncorrectable."""
        n = sum(self.lane)
        lane = rng.randrange(self.lanes)
        b0, b1 = rng.sample(range(n), 2)
        word = int(self.mem[addr].value)
        self.mem[addr].value = word ^ (1 << (lane * n + b0)) ^ (1 << (lane * n + b1))

    def uncorrectable(self, addr: int) -> bool:
        return secded.decode_word(int(self.mem[addr].value), self.lanes, *self.lane)[2]

    def faulty(self, addr: int) -> bool:
        """Word ``addr`` holds a correctable or an uncorrectable error."""
        _, single, double = secded.decode_word(int(self.mem[addr].value), self.lanes, *self.lane)
        return single or double


def side_ram(dut: Any) -> Any:
    """The physical array of the feature budget's side RAM (REQ-MATCH-3, REQ-HARD-3)."""
    return dut.u_filter.u_budget.u_side.g_ecc.u_ram.mem


@watchdog.test()
async def uncorrectable_flagged(dut) -> None:  # noqa: ANN001
    """REQ-HARD-6: two upsets in one lane of a stored word are never passed silently, in
    every bank way RAM, in the match FIFO RAM and in the budget's side RAM:
    ECC_UNCORRECTABLE counts, STATUS bit 3 sets and stays set until reset, the word is
    not written back; reset clears counter and flag.  The idle scrubber finds the words
    (it reads every address of every RAM once per Depth idle cycles).  First one RAM at
    a time (each counts on its own), then words of several RAMs at once (the RAMs scrub
    in lockstep: several flags in one cycle, all counted).  Needs Ecc: skipped on base
    and tmr."""
    if not _has("Ecc"):
        pytest.skip("uncorrectable_flagged needs ECC RAMs (Ecc = 1)")
    await clock.start(dut)
    await reset(dut)
    rng = random.Random(13)
    rams = EccRam.all(dut)
    # Two scrub sweeps of each RAM alone, then of the deepest with all struck, then idle.
    sweeps = sum(2 * r.depth + 20 for r in rams) + 2 * max(r.depth for r in rams) + 200
    watchdog.expect(watchdog.bound(sweeps), f"{len(rams) + 1} rounds of scrub sweeps")
    assert await reg_read(dut, REG["STATUS"]) & 0x8 == 0

    async def flagged(struck: list[tuple[EccRam, int]], base: int) -> int:
        """Waits two scrub sweeps of the deepest RAM struck; checks and repairs the words."""
        for _ in range(2 * max(r.depth for r, _ in struck) + 10):
            await FallingEdge(dut.clk_i)
        for ram, addr in struck:  # still bad: not written back
            assert ram.uncorrectable(addr), f"{ram.name} word {addr} written back"
            ram.mem[addr].value = 0  # a good word (what the next frame's store would do)
        for _ in range(4):  # the last flags of the bad words reach the counter
            await FallingEdge(dut.clk_i)
        n = await reg_read(dut, REG["ECC_UNCORRECTABLE"])
        # Each word is scrubbed at least twice, each time counted.
        assert n - base >= 2 * len(struck), (n, base, [(r.name, a) for r, a in struck])
        assert await reg_read(dut, REG["STATUS"]) & 0x8
        return n

    n = 0
    for ram in rams:  # one at a time
        addr = rng.randrange(ram.depth)
        ram.double(addr, rng)
        n = await flagged([(ram, addr)], n)
        dut._log.info(f"{ram.name} word {addr}: ECC_UNCORRECTABLE {n}")
    # All the ways at one address (P flags in one cycle), two ways at another, the FIFO.
    a, b = rng.sample(range(min(r.depth for r in rams)), 2)
    struck = [(r, a) for r in rams] + [(r, b) for r in rams[: min(2, len(rams) - 1)]]
    for ram, addr in struck:
        ram.double(addr, rng)
    n = await flagged(struck, n)
    dut._log.info(f"{len(struck)} words at once: ECC_UNCORRECTABLE {n}")
    for _ in range(80):
        await FallingEdge(dut.clk_i)
    assert await reg_read(dut, REG["ECC_UNCORRECTABLE"]) == n
    assert await reg_read(dut, REG["STATUS"]) & 0x8  # sticky
    assert await reg_read(dut, REG["ECC_CORRECTED"]) == 0  # a double is no correction
    # Sampled here, at the end of the upset: after the reset below every counter is 0.
    await sample_hardened(dut)
    await reset(dut)
    assert await reg_read(dut, REG["ECC_UNCORRECTABLE"]) == 0
    assert await reg_read(dut, REG["STATUS"]) == 0


# ---- pytest ------------------------------------------------------------------

SMALL_TESTS = [
    "real_images",
    "random_streams",
    "corners",
    "long_run",
    "malformed",
    "reset_mid_frame",
    "registers_at_sof",
    "stream_timing",
]


#: The hardened build runs the tests that reach every block and pin the cycle
#: timing (REQ-HARD-8: same bytes, same cycles), plus the upset tests.
HARDENED_TESTS = [
    "real_images",
    "malformed",
    "registers_at_sof",
    "stream_timing",
    "upsets_repaired",
    "uncorrectable_flagged",
]


#: ``make test`` runs P 1 and the default build; the P 4 builds (every test, and the
#: hardened variant's upsets through VPI) are the nightly set's: minutes each.
NIGHTLY_BUILDS = ("p4", "p4-hardened")


@pytest.mark.parametrize(
    "shape",
    [pytest.param(s, marks=pytest.mark.slow) if s in NIGHTLY_BUILDS else s for s in BUILDS],
)
def test_match_top(shape: str) -> None:
    """REQ-KPS-1..3, REQ-MATCH-1..8, REQ-TX-1..9, REQ-STAT-1, REQ-REG-1, REQ-REG-2 on
    LimitMax 64 with P 4 (every test) and P 1 (corners, a long run, malformed input;
    real images and timing are make qualify's smoke entry top_smoke), and the default
    build; REQ-HARD-1..8 on the hardened variant (P 4): the same bytes, counters and
    cycles, upsets repaired."""
    # real_images and stream_timing at P 1 are make qualify's smoke entry top_smoke.
    p1 = ["corners", "long_run", "malformed"]
    tests = {"p4": SMALL_TESTS, "p1": p1, "p4-hardened": HARDENED_TESTS}
    build.run(
        TOP,
        SRCS,
        "test_match_top",
        DV,
        BUILDS[shape],
        testcase=tests.get(shape, ["defaults_modest"]),
        internals=shape == "p4-hardened",
    )


def test_lint() -> None:
    """Verilator -Wall clean: match_top with every submodule (REQ-KPS-1, REQ-MATCH-1), also
    at P 2 and 8 and the README's LimitMax 512 synthesis build."""
    more = [{"LimitMax": 64, "P": 2}, {"LimitMax": 512, "P": 8}, {"LimitMax": 512, "P": 1}]
    more += [{"LimitMax": 512, "P": 1, **variants.parameters(v)} for v in ("tmr", "ecc")]
    more += [{**variants.parameters("hardened")}]
    for p in [*BUILDS.values(), *more]:
        build.lint(TOP, SRCS, p)
