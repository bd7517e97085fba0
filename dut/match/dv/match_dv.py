"""Shared plumbing of the dut/match cocotb tests: build, run, lint.

Each ``test_<module>.py`` holds its cocotb tests and a pytest wrapper that
calls :func:`run`; the wrapper imports this file by path (the dv folder is
not a package), the cocotb side finds it on ``sys.path`` (the runner puts
the test folder there).
"""

from __future__ import annotations

import json
import os
import random
from pathlib import Path
from typing import Any

import cocotb
import numpy as np
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, Timer
from cocotb.utils import get_sim_time

from siftqual.ground import sources as manifest
from siftqual.ground.cocotb_build import build_and_test, build_dir_for
from siftqual.ground.cocotb_build import lint as _lint
from siftqual.ground.regmap import COUNTER_REGS, HARDENED_REGS, REG, cfg_pack, config_writes

# re-exported for the block tests
__all__ = ["COUNTER_REGS", "HARDENED_REGS", "REG", "config_writes"]
from siftqual.uvm_env.model.config import PipelineConfig
from siftqual.uvm_env.model.constants import DESC_BITS, DESC_LEN
from siftqual.uvm_env.model.match_core import Beat, beat_data
from siftqual.uvm_env.model.record import pack

DV = Path(__file__).resolve().parent
RTL = DV.parent / "rtl"
REPO = DV.parents[2]
#: Environment variable carrying the build parameters to the cocotb side.
PARAMS_ENV = "MATCH_DV_PARAMS"


def sources() -> list[Path]:
    """The matching core's files in compile order (dut/match/match.core); the
    build's toplevel picks its module."""
    return manifest.sources(manifest.MATCH_TOP)


def run(
    toplevel: str,
    srcs: list[Path],
    test_module: str,
    parameters: dict[str, int] | None = None,
    testcase: str | list[str] | None = None,
    seed: int = 1,
    internals: bool = False,
) -> None:
    """Build ``toplevel`` with ``parameters`` and run ``test_module``'s cocotb tests.

    Fails (AssertionError) when any cocotb test failed or none ran.
    """
    params = dict(parameters or {})
    tc = [testcase] if isinstance(testcase, str) else testcase
    name = "all" if tc is None else "-".join(tc)
    if internals:  # TMR copies and RAM arrays open to VPI, for upset injection
        srcs = [internals_vlt(toplevel, params), *srcs]
    n_tests, n_failed = build_and_test(
        toplevel,
        srcs,
        test_module,
        DV,
        parameters=params,
        testcase=tc,
        seed=seed,
        extra_env={PARAMS_ENV: json.dumps(params)},
        results_name=f"results-{test_module}-{name}.xml",
    )
    assert n_tests > 0, f"no cocotb test ran for {toplevel}"
    assert n_failed == 0, f"{n_failed} of {n_tests} cocotb tests failed for {toplevel} {params}"


def internals_vlt(toplevel: str, parameters: dict[str, int]) -> Path:
    """A Verilator control file opening the TMR copies and the RAM arrays to VPI.

    Only the tests that inject upsets ask for it (``run(..., internals=True)``),
    on tops and parameter sets no other test builds, so every other build keeps
    its optimisation (the build folder is per top and parameters).  The
    primitive tests (dut/prim/dv/prim_dv.py) use it for every build.
    """
    d = build_dir_for(toplevel, parameters)
    d.mkdir(parents=True, exist_ok=True)
    text = "`verilator_config\n"
    text += 'public_flat_rw -module "prim_tmr_reg" -var "q*_q"\n'
    text += 'public_flat_rw -module "match_bank_ram" -var "mem"\n'
    path = d / "internals.vlt"
    if not path.exists() or path.read_text() != text:
        path.write_text(text)
    return path


def params() -> dict[str, int]:
    """The build parameters, as seen from inside a cocotb test."""
    return json.loads(os.environ.get(PARAMS_ENV, "{}"))


def lint(toplevel: str, srcs: list[Path], parameters: dict[str, int] | None = None) -> None:
    """Verilator ``--lint-only -Wall`` of ``toplevel``; fails on any message."""
    messages = _lint(toplevel, srcs, parameters)
    assert not messages, f"lint of {toplevel} {parameters}:\n{messages}"


# ---- stimulus shared by the block tests ----------------------------------


def records(
    desc: np.ndarray, x: np.ndarray, y: np.ndarray, rng: np.random.Generator | None = None
) -> np.ndarray:
    """(N, 225) uint8 records (REQ-REC-1) through the model's packer.

    With ``rng`` the fields the matcher ignores (octave, orientation, polarity,
    flag) are random, so a test also shows they are carried and ignored.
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


async def start(dut: Any, clk: str = "clk_i") -> None:
    """10 ns clock and an asynchronous reset pulse; returns on a falling edge."""
    cocotb.start_soon(Clock(getattr(dut, clk), 10, unit="ns").start())
    dut.rst_ni.value = 0
    await Timer(12, unit="ns")
    dut.rst_ni.value = 1
    await FallingEdge(getattr(dut, clk))


def cfg_int(cfg: PipelineConfig) -> int:
    """The packed cfg_t value of an (already saturated) configuration; the layout
    is the register description's (regmap.CFG_FIELDS, match_reg_pkg)."""
    return cfg_pack(cfg)


def kp_beats(
    frames: list[np.ndarray], meta: list[tuple[int, int, int]] | None = None
) -> list[Beat]:
    """SOF, KP..., EOF per frame of (N, 225) records (REQ-KPS-1)."""
    beats: list[Beat] = []
    for i, recs in enumerate(frames):
        fc, bid, flags = meta[i] if meta is not None else (i, i + 1, 0)
        beats.append(Beat.sof(fc, bid, flags))
        beats.extend(Beat.kp(r) for r in recs)
        beats.append(Beat.eof())
    return beats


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
        while True:
            ready = int(dut.kp_ready_o.value)
            if ready and stamps is not None:
                stamps.append(int(get_sim_time(unit="ns")) // 10)
            await FallingEdge(dut.clk_i)
            if ready:
                break
    dut.kp_valid_i.value = 0


async def reg_write(dut: Any, addr: int, value: int) -> None:
    """One register write; called and returning on a falling edge."""
    dut.reg_we_i.value = 1
    dut.reg_addr_i.value = addr
    dut.reg_wdata_i.value = value & 0xFFFFFFFF
    await FallingEdge(dut.clk_i)
    dut.reg_we_i.value = 0


async def reg_read(dut: Any, addr: int) -> int:
    """One register read (one cycle latency); called and returning on a falling edge."""
    dut.reg_we_i.value = 0
    dut.reg_addr_i.value = addr
    await FallingEdge(dut.clk_i)
    return int(dut.reg_rdata_o.value)


def hw_variant() -> int:
    """HW_VARIANT of the build under test (bit 0 Tmr, bit 1 Ecc), inside a cocotb test."""
    p = params()
    return int(p.get("Tmr", 0)) | int(p.get("Ecc", 0)) << 1


async def read_hardened(dut: Any) -> dict[str, int]:
    """The REQ-HARD-7 counters through the register port, MatchCore.hardened names."""
    return {k: await reg_read(dut, REG[r]) for k, r in HARDENED_REGS.items()}


async def read_counters(dut: Any) -> dict[str, int]:
    """The REQ-STAT-1 counters through the register port, MatchCore names."""
    return {k: await reg_read(dut, REG[r]) for k, r in COUNTER_REGS.items()}
