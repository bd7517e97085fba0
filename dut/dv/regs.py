"""The register port (REQ-REG-1): write, read, program a PipelineConfig, read the counters.

Port ``reg_we_i``/``reg_addr_i``/``reg_wdata_i`` in, ``reg_rdata_o`` out,
one cycle read latency.  Every call starts and returns on a falling edge,
where the benches drive.  The map and the model's names for the counters
are siftqual.ground.regmap's (``REG``, ``config_writes``, ``COUNTER_REGS``,
``HARDENED_REGS``).
"""

from __future__ import annotations

from typing import Any

from cocotb.triggers import FallingEdge

from siftqual.ground.regmap import COUNTER_REGS, HARDENED_REGS, REG, config_writes
from siftqual.model.config import PipelineConfig


async def write(dut: Any, addr: int, value: int) -> None:
    """One register write."""
    dut.reg_we_i.value = 1
    dut.reg_addr_i.value = addr
    dut.reg_wdata_i.value = value & 0xFFFFFFFF
    await FallingEdge(dut.clk_i)
    dut.reg_we_i.value = 0


async def read(dut: Any, addr: int) -> int:
    """One register read (one cycle latency)."""
    dut.reg_we_i.value = 0
    dut.reg_addr_i.value = addr
    await FallingEdge(dut.clk_i)
    return int(dut.reg_rdata_o.value)


async def program(dut: Any, cfg: PipelineConfig) -> None:
    """Write every configuration register of ``cfg`` (the model's reconfiguration)."""
    for addr, value in config_writes(cfg):
        await write(dut, addr, value)


async def read_counters(dut: Any) -> dict[str, int]:
    """The REQ-STAT-1 counters, under MatchCore.counters' names."""
    return {k: await read(dut, REG[r]) for k, r in COUNTER_REGS.items()}


async def read_hardened(dut: Any) -> dict[str, int]:
    """The REQ-HARD-7 counters, under MatchCore.hardened's names."""
    return {k: await read(dut, REG[r]) for k, r in HARDENED_REGS.items()}
