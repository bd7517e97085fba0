"""Stimulus and helpers of the dut/match block tests, on the DV library (dut/dv).

The clock and reset, the streams, the watchdog, the register port and the
builder are the library's (``siftqual.dut.dv.*``); here are what only the
matching core's tests share: its sources, its records and keypoint beats,
the packed configuration word and the build's hardening variant.  Imported
as ``siftqual.dut.match.dv.match_dv`` on both sides (pytest and cocotb).
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from cocotb.simtime import get_sim_time
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build
from siftqual.ground import sources as manifest
from siftqual.ground.cocotb_build import build_dir_for
from siftqual.ground.regmap import COUNTER_REGS, HARDENED_REGS, REG, cfg_pack, config_writes

# re-exported for the block tests
__all__ = ["COUNTER_REGS", "HARDENED_REGS", "REG", "config_writes"]
from siftqual.model import budget
from siftqual.model.config import PipelineConfig
from siftqual.model.constants import DESC_BITS, DESC_LEN
from siftqual.model.match_core import Beat, MatchCore, beat_data
from siftqual.model.record import pack, unpack

DV = Path(__file__).resolve().parent
RTL = DV.parent / "rtl"
REPO = DV.parents[2]


def sources() -> list[Path]:
    """The matching core's files in compile order (dut/match/match.core); the
    build's toplevel picks its module."""
    return manifest.sources(manifest.MATCH_TOP)


def internals_vlt(toplevel: str, parameters: dict[str, int]) -> Path:
    """The library's control file opening the TMR copies and RAM arrays to VPI, in the
    build folder of ``toplevel`` and ``parameters`` (build.internals_vlt)."""
    return build.internals_vlt(toplevel, parameters, build_dir_for(toplevel, parameters))


# ---- stimulus shared by the block tests ----------------------------------


def records(
    desc: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    rng: np.random.Generator | None = None,
    second: np.ndarray | None = None,
) -> np.ndarray:
    """(N, 225) uint8 records (REQ-REC-1) through the model's packer.

    With ``rng`` the fields the matcher ignores (octave, orientation, polarity,
    flag) are random, so a test also shows they are carried and ignored.
    ``second`` sets bit 1799, the second-orientation mark the suppression reads
    (REQ-MATCH-2); 0 by default.
    """
    n = desc.shape[0]
    r = rng if rng is not None else np.random.default_rng(0)
    z = np.zeros(n, np.int64)
    return pack(
        desc,
        np.asarray(x),
        np.asarray(y),
        r.integers(0, 4, n) if rng is not None else z,
        (r.integers(0, 32, n) << 3) if rng is not None else z,
        r.integers(0, 2, n) if rng is not None else z,
        r.integers(0, 2, n) if rng is not None else z,
        z if second is None else np.asarray(second, np.int64),
    )


def rec_int(record: np.ndarray | bytes) -> int:
    """A 225-byte record as the 1800-bit port value (bit 0 = LSB)."""
    return int.from_bytes(bytes(np.asarray(record, dtype=np.uint8)), "big")


def rand_desc(rng: np.random.Generator, n: int, sparse: bool = True) -> np.ndarray:
    """n model-like descriptors: mostly small values with zeros (REQ-DESC-4 sums ~2^16)."""
    if not sparse:
        return rng.integers(0, 1 << DESC_BITS, (n, DESC_LEN))
    d = rng.integers(0, 1024, (n, DESC_LEN))
    return np.where(rng.random((n, DESC_LEN)) < 0.5, 0, d)


def near_desc(rng: np.random.Generator, base: np.ndarray, spread: int) -> np.ndarray:
    """Copies of ``base`` rows with bounded noise (so real matches exist)."""
    noise = rng.integers(-spread, spread + 1, base.shape)
    return np.clip(base + noise, 0, (1 << DESC_BITS) - 1)


def cfg_int(cfg: PipelineConfig) -> int:
    """The packed cfg_t value of an (already saturated) configuration; the layout
    is the register description's (regmap.CFG_FIELDS, match_reg_pkg)."""
    return cfg_pack(cfg)


def kp_beats(
    frames: list[np.ndarray],
    meta: list[tuple[int, int, int]] | None = None,
    scores: list[np.ndarray] | None = None,
    rows: int = 0,
    eof_flags: list[int] | None = None,
) -> list[Beat]:
    """SOF, KP..., EOF per frame of (N, 225) records (REQ-KPS-1).

    ``meta`` gives each SOF's (frame_count, block_id, flags), ``eof_flags`` each
    EOF's flags (REQ-KPS-4; 0 when left out); ``scores`` each frame's KP scores
    (0 when left out: the budget then keeps the first ``feature_limit``
    candidates); ``rows`` the SOF's rows.
    """
    beats: list[Beat] = []
    for i, recs in enumerate(frames):
        fc, bid, flags = meta[i] if meta is not None else (i, i + 1, 0)
        sc = scores[i] if scores is not None else np.zeros(len(recs), np.int64)
        beats.append(Beat.sof(fc, bid, flags, rows))
        beats.extend(Beat.kp(r, int(v)) for r, v in zip(recs, sc, strict=True))
        beats.append(Beat.eof(eof_flags[i] if eof_flags is not None else 0))
    return beats


