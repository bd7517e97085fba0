"""The grey source of the pyramid's signal transport: s_valid_i, s_data_i, s_sof_i, rst_ni.

At most one pixel per clock, no back-pressure, any idle cycles (dut/SPEC.md
REQ-SYS-2): the source performs :class:`~.dog_items.GreyOp` operations in the
order queued.  A frame's first pixel comes with ``s_sof_i``; before each later
pixel, idle cycles while a draw of the source's seeded generator falls below
the op's ``idle_percent``.  A reset first drives idle until the outputs have
been quiet for the op's ``settle`` cycles (the earlier frames' outputs have left,
so the reset cuts only the frame in progress; unless that frame's first pixels
sit just where they hold the previous frame's last values back until more come,
see ``dog_sequences.ResetMidFrameSeq``), then holds ``rst_ni`` low.

The source does not run a coroutine of its own: the transport calls
:meth:`GreySource.step` once per clock at the falling edge, after the layer
collector has sampled the outputs, to drive the inputs of the next rising edge.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Iterator
from typing import Any

from .dog_items import GreyOp
from .pin_source import PinSource


class GreySource(PinSource):
    """Grey frames, stray pixels, idle cycles and resets, in order.

    Statistics: ``pixels`` (driven), ``idle_cycles`` (drawn by the idle setting),
    ``sof_cycles`` (the cycle each frame's first pixel was driven in, in order),
    ``resets``.
    """

    def __init__(
        self,
        dut: Any,
        seed: int,
        on_reset: Callable[[], None] | None = None,
        quiet: Callable[[], int] | None = None,
    ) -> None:
        drive = {"s_valid_i": 0, "s_sof_i": 0, "rst_ni": 1}
        super().__init__(dut, drive, on_reset, quiet or (lambda: 1 << 30))
        self._rng = random.Random(seed)
        self.pixels = 0
        self.idle_cycles = 0
        self.sof_cycles: list[int] = []
        dut.s_data_i.value = 0

    def push(self, op: GreyOp) -> None:
        """Queue an operation."""
        self.queue(op)

    def _run(self) -> Iterator[None]:
        """The source as a generator: one ``yield`` per clock."""
        while True:
            if not self._ops:
                self._set(s_valid_i=0, s_sof_i=0)
                self._idle.set()
                yield
                continue
            op = self._ops[0]
            if op.kind in ("frame", "pixels"):
                yield from self._pixels(op)
            elif op.kind == "idle":
                for _ in range(op.cycles):
                    self._set(s_valid_i=0, s_sof_i=0)
                    yield
            else:
                yield from self._reset(op)
            self._ops.popleft()

    def _pixels(self, op: GreyOp) -> Iterator[None]:
        data = self.dut.s_data_i
        for _ in range(op.gap):
            self._set(s_valid_i=0, s_sof_i=0)
            yield
        sof = int(op.kind == "frame")
        p, rng = op.idle_percent, self._rng
        for k, v in enumerate(op.values().tolist()):
            # The first pixel of a frame comes without a draw (as the C++ harness).
            while p and not (sof and k == 0) and rng.random() * 100 < p:
                self.idle_cycles += 1
                self._set(s_valid_i=0, s_sof_i=0)
                yield
            data.value = v
            first = sof and k == 0
            if first:
                self.sof_cycles.append(self.cycle)
            self._set(s_valid_i=1, s_sof_i=int(first))
            self.pixels += 1
            yield

    def _reset(self, op: GreyOp) -> Iterator[None]:
        self._set(s_valid_i=0, s_sof_i=0)
        while op.settle and self._quiet() < op.settle:
            yield
        self._on_reset()
        self.resets += 1
        self._set(rst_ni=0)
        for _ in range(op.cycles):
            yield
        self._set(rst_ni=1)
        yield
