"""The keypoint-stream sink of the keypoint core's signal transport: kp_ready_i and the beats.

sift_core_tb gives the keypoint stream of REQ-KPS-1 as a valid/ready stream
(``kp_valid_o``, ``kp_kind_o``, ``kp_data_o[1799:0]``, ``kp_score_o``, ``kp_ready_i``).
The transport calls :meth:`KpSink.sample` once per clock at the falling edge:
the sink draws the ready it drives for the next rising edge (low ``stall`` % of
the clocks, seeded) and, when ``kp_valid_o`` is high with it, that edge takes the
beat.  The beat is published one clock later, once the edge is past with
``rst_ni`` high: the grey source may assert the (asynchronous) reset in between
(:meth:`KpSink.cut`, its ``on_reset``), and a beat shown then is never taken.
A reset also starts a new epoch.  The monitor awaits :meth:`KpSink.next`:
whole beats, never pins; the 1800-bit word is read only for a beat taken.

The pins are sift_core_tb's by default; a DUT that only shows the stream
inside it (the pipeline top's ``kp_fire_o``: a beat the matching core takes,
valid and ready at once) names its ``valid`` pin and no ``ready``: the sink
then only observes, and every beat shown is taken at the next edge.
"""

from __future__ import annotations

import random
from typing import Any

from cocotb.queue import Queue

from siftqual.dut.sift.dv.sift_dv import EOF

from .sift_items import KpBeatItem


class KpSink:
    """Takes the beats; ``stall`` % of clocks with ``kp_ready_i`` low.

    Statistics: ``beats`` (taken), ``stall_cycles`` (a beat shown while ready was
    low), ``eofs`` (EOF beats per epoch), ``quiet`` (clocks since a beat was last
    shown), ``epoch`` (resets seen)."""

    def __init__(
        self, dut: Any, valid: str = "kp_valid_o", ready: str | None = "kp_ready_i"
    ) -> None:
        self.dut = dut
        self._valid = getattr(dut, valid)._handle.get_signal_val_long
        self._kind = dut.kp_kind_o._handle.get_signal_val_long
        self._data = dut.kp_data_o._handle.get_signal_val_binstr
        self._score = dut.kp_score_o._handle.get_signal_val_long
        # No ready pin: an observer of a stream another block takes (never stalls it).
        self._ready = getattr(dut, ready)._handle if ready is not None else None
        if self._ready is not None:
            self._ready.set_signal_val_int(0, 1)
        self._rdy = 1
        self._stall = 0
        self._rng = random.Random(0)
        self._pending: KpBeatItem | None = None
        self._queue: Queue[KpBeatItem] = Queue()
        self.beats = self.stall_cycles = self.quiet = self.epoch = 0
        self.eofs: list[int] = [0]
        self._index = 0

    def set_stall(self, percent: int, seed: int) -> None:
        """Hold ``kp_ready_i`` low in ``percent`` % of clocks (a seeded draw per clock)."""
        if not 0 <= percent <= 95:  # 100 would never take a beat
            raise ValueError(f"stall {percent} % is not in 0..95")
        if percent and self._ready is None:
            raise ValueError("this sink only observes the stream: it has no ready to stall")
        self._stall, self._rng = int(percent), random.Random(seed)

    def sample(self, cycle: int) -> None:
        """One falling edge: publish the beat the last edge took, draw the next ready,
        note a beat the next edge takes."""
        if self._pending is not None:
            self._publish(self._pending)
            self._pending = None
        if self._stall:
            rdy = int(self._rng.random() * 100 >= self._stall)
            if rdy != self._rdy:
                self._ready.set_signal_val_int(0, rdy)  # type: ignore[union-attr]
                self._rdy = rdy
        if not self._valid():
            self.quiet += 1
            return
        self.quiet = 0
        if not self._rdy:
            self.stall_cycles += 1
            return
        data = int(self._data(), 2)
        kind = self._kind()
        self._pending = KpBeatItem(
            "kp_beat", kind, data, self._score(), cycle, self.epoch, self._index
        )

    def _publish(self, item: KpBeatItem) -> None:
        self._index += 1
        self.beats += 1
        self.eofs[self.epoch] += item.kind == EOF
        self._queue.put_nowait(item)

    def cut(self) -> None:
        """The reset is asserted before the next edge: the beat noted is not taken, and
        a new epoch starts."""
        self._pending = None
        self.epoch += 1
        self.eofs.append(0)
        self._index = 0

    async def next(self) -> KpBeatItem:
        """The next beat taken, in order."""
        return await self._queue.get()