def rand_scores(rng: np.random.Generator, n: int, levels: int = 4096) -> np.ndarray:
    """Scores for ``n`` keypoints; a small ``levels`` makes ties (REQ-MATCH-3's slot rule)."""
    return rng.integers(0, levels, n).astype(np.int64) * (4096 // levels)


async def drive_beats(
    dut: Any,
    beats: list[Beat],
    rng: random.Random | None = None,
    gap: float = 0.0,
    stamps: list[int] | None = None,
) -> None:
    """The keypoint stream, one beat per handshake; idle cycles with probability ``gap``.

    Called and returning on a falling edge.  ``kp_ready_o`` is a register in
    match_kp_filter, so its value at the falling edge is the one the next rising
    edge samples.  ``stamps`` receives the cycle (10 ns clock) of each handshake.
    """
    for b in beats:
        while rng is not None and rng.random() < gap:
            dut.kp_valid_i.value = 0
            await FallingEdge(dut.clk_i)
        dut.kp_valid_i.value = 1
        dut.kp_kind_i.value = int(b.kind)
        dut.kp_data_i.value = beat_data(b)
        dut.kp_score_i.value = b.score
        while True:
            ready = int(dut.kp_ready_o.value)
            if ready and stamps is not None:
                stamps.append(int(get_sim_time(unit="ns")) // 10)
            await FallingEdge(dut.clk_i)
            if ready:
                break
    dut.kp_valid_i.value = 0


def budget_cycles(
    records: np.ndarray, scores: np.ndarray, rows: int, cfg: PipelineConfig
) -> list[int]:
    """match_budget's cycles for each keypoint of one frame (dut/match/README.md timing).

    0 for a keypoint the radius suppresses, 1 while the bank has room, 2 when
    the victim comes from the bands' held minima, ``feature_limit + 2`` when a
    band the victim is chosen from lost its minimum since the last scan (the
    side RAM is scanned first).  The decisions are the model's
    (``budget.admissions``); only which band lost its minimum is tracked here.
    """
    r = unpack(records)
    limit = cfg.feature_limit
    fate, _, log = budget.admissions(r.x, r.y, scores, rows, limit, cfg.suppress_radius, r.second)
    admitted = dict(log)
    band = budget.band_of(r.y, rows)
    quota = budget.guarantee(limit)
    count = np.zeros(8, np.int64)
    stale = np.zeros(8, bool)
    slot_band = np.zeros(limit, np.int64)
    stored = 0
    out: list[int] = []
    for i in range(len(records)):
        b = int(band[i])
        if fate[i] == budget.SUPPRESSED:
            out.append(0)
            continue
        if stored < limit:
            out.append(1)
            slot_band[stored] = b
            count[b] += 1
            stored += 1
            continue
        eligible = count > quota
        eligible[b] |= count[b] >= quota
        if (eligible & stale).any():
            out.append(limit + 2)
            stale[:] = False
        else:
            out.append(2)
        if i in admitted:
            v = int(slot_band[admitted[i]])
            stale[v] = True
            if v != b:
                stale[b] &= count[b] != 0
                count[b] += 1
                count[v] -= 1
            slot_band[admitted[i]] = b
    return out


#: The longest Ethernet frame without FCS (REQ-TX-1): a packet's quiet stretch at the
#: sink is bounded by it whatever payload limit the registers set.
ETH_FRAME_MAX = 1514


@dataclass(frozen=True)
class StreamTiming:
    """Watchdog bases of one stimulus (:func:`stream_timing`)."""

    cycles: float  #: the whole stimulus: the base of the deadline
    quiet: float  #: the longest stretch without a beat taken or a frame out


def stream_timing(
    beats: list[Beat],
    cfg: PipelineConfig,
    limit_max: int,
    ways: int,
    p_ready: float = 1.0,
    gap: float = 0.0,
) -> StreamTiming:
    """Cycles match_top is expected to take for ``beats``, and its longest quiet stretch.

    From the model's run of the stimulus (dut/match/README.md timing): two
    cycles a beat and one more a candidate, at most a scan of the
    feature_limit slots (``feature_limit + 1`` cycles more) for every candidate
    once the bank is full, every held keypoint searched over the previous bank
    after EOF (ceil(prev_count / P) + 10 cycles), input gaps stretching the
    beats, and every output byte waiting for the sink's ``p_ready``.

    ``quiet`` bounds a progress window: within a frame a candidate waits at
    most a scan of the slots; after EOF the input waits while the held
    keypoints search and the packets leave, so the longest stretch in which
    match_top takes no beat and finishes no output frame is a frame's whole
    search plus its longest packet at ``p_ready``.
    """
    core = MatchCore(cfg, feature_limit_max=limit_max)
    core.feed_all(beats)
    limit = core.cfg.feature_limit
    slow_in = 1.0 - min(gap, 0.9)
    slow_out = max(p_ready, 0.05)
    cand = [f.tx.kp_in - f.tx.kp_suppressed for f in core.frames]
    scan = sum(max(0, c - limit) * (limit + 1) for c in cand)
    searches = [f.tx.kp_stored * (-(-f.tx.prev_stored // ways) + 10) for f in core.frames]
    stream = 2 * len(beats) + sum(cand) + scan
    out = sum(len(pkt) for f in core.frames for pkt in f.packets)
    quiet = max(
        (
            s + max([ETH_FRAME_MAX, *(len(p) for p in f.packets)]) / slow_out
            for s, f in zip(searches, core.frames, strict=True)
        ),
        default=0.0,
    )
    return StreamTiming(
        cycles=(stream + sum(searches)) / slow_in + out / slow_out,
        quiet=(limit + 2) / slow_in + quiet,
    )


def hw_variant() -> int:
    """HW_VARIANT of the build under test (bit 0 Tmr, bit 1 Ecc), inside a cocotb test."""
    p = build.params()
    return int(p.get("Tmr", 0)) | int(p.get("Ecc", 0)) << 1
