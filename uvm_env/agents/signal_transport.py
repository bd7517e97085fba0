"""The ``signal`` transport: match_top's pins driven from Python every clock.

Implements the transport contract of uvm_env/README.md (KpSource, EthSink,
RegPort) for the ports of dut/match/README.md.  Everything happens on the
falling edge of ``clk_i``: the DUT samples on the rising edge and its
outputs (``kp_ready_o``, ``eth_t*_o``, ``reg_rdata_o``) are registers, so a
value read at the falling edge is the one the next rising edge uses.

Besides the contract, each class offers an observation hook the monitors
use (``next_accepted``, ``accessed``) and statistics for coverage.  The AXI4-Stream
hold rule is checked in the sink (REQ-TX-1 interface timing).
"""

from __future__ import annotations

import random
from collections import deque
from typing import Any

import cocotb
from cocotb.queue import Queue
from cocotb.triggers import Event, FallingEdge

from siftqual.dut.dv import clock
from siftqual.model.match_core import Beat, beat_data

#: match_top's inputs that are idle out of reset (the rest are the sources' to drive).
INPUTS = ("kp_valid_i", "reg_we_i", "eth_tready_i")


async def start_clock_and_reset(dut: Any) -> None:
    """10 ns clock on ``clk_i``, an asynchronous reset pulse; returns on a falling edge."""
    await clock.start(dut, clock.PULSE, INPUTS)


class SignalKpSource:
    """Keypoint-stream source: valid/ready, one beat per handshake (REQ-KPS-1)."""

    def __init__(self, dut: Any) -> None:
        self.dut = dut
        self._queue: deque[Beat] = deque()
        self._cur: Beat | None = None
        self._accepted: Queue[Beat] = Queue()
        self._idle = Event()
        self._idle.set()
        self.busy_cycles = 0  #: cycles with valid high and ready low
        self._gap = 0
        self._pace = 0
        self._since = 0  # cycles since the last beat was accepted
        self._taken = 0
        self._rng = random.Random(1)
        dut.kp_valid_i.value = 0
        cocotb.start_soon(self._loop())

    def push(self, beats: list[Beat]) -> None:
        """Queue beats; they leave in order."""
        if beats:
            self._queue.extend(beats)
            self._idle.clear()

    def set_gap(self, percent: int, seed: int) -> None:
        """Idle cycles (valid low) before a beat with probability ``percent``/100 each,
        from ``seed``: the stream's source need not send every cycle (REQ-KPS-1)."""
        self._gap = max(0, min(99, int(percent)))
        self._rng = random.Random(seed)

    def set_pace(self, cycles: int) -> None:
        """At least ``cycles`` idle cycles after each accepted beat: a sparse source like
        the keypoint detector, which finds a keypoint far less often than every cycle."""
        self._pace = max(0, int(cycles))

    def pending(self) -> int:
        """Beats queued or offered, not yet accepted."""
        return len(self._queue) + (self._cur is not None)

    def accepted(self) -> int:
        """Beats the DUT accepted since the source was made."""
        return self._taken

    async def drained(self) -> None:
        """Until every queued beat has been accepted."""
        while self._queue or self._cur is not None:
            self._idle.clear()
            await self._idle.wait()

    async def next_accepted(self) -> Beat:
        """The next beat the DUT accepted (monitor hook), at its handshake."""
        return await self._accepted.get()

    async def _loop(self) -> None:
        dut = self.dut
        while True:
            gap = self._gap and self._cur is None and self._rng.random() * 100 < self._gap
            gap = gap or self._since < self._pace
            self._since += 1
            if self._cur is None and self._queue and not gap:
                self._cur = self._queue.popleft()
                dut.kp_valid_i.value = 1
                dut.kp_kind_i.value = int(self._cur.kind)
                dut.kp_data_i.value = beat_data(self._cur)
                dut.kp_score_i.value = self._cur.score
            elif self._cur is None:
                dut.kp_valid_i.value = 0
            ready = self._cur is not None and bool(int(dut.kp_ready_o.value))
            if self._cur is not None and not ready:
                self.busy_cycles += 1
            await FallingEdge(dut.clk_i)
            if ready and self._cur is not None:
                self._accepted.put_nowait(self._cur)
                self._taken += 1
                self._cur = None
                self._since = 0
                if not self._queue:
                    dut.kp_valid_i.value = 0
                    self._idle.set()


