"""The keypoint-stream monitor of sift_core_tb: one transaction per beat the sink took.

:class:`KpStreamMonitor` publishes every beat of REQ-KPS-1 (SOF, KP, EOF) the
DUT gave and the sink accepted, in order, with its epoch, from the transport's
sink (``sift_sink``): the monitor moves beats, never pins.

Test-only fault injection (ConfigDB ``fault``, ``fault_frame``) proves that the
scoreboard reports such bugs; it sits here because the monitor is the DUT's
last word.  Each fault hits the first keypoint of frame ``fault_frame`` (frames
counted by the SOF beats seen since the start of the run): ``flip_desc`` flips
bit 0 of descriptor value q[:data:`FAULT_VALUE`], ``move_kp`` moves the keypoint
by one column (bit 0 of X, REQ-REC-1), ``drop_kp`` loses the beat.
"""

from __future__ import annotations

from siftqual.dut.sift.dv.sift_dv import KP, SOF

from .dv_base_agent import BlockMonitor
from .sift_items import KpBeatItem

#: The descriptor value ``flip_desc`` changes (a value of the centre disc's second bin).
FAULT_VALUE = 9
#: The record bit of REQ-REC-1 ``move_kp`` flips: bit 0 of X (bits 1778:1768).
X_BIT = 1768
FAULTS = ("flip_desc", "move_kp", "drop_kp")


class KpStreamMonitor(BlockMonitor):
    """Every beat the keypoint sink took, one item each, on ``ap``."""

    def build_phase(self) -> None:
        super().build_phase()
        self.frames = 0  #: SOF beats seen
        self.armed = self.fault in FAULTS  #: the fault is still to be made
        self.hit: KpBeatItem | None = None  #: the beat the fault hit (for the tests)

    async def collect(self) -> KpBeatItem:
        return await self.tp.sink.next()

    def inject(self, item: KpBeatItem) -> list[KpBeatItem]:
        self.frames += item.kind == SOF
        if not (self.armed and item.kind == KP and self.frames - 1 == self.fault_frame):
            return [item]
        self.armed = False
        self.hit = item
        if self.fault == "drop_kp":
            return []
        bit = 13 * FAULT_VALUE if self.fault == "flip_desc" else X_BIT
        data = item.data ^ (1 << bit)
        return [
            KpBeatItem(
                item.get_name(), item.kind, data, item.score, item.cycle, item.epoch, item.index
            )
        ]
