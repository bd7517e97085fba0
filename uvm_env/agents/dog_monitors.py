"""Monitors of dog_pyramid's outputs: one transaction per layer frame or err_sof_o pulse.

* :class:`LayerMonitor`: every frame of every one of the 24 layer streams
  (REQ-DOG-1: G[k][0..5] with D[k][0..4]), complete or cut, with the values it
  saw off their raster position, from the transport's layer collector;
* :class:`ErrSofMonitor`: every cycle ``err_sof_o`` was high.

Test-only fault injection (ConfigDB ``fault``, ``fault_frame``) proves that the
scoreboard reports such bugs; it sits here because the monitors are the DUT's
last word: ``flip_gauss`` changes G[1][2] at (:data:`FAULT_ROW`,
:data:`FAULT_COL`) of that stream's complete frame ``fault_frame``, ``flip_dog``
D[2][2] (stream (2, 3)) there, ``drop_frame`` loses G[3][5]'s frame,
``extra_frame`` publishes G[0][4]'s twice, ``misorder`` has the collector take
the value of G[1][1] at that position as delivered one column to the right (the
order check's own path), ``drop_err_sof`` loses the first err_sof_o pulse.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .dog_items import ErrSofItem, LayerFrameItem
from .dv_base_agent import BlockMonitor

#: The position the value faults change (inside octave 3's 16 x 8 too).
FAULT_ROW, FAULT_COL = 3, 5
#: The stream of each fault: (octave, layer).
FAULT_STREAMS = {
    "flip_gauss": (1, 2),
    "flip_dog": (2, 3),
    "drop_frame": (3, 5),
    "extra_frame": (0, 4),
    "misorder": (1, 1),
}


class LayerMonitor(BlockMonitor):
    """Every layer frame the transport's collector closed, one item each, on ``ap``."""

    def build_phase(self) -> None:
        super().build_phase()
        self.stream = FAULT_STREAMS.get(self.fault)
        if self.fault == "misorder" and self.stream is not None:
            k, i = self.stream
            s = k * 6 + i
            self.tp.layers.misorder = (s, self.fault_frame, FAULT_ROW, FAULT_COL)

    async def collect(self) -> LayerFrameItem:
        return await self.tp.layers.next()

    def inject(self, item: LayerFrameItem) -> list[LayerFrameItem]:
        hit = item.stream == self.stream and item.complete and item.index == self.fault_frame
        if hit and self.fault == "drop_frame":
            return []
        if hit and self.fault in ("flip_gauss", "flip_dog"):
            item = self._flip(item)
        return [item, item] if hit and self.fault == "extra_frame" else [item]

    def _flip(self, item: LayerFrameItem) -> LayerFrameItem:
        f = item.frame
        i = FAULT_ROW * (self.tp.width >> f.octave) + FAULT_COL
        g, d = np.array(f.gauss), None if f.dog is None else np.array(f.dog)
        if self.fault == "flip_gauss":
            g[i] ^= 1
        elif d is not None:
            d[i] ^= 1
        frame = dataclasses.replace(f, gauss=g, dog=d)
        return LayerFrameItem(
            item.get_name(), frame, item.complete, item.order_errors, item.epoch, item.index
        )


class ErrSofMonitor(BlockMonitor):
    """Every cycle ``err_sof_o`` was high, on ``ap``."""

    def build_phase(self) -> None:
        super().build_phase()
        self.drop = self.fault == "drop_err_sof"

    async def collect(self) -> ErrSofItem:
        epoch, cycle = await self.tp.layers.next_err()
        return ErrSofItem("err_sof", epoch, cycle)

    def inject(self, item: ErrSofItem) -> list[ErrSofItem]:
        if self.drop:  # the first pulse only
            self.drop = False
            return []
        return [item]
