"""The base of the signal transports' stream sources: operations in order, one clock a step.

A source of a signal transport (the front end's Ethernet source, the
pyramid's grey source) does not run a coroutine of its own: the transport
calls :meth:`PinSource.step` once per clock at the falling edge, after its
collectors have sampled the outputs, to drive the inputs of the next rising
edge.  The source is a generator (:meth:`PinSource._run`, one ``yield`` per
clock) over a queue of operations; what a block's source adds is what one
operation drives.  Inputs are written only when they change (:meth:`_set`):
a write through VPI costs more than the comparison.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterator, Mapping
from typing import Any

from cocotb.triggers import Event


class PinSource:
    """Operations queued in order (:meth:`queue`), performed by :meth:`_run`.

    ``drive``: the inputs written through :meth:`_set` and their values out of
    reset; ``on_reset``: called just before the source asserts ``rst_ni`` (the
    transport's snapshot, its collectors' cut); ``quiet``: cycles the DUT's
    outputs have been quiet (a reset may wait for them to settle).
    """

    def __init__(
        self,
        dut: Any,
        drive: Mapping[str, int],
        on_reset: Callable[[], None] | None,
        quiet: Callable[[], int],
    ) -> None:
        self.dut = dut
        self._ops: deque[Any] = deque()
        self._idle = Event()
        self._idle.set()
        self._on_reset = on_reset or (lambda: None)
        self._quiet = quiet
        self.cycle = 0
        self.resets = 0
        self._drv = dict(drive)
        for name, v in self._drv.items():
            getattr(dut, name).value = v
        self._gen = self._run()

    def queue(self, op: Any) -> None:
        """Queue an operation (after those queued before it)."""
        self._ops.append(op)
        self._idle.clear()

    async def drained(self) -> None:
        """Until every queued operation has been performed."""
        while not self.is_drained():
            self._idle.clear()
            await self._idle.wait()

    def is_drained(self) -> bool:
        """Nothing queued, nothing being driven."""
        return not self._ops

    def step(self, cycle: int) -> None:
        """Drive the inputs for the next rising edge (called at each falling edge)."""
        self.cycle = cycle
        next(self._gen)

    def _set(self, **values: int) -> None:
        for name, v in values.items():
            if self._drv[name] != v:
                getattr(self.dut, name).value = v
                self._drv[name] = v

    def _run(self) -> Iterator[None]:
        """The source as a generator: one ``yield`` per clock."""
        raise NotImplementedError
