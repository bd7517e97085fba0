"""match_regs: register map, saturation, sampling, counters (REQ-REG-1, REQ-REG-2, REQ-SYS-3,
REQ-STAT-1) against PipelineConfig.clamped() and MatchCore."""

from __future__ import annotations

import random
from pathlib import Path
from typing import Any

import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, regs, watchdog
from siftqual.dut.match.dv import match_dv
from siftqual.ground.regmap import REG
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import MatchCore

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

reg_read, reg_write = regs.read, regs.write

DV = Path(__file__).resolve().parent
#: Register accesses of a configuration: its writes and a read-back of every RW register.
CFG_ACCESSES = 2 * 14
TOP = "match_regs"
SRCS = match_dv.sources()
PARAMS = [{"LimitMax": 64}]
U32 = (1 << 32) - 1
BASE = PipelineConfig(width=256, height=192)


def _idle(dut: Any) -> None:
    for name in (
        "reg_we_i",
        "reg_addr_i",
        "reg_wdata_i",
        "sample_i",
        "frame_done_i",
        "f_kp_in_i",
        "f_kp_suppressed_i",
        "f_kp_over_limit_i",
        "f_kp_stored_i",
        "f_matches_i",
        "pkt_sent_i",
        "pkt_bytes_i",
        "stream_err_i",
        "frame_open_i",
        "prev_valid_i",
        "transmitting_i",
    ):
        getattr(dut, name).value = 0


async def _start(dut: Any) -> None:
    _idle(dut)
    await clock.start(dut)


def _model(cfg: PipelineConfig, limit_max: int) -> tuple[PipelineConfig, int]:
    """Saturated configuration and clamp count as MatchCore derives them."""
    core = MatchCore(cfg, feature_limit_max=limit_max)
    return core.cfg, core.counters["stat_cfg_clamped"]


async def _read_cfg(dut: Any) -> dict[str, int]:
    v = {a: await reg_read(dut, REG[a]) for a in REG if REG[a] < 0x40}
    return v


def _cfg_regs(cfg: PipelineConfig) -> dict[str, int]:
    """The RW registers' read values for a saturated configuration."""
    out = {"ID": 0x53510001}
    names = {a: k for k, a in REG.items()}
    for addr, value in match_dv.config_writes(cfg):
        out[names[addr]] = value
    return out