class SignalEthSink:
    """AXI4-Stream 8-bit sink with seeded random ``tready`` stalls; frames end at tlast.

    The pins are ``<prefix>data_o``, ``<prefix>valid_o``, ``<prefix>last_o`` and
    ``<prefix>ready_i``: match_top's ``eth_t*`` by default, the pipeline top's
    ``m_t*`` with ``prefix="m_t"``.  ``delivered`` counts the frames completed."""

    def __init__(self, dut: Any, prefix: str = "eth_t") -> None:
        self.dut = dut
        self.prefix = prefix
        self._tdata = getattr(dut, f"{prefix}data_o")
        self._tvalid = getattr(dut, f"{prefix}valid_o")
        self._tlast = getattr(dut, f"{prefix}last_o")
        self._tready = getattr(dut, f"{prefix}ready_i")
        self._rng = random.Random(1)
        self._stall = 0
        self._frames: Queue[bytes] = Queue()
        self._cur = bytearray()
        self._held: tuple[int, int] | None = None
        self.quiet = 0  #: cycles since tvalid was last high
        self.stall_cycles = 0  #: cycles with tvalid high and tready low
        self.delivered = 0  #: complete frames
        self._tready.value = 1
        self._ready = 1  # what tready is driven to (written only when it changes)
        cocotb.start_soon(self._loop())

    def set_stall(self, percent: int, seed: int) -> None:
        """``tready`` low with probability ``percent``/100 per clock, from ``seed``."""
        self._stall = max(0, min(100, int(percent)))
        self._rng = random.Random(seed)

    async def frame(self) -> bytes:
        """The next complete Ethernet frame, in order."""
        return await self._frames.get()

    def pending(self) -> int:
        """Complete frames not yet taken."""
        return self._frames.qsize()

    async def _loop(self) -> None:
        dut, p = self.dut, self.prefix
        while True:
            await FallingEdge(dut.clk_i)
            ready = int(self._stall == 0 or self._rng.random() * 100 >= self._stall)
            if ready != self._ready:
                self._tready.value = ready
                self._ready = ready
            if not int(dut.rst_ni.value):
                self._cur, self._held = bytearray(), None  # REQ-KPS-3: a reset cuts the frame
                continue
            if not int(self._tvalid.value):
                if self._held is not None:
                    raise AssertionError(f"{p}valid_o fell before tready (AXI4-Stream)")
                self.quiet += 1
                continue
            self.quiet = 0
            beat = (int(self._tdata.value), int(self._tlast.value))
            if self._held is not None and beat != self._held:
                raise AssertionError(f"{p}data_o/tlast changed while stalled (AXI4-Stream)")
            if not ready:
                self._held = beat
                self.stall_cycles += 1
                continue
            self._held = None
            self._cur.append(beat[0])
            if beat[1]:
                self._frames.put_nowait(bytes(self._cur))
                self.delivered += 1
                self._cur = bytearray()


class SignalRegPort:
    """Register port: one access per clock, read data one cycle after the address."""

    def __init__(self, dut: Any) -> None:
        self.dut = dut
        # (is_write, addr, value, event-or-None, result slot)
        self._ops: deque[tuple[bool, int, int, Event | None, list[int]]] = deque()
        self._accessed: Queue[tuple[bool, int, int]] = Queue()
        self._idle = Event()
        self._idle.set()
        dut.reg_we_i.value = 0
        cocotb.start_soon(self._loop())

    def write(self, addr: int, value: int) -> None:
        """Queue a write; it happens before any later access."""
        self._ops.append((True, addr, value & 0xFFFFFFFF, None, []))
        self._idle.clear()

    async def read(self, addr: int) -> int:
        """Read after every queued access."""
        done, slot = Event(), []
        self._ops.append((False, addr, 0, done, slot))
        self._idle.clear()
        await done.wait()
        return slot[0]

    async def idle(self) -> None:
        """Until every queued access has happened."""
        while self._ops:
            self._idle.clear()
            await self._idle.wait()

    async def accessed(self) -> tuple[bool, int, int]:
        """The next completed access (is_write, addr, value) (monitor hook)."""
        return await self._accessed.get()

    async def _loop(self) -> None:
        dut = self.dut
        while True:
            op = self._ops.popleft() if self._ops else None
            if op is not None:
                dut.reg_we_i.value = int(op[0])
                dut.reg_addr_i.value = op[1]
                dut.reg_wdata_i.value = op[2]
            await FallingEdge(dut.clk_i)
            dut.reg_we_i.value = 0
            if op is None:
                continue
            is_write, addr, value, done, slot = op
            if not is_write:
                value = int(dut.reg_rdata_o.value)
                slot.append(value)
                assert done is not None
                done.set()
            self._accessed.put_nowait((is_write, addr, value))
            if not self._ops:
                self._idle.set()
