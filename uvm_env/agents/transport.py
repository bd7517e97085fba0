"""The transport contract of uvm_env/README.md and the choice between its two
implementations (ConfigDB key ``transport``: ``"signal"`` or ``"fast"``).

Monitors need two observation hooks beyond the contract:
``await KpSource.next_accepted() -> Beat`` and
``await RegPort.accessed() -> (is_write, addr, value)``.  The signal transport
has them at the pins; for the fast one :class:`TappedKpSource` and
:class:`TappedRegPort` derive them from its API."""

from __future__ import annotations

import inspect
from dataclasses import dataclass
from typing import Any, Protocol

from siftqual.model.match_core import Beat


class KpSource(Protocol):
    """Keypoint-stream source (REQ-KPS-1)."""

    def push(self, beats: list[Beat]) -> None: ...

    def pending(self) -> int: ...

    def accepted(self) -> int: ...

    async def drained(self) -> None: ...


class EthSink(Protocol):
    """Ethernet output sink (AXI4-Stream, REQ-TX-1)."""

    def set_stall(self, percent: int, seed: int) -> None: ...

    async def frame(self) -> bytes: ...

    def pending(self) -> int: ...


class RegPort(Protocol):
    """Register port (REQ-REG-1)."""

    def write(self, addr: int, value: int) -> Any: ...

    async def read(self, addr: int) -> int: ...


@dataclass
class Transports:
    """One DUT's three transports, the name they were chosen by and the DUT handle."""

    name: str
    kp: KpSource
    eth: EthSink
    reg: RegPort
    dut: Any


async def maybe_await(value: Any) -> None:
    """Awaits ``value`` if it is awaitable: the fast RegPort.write may be either."""
    if inspect.isawaitable(value):
        await value


class TappedKpSource:
    """A KpSource without a per-beat observation hook, observed at its API: the beats
    pushed, published in order as the source's ``accepted()`` count (beats taken by
    the DUT since its last clear) passes them.  Used for the fast transport, which
    never wakes Python per beat; the order the predictor needs is exact, the time
    of publication is per drained queue."""

    def __init__(self, inner: Any) -> None:
        from cocotb.triggers import Event

        self.inner = inner
        self._pushed: list[Beat] = []
        self._published = 0
        self._base = int(inner.accepted())
        self._new = Event()

    def push(self, beats: list[Beat]) -> None:
        self._pushed.extend(beats)
        self.inner.push(beats)
        self._new.set()

    async def drained(self) -> None:
        await self.inner.drained()

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)

    async def next_accepted(self) -> Beat:
        """The next accepted beat, in push order."""
        while True:
            taken = int(self.inner.accepted()) - self._base
            if self._published < min(taken, len(self._pushed)):
                beat = self._pushed[self._published]
                self._published += 1
                return beat
            if self._published >= len(self._pushed):
                self._new.clear()
                await self._new.wait()
            else:
                await self.inner.drained()


class TappedRegPort:
    """A RegPort observed at its API: every write when queued, every read when done."""

    def __init__(self, inner: Any) -> None:
        from cocotb.queue import Queue

        self.inner = inner
        self._accessed: Queue[tuple[bool, int, int]] = Queue()

    def write(self, addr: int, value: int) -> Any:
        self._accessed.put_nowait((True, addr, value & 0xFFFFFFFF))
        return self.inner.write(addr, value)

    async def read(self, addr: int) -> int:
        value = await self.inner.read(addr)
        self._accessed.put_nowait((False, addr, value))
        return value

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)

    async def accessed(self) -> tuple[bool, int, int]:
        """The next access (monitor hook)."""
        return await self._accessed.get()


async def open_transports(dut: Any, name: str) -> Transports:
    """Start clock and reset and build the transports named ``name``."""
    if name == "signal":
        from .signal_transport import (
            SignalEthSink,
            SignalKpSource,
            SignalRegPort,
            start_clock_and_reset,
        )

        await start_clock_and_reset(dut)
        return Transports(name, SignalKpSource(dut), SignalEthSink(dut), SignalRegPort(dut), dut)
    if name == "fast":
        # Owned by the fast-path engineer; its constructor signature is theirs.
        from siftqual.uvm_env.fastpath import bridge

        start = getattr(bridge, "start", None)
        if start is not None:
            await maybe_await(start(dut))
        return Transports(
            name,
            TappedKpSource(bridge.FastKpSource(dut)),
            bridge.FastEthSink(dut),
            TappedRegPort(bridge.FastRegPort(dut)),
            dut,
        )
    raise ValueError(f"transport {name!r}: 'signal' or 'fast'")