@watchdog.test(cycles=watchdog.bound((0x100 - 0x38) // 4 + CFG_ACCESSES))
async def reset_values(dut) -> None:  # noqa: ANN001
    """REQ-REG-1, REQ-SYS-3, REQ-STAT-1: ID, reset values (feature_limit min(490, LimitMax)),
    counters 0, unmapped and unaligned addresses read 0, cfg_o the reset configuration."""
    limit_max = build.params()["LimitMax"]
    await _start(dut)
    want = BASE.replace(feature_limit=min(490, limit_max))
    assert await _read_cfg(dut) == _cfg_regs(want)
    for a in range(0x38, 0x100, 4):
        if a not in REG.values() or REG["KP_IN"] <= a <= REG["CFG_CLAMPED"]:
            assert await reg_read(dut, a) == 0, f"address 0x{a:02x}"
    for a in (0x01, 0x02, 0x07, 0x6B):
        assert await reg_read(dut, a) == 0
    assert int(dut.cfg_o.value) == match_dv.cfg_int(want)


@watchdog.test(cycles=watchdog.bound(23 * CFG_ACCESSES + 20))
async def saturation(dut) -> None:  # noqa: ANN001
    """REQ-SYS-3, REQ-REG-1, REQ-STAT-1: each out-of-range write saturates like
    PipelineConfig.clamped() (feature_limit also to LimitMax) and counts once in
    CFG_CLAMPED; in-range writes and RO writes count nothing; CTRL and MAC HI take
    their field bits only."""
    limit_max = build.params()["LimitMax"]
    await _start(dut)
    cases: list[dict[str, Any]] = [
        {"match_threshold": (1 << 18) - 1},
        {"match_threshold": 1 << 18},
        {"match_threshold": U32},
        {"feature_limit": 0},
        {"feature_limit": 1},
        {"feature_limit": limit_max},
        {"feature_limit": limit_max + 1},
        {"feature_limit": 4096},
        {"feature_limit": 4097},
        {"feature_limit": U32},
        {"suppress_radius": 15},
        {"suppress_radius": 16},
        {"suppress_radius": U32},
        {"ratio_q8": 255},
        {"ratio_q8": 256},
        {"tx_max_payload": 240},
        {"tx_max_payload": 241},
        {"tx_max_payload": 2047},
        {"tx_max_payload": 2048},
        {"tx_max_payload": 0},
        {"tx_src_port": 0xFFFF, "tx_dst_port": 0},
        {"match_threshold": 0, "suppress_radius": 0, "ratio_q8": 0, "ratio_enable": True},
    ]
    total = 0
    for case in cases:
        cfg = BASE.replace(**({"feature_limit": min(490, limit_max)} | case))
        want, n = _model(cfg, limit_max)
        # Every register written once, as MatchCore counts each field once.
        for addr, value in match_dv.config_writes(cfg):
            await reg_write(dut, addr, value)
        total += n
        assert await reg_read(dut, REG["CFG_CLAMPED"]) == total, f"{case}: clamp count"
        assert await _read_cfg(dut) == _cfg_regs(want), f"{case}: saturated values"
    # RO writes are ignored.
    for name in ("ID", "KP_IN", "CFG_CLAMPED", "STATUS"):
        await reg_write(dut, REG[name], 0x1234)
    assert await reg_read(dut, REG["ID"]) == 0x53510001
    assert await reg_read(dut, REG["CFG_CLAMPED"]) == total
    # Bit fields: CTRL bit 0 only, MAC HI 15:0 only, never counted.
    await reg_write(dut, REG["CTRL"], 0xFFFFFFFE)
    await reg_write(dut, REG["TX_DST_MAC_HI"], 0xABCD1234)
    assert await reg_read(dut, REG["CTRL"]) == 0
    assert await reg_read(dut, REG["TX_DST_MAC_HI"]) == 0x1234
    assert await reg_read(dut, REG["CFG_CLAMPED"]) == total


@watchdog.test(cycles=watchdog.bound(4 * (CFG_ACCESSES + 10)))
async def sampling(dut) -> None:  # noqa: ANN001
    """REQ-REG-2: writes change cfg_o only at sample_i (a SOF), all fields at once."""
    limit_max = build.params()["LimitMax"]
    await _start(dut)
    rng = random.Random(3)
    old = BASE.replace(feature_limit=min(490, limit_max))
    for _ in range(4):
        cfg = BASE.replace(
            match_threshold=rng.randrange(1 << 18),
            feature_limit=rng.randint(1, limit_max),
            suppress_radius=rng.randrange(16),
            ratio_enable=bool(rng.getrandbits(1)),
            ratio_q8=rng.randrange(256),
            tx_src_mac=rng.randbytes(6),
            tx_dst_mac=rng.randbytes(6),
            tx_src_ip=rng.randbytes(4),
            tx_dst_ip=rng.randbytes(4),
            tx_src_port=rng.randrange(1 << 16),
            tx_dst_port=rng.randrange(1 << 16),
            tx_max_payload=rng.randint(241, 2047),
        )
        for addr, value in match_dv.config_writes(cfg):
            await reg_write(dut, addr, value)
            assert int(dut.cfg_o.value) == match_dv.cfg_int(old), "cfg_o changed without SOF"
        dut.sample_i.value = 1
        await FallingEdge(dut.clk_i)
        dut.sample_i.value = 0
        assert int(dut.cfg_o.value) == match_dv.cfg_int(cfg)
        old = cfg


async def _pulse(dut: Any, **signals: int) -> None:
    for k, v in signals.items():
        getattr(dut, k).value = v
    await FallingEdge(dut.clk_i)
    for k in signals:
        getattr(dut, k).value = 0


@watchdog.test(cycles=watchdog.bound(30 * 4 + 2 + 8 + 30))
async def counters(dut) -> None:  # noqa: ANN001
    """REQ-STAT-1, REQ-REG-1: frame totals at frame_done, tx per packet, stream errors per
    event, 32-bit saturation, STATUS bits, reset clears everything (REQ-KPS-3)."""
    await _start(dut)
    rng = random.Random(4)
    want = dict.fromkeys(match_dv.COUNTER_REGS, 0)
    for _ in range(30):
        f = [rng.randrange(1 << 20) for _ in range(3)] + [rng.randrange(65) for _ in range(2)]
        await _pulse(
            dut,
            frame_done_i=1,
            f_kp_in_i=f[0],
            f_kp_suppressed_i=f[1],
            f_kp_over_limit_i=f[2],
            f_kp_stored_i=f[3],
            f_matches_i=f[4],
        )
        for k, v in zip(("kp_in", "kp_suppressed", "kp_over_limit", "kp_stored"), f, strict=False):
            want[k] += v
        want["matches_out"] += f[4]
        want["frames_out"] += 1
        nb = rng.randint(60, 2089)
        await _pulse(dut, pkt_sent_i=1, pkt_bytes_i=nb)
        want["tx_packets"] += 1
        want["tx_bytes"] += nb
        if rng.random() < 0.5:
            await _pulse(dut, stream_err_i=1)
            want["kp_stream_errors"] += 1
    assert await regs.read_counters(dut) == want
    # Saturation: two frames of 2^32 - 1 keypoints.
    for _ in range(2):
        await _pulse(dut, frame_done_i=1, f_kp_in_i=U32, f_kp_suppressed_i=U32 - 5)
    got = await regs.read_counters(dut)
    assert got["kp_in"] == U32 and got["kp_suppressed"] == U32
    for bits in range(8):
        dut.frame_open_i.value = bits & 1
        dut.prev_valid_i.value = bits >> 1 & 1
        dut.transmitting_i.value = bits >> 2 & 1
        assert await reg_read(dut, REG["STATUS"]) == bits
    await clock.pulse_reset(dut, 2)
    _idle(dut)
    await FallingEdge(dut.clk_i)
    assert await regs.read_counters(dut) == dict.fromkeys(match_dv.COUNTER_REGS, 0)


def test_match_regs() -> None:
    """REQ-REG-1, REQ-REG-2, REQ-SYS-3, REQ-STAT-1 at LimitMax 64 (4096: test_match_top)."""
    for p in PARAMS:
        build.run(TOP, SRCS, "test_match_regs", DV, p)


def test_lint() -> None:
    """Verilator -Wall clean (REQ-REG-1), also with Tmr and Ecc (REQ-HARD-7)."""
    for p in [*PARAMS, {}, {"LimitMax": 64, "Tmr": 1, "Ecc": 1}]:
        build.lint(TOP, SRCS, p)
