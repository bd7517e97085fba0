"""Sequences of match_top: keypoint streams (frames of beats) and register programming/reading."""

from __future__ import annotations

import numpy as np
from pyuvm import uvm_sequence

from siftqual.ground.regmap import COUNTER_REGS, HARDENED_REGS, REG, REGISTERS, config_writes
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import CORE_COUNTERS
from siftqual.uvm_env.agents.items import KpFrameItem, RegItem

from .match_stimulus import Frames, eof_flag_frames, sof_eof_flag_frames

#: REQ-REG-1 addresses of the counters, in MatchCore.counters order (REQ-STAT-1).
COUNTER_ADDRS = {name: REG[COUNTER_REGS[name]] for name in CORE_COUNTERS}
ID_ADDR, STATUS_ADDR = REG["ID"], REG["STATUS"]
ID_VALUE = REGISTERS["ID"].reset
#: REQ-HARD-7 counters the model predicts (MatchCore.hardened names; 0 without upsets).
HARDENED_ADDRS = {name: REG[r] for name, r in HARDENED_REGS.items()}
SCRUB_PASSES_ADDR, HW_VARIANT_ADDR = REG["SCRUB_PASSES"], REG["HW_VARIANT"]


class KpFramesSeq(uvm_sequence):
    """Drives a prepared list of frames (real images, random, corners, malformed)."""

    def __init__(self, name: str = "kp_frames", frames: Frames | None = None) -> None:
        super().__init__(name)
        self.frames: Frames = frames or []

    async def body(self) -> None:
        for beats in self.frames:
            item = KpFrameItem("kp_frame", beats)
            await self.start_item(item)
            await self.finish_item(item)


class EofFlagsSeq(KpFramesSeq):
    """REQ-KPS-4: frames as the whole pipeline's detector sends them, the flags arriving
    only on EOF (SOF flags 0, record bit 1798 = 0)."""

    def __init__(
        self, name: str = "eof_flags", rng: np.random.Generator | None = None, fc0: int = 0
    ) -> None:
        super().__init__(name, eof_flag_frames(rng or np.random.default_rng(0), fc0))


class SofEofFlagsSeq(KpFramesSeq):
    """REQ-KPS-4, REQ-KPS-2: flags on SOF and on EOF (equal, disjoint, overlapping), a
    frame closed by the next SOF, a stray EOF with flags."""

    def __init__(
        self, name: str = "sof_eof_flags", rng: np.random.Generator | None = None, fc0: int = 0
    ) -> None:
        super().__init__(name, sof_eof_flag_frames(rng or np.random.default_rng(0), fc0))


class RegProgramSeq(uvm_sequence):
    """REQ-REG-1: programs a PipelineConfig (unclamped values: the core saturates)."""

    def __init__(self, name: str = "reg_program", cfg: PipelineConfig | None = None) -> None:
        super().__init__(name)
        self.cfg = cfg or PipelineConfig()

    async def body(self) -> None:
        for addr, value in config_writes(self.cfg):
            item = RegItem("reg_w", True, addr, value)
            await self.start_item(item)
            await self.finish_item(item)


class RegReadSeq(uvm_sequence):
    """Reads ``addrs``; ``values`` holds the results in order."""

    def __init__(self, name: str = "reg_read", addrs: list[int] | None = None) -> None:
        super().__init__(name)
        self.addrs = list(addrs or [])
        self.values: list[int] = []

    async def body(self) -> None:
        for addr in self.addrs:
            item = RegItem("reg_r", False, addr)
            await self.start_item(item)
            await self.finish_item(item)
            self.values.append(item.value)


class ReadStatusSeq(RegReadSeq):
    """ID, every REQ-STAT-1 counter and the REQ-HARD-7 registers (they read 0 on the
    base variant); the status scoreboard and the coverage see them via the monitor."""

    def __init__(self, name: str = "read_status") -> None:
        super().__init__(
            name,
            [
                ID_ADDR,
                *COUNTER_ADDRS.values(),
                *HARDENED_ADDRS.values(),
                SCRUB_PASSES_ADDR,
                HW_VARIANT_ADDR,
            ],
        )


class RegWriteSeq(uvm_sequence):
    """Raw register writes ``(addr, value)`` in order, RO and unmapped addresses too."""

    def __init__(
        self, name: str = "reg_write", writes: list[tuple[int, int]] | None = None
    ) -> None:
        super().__init__(name)
        self.writes = list(writes or [])

    async def body(self) -> None:
        for addr, value in self.writes:
            item = RegItem("reg_w", True, addr, value)
            await self.start_item(item)
            await self.finish_item(item)
