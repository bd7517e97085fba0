"""Monitors of frontend_top's outputs: one transaction per frame or status snapshot.

* :class:`BayerMonitor`: the receiver's frames (REQ-RX-13, REQ-RX-14), from the
  transport's ``bayer`` stage;
* :class:`RgbMonitor`: the demosaic's RGB and grey frames (REQ-BAYER-1..4,
  REQ-GREY-1), from its ``rgb`` stage;
* :class:`StatusMonitor`: the REQ-RX counters with ``rx_busy_o`` and
  ``rx_block_open_o`` (REQ-RX-15), at the end of a run and before each reset.

Test-only fault injection (ConfigDB ``fault``, ``fault_frame``) proves that the
scoreboard reports such bugs; it sits here because the monitors are the DUT's
last word: ``flip_rgb_pixel`` / ``flip_bayer_pixel`` change the pixel at
(:data:`FAULT_ROW`, :data:`FAULT_COL`) of frame ``fault_frame``, ``drop_rgb_frame``
loses that frame, ``bump_counter`` adds one to ``rx_accepted``.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from .dv_base_agent import BlockMonitor
from .frontend_items import StageFrameItem, StatusItem

#: The pixel the flip faults change.
FAULT_ROW, FAULT_COL = 5, 7


class _StageMonitor(BlockMonitor):
    """Whole frames of one stage of the transport, one item each, on ``ap``."""

    stage = ""
    flip_fault = ""

    async def collect(self) -> tuple[int, int, Any]:
        return await getattr(self.tp, self.stage).frame()

    def inject(self, got: tuple[int, int, Any]) -> list[StageFrameItem]:
        epoch, index, frame = got
        if self.count - 1 == self.fault_frame:
            if self.fault == f"drop_{self.stage}_frame":
                return []
            if self.fault == self.flip_fault:
                frame = self._flip(frame)
        return [StageFrameItem(f"{self.stage}_frame", self.stage, frame, epoch, index)]

    def _flip(self, frame: Any) -> Any:
        px = np.array(frame.pixels)
        i = FAULT_ROW * self.tp.cfg.width + FAULT_COL
        if px.ndim == 1:
            px[i] ^= 0x01
        else:
            px[i, 1] ^= 0x01  # green
        return dataclasses.replace(frame, pixels=px)


class BayerMonitor(_StageMonitor):
    """The receiver's frames: mosaic, frame_count, block_id, flags."""

    stage = "bayer"
    flip_fault = "flip_bayer_pixel"


class RgbMonitor(_StageMonitor):
    """The demosaic's frames: R, G, B, grey and the metadata of the last pixel."""

    stage = "rgb"
    flip_fault = "flip_rgb_pixel"


class StatusMonitor(BlockMonitor):
    """Every status snapshot of the transport, on ``ap``."""

    async def collect(self) -> StatusItem:
        return await self.tp.status.next()

    def inject(self, item: StatusItem) -> list[StatusItem]:
        if self.fault == "bump_counter":
            item.counters["rx_accepted"] += 1
        return [item]
