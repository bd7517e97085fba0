"""The Ethernet source of the signal transport: the MAC receive stream into frontend_top.

AXI4-Stream, one byte per beat (REQ-RX-16): ``s_tdata_i``, ``s_tvalid_i``,
``s_tlast_i`` and ``s_tuser_i`` (the MAC's bad-frame flag, with tlast) against
``s_tready_o``; a beat not taken is held unchanged until it is.  Besides frames
the source performs the end-of-stream strobe ``eos_i`` (REQ-RX-17) and resets
(``rst_ni``), all in the order queued.

The source does not run a coroutine of its own: the front-end transport calls
:meth:`SignalEthSource.step` once per clock at the falling edge, after the
stage monitors have sampled the outputs.  ``s_tready_o`` depends on registers
only (dut/rx/README.md), so the value read at the falling edge is the one the
next rising edge uses, and a beat offered with it high is taken there.

Zero idle cycles between frames by default (line rate, as the C++ harness);
:meth:`set_gap` adds seeded random idle cycles before a frame.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from .frontend_items import EthOp
from .pin_source import PinSource

#: A frame as :meth:`SignalEthSource.push` takes it: bytes, or (bytes, mac_error).
FrameArg = bytes | tuple[bytes, bool]
#: Cycles the receiver's output must be quiet before a reset snapshot (see reset ops).
SETTLE_CYCLES = 16


class SignalEthSource(PinSource):
    """Frames, end-of-stream strobes and resets, one byte per clock while ready.

    Statistics: ``tready_low_cycles`` (cycles a frame's first beat waited for
    ``s_tready_o``; ``stalls``: the cycles the first such waits began),
    ``violations`` (REQ-RX-18: ``s_tready_o`` low inside a frame), ``beats``
    (accepted), ``gap_cycles`` (idle cycles the gap setting added), ``resets``.
    """

    def __init__(
        self,
        dut: Any,
        on_reset: Callable[[], None] | None = None,
        quiet: Callable[[], int] | None = None,
    ) -> None:
        # What is driven now (written to the pins only when it changes).
        drive = {"s_tvalid_i": 0, "s_tlast_i": 0, "s_tuser_i": 0, "eos_i": 0, "rst_ni": 1}
        super().__init__(dut, drive, on_reset, quiet or (lambda: SETTLE_CYCLES))
        self._pending_eos: list[int] = []  # cycles of overlapping eos strobes not yet driven
        self._gap = 0
        self._rng = random.Random(1)
        self.last_tlast = 0  #: cycle of the last accepted tlast beat
        self.tready_low_cycles = 0
        self.stalls: list[int] = []
        self.waited = 0  # cycles the beat on offer has waited
        self.violations: list[str] = []
        self.beats = 0
        self.gap_cycles = 0
        dut.s_tdata_i.value = 0
        # s_tready_o as an int through its GPI handle (``.value`` costs a LogicArray).
        self._ready = dut.s_tready_o._handle.get_signal_val_long

    # --- the API of the transport contract ---------------------------------------

    def push(self, frames: Sequence[FrameArg]) -> None:
        """Queue Ethernet frames (no FCS), each ``bytes`` or ``(bytes, mac_error)``."""
        for f in frames:
            data, err = (f, False) if isinstance(f, bytes | bytearray) else f
            self.push_op(EthOp.frame(bytes(data), bool(err)))

    def eos(self, delay: int = 0, overlap: bool = False) -> None:
        """Queue the end-of-stream strobe, in order after the frames queued before it."""
        self.push_op(EthOp.eos(delay, overlap))

    def reset(self, cycles: int = 4, cut: bytes = b"", cut_at: int = 0) -> None:
        """Queue a reset of ``cycles`` clocks after ``cut_at`` bytes of ``cut`` (no tlast).

        Before the reset the source pauses (tvalid low: the frame stays cut) until
        the receiver's output has been quiet for :data:`SETTLE_CYCLES`, so the
        status snapshot the transport takes then holds every earlier frame.
        """
        self.push_op(EthOp.reset(cycles, cut, cut_at))

    def push_op(self, op: EthOp) -> None:
        """Queue any :class:`EthOp`."""
        if op.kind == "frame" and not op.data:
            raise ValueError("an Ethernet frame has at least one byte (one beat)")
        if op.kind == "reset" and not 0 <= op.cut_at < max(1, len(op.data)):
            raise ValueError("a cut frame keeps fewer bytes than it has (no tlast)")
        self.queue(op)

    def set_gap(self, percent: int, seed: int) -> None:
        """Before each frame, idle cycles while a draw of ``seed``'s generator falls
        below ``percent``/100 (0: back to back, the default)."""
        self._gap = max(0, min(95, int(percent)))
        self._rng = random.Random(seed)

    def is_drained(self) -> bool:
        """Nothing queued, nothing being driven (an overlapping strobe pending counts)."""
        return not self._ops and not self._pending_eos

    # --- per clock -----------------------------------------------------------------

    def _eos_now(self) -> int:
        """1 when an overlapping strobe is due this cycle (it is then consumed)."""
        if self._pending_eos and self._pending_eos[0] <= self.cycle:
            self._pending_eos.pop(0)
            return 1
        return 0

    def _idle_cycle(self, eos: int = 0) -> None:
        self._set(s_tvalid_i=0, s_tlast_i=0, s_tuser_i=0, eos_i=eos | self._eos_now())

    def _run(self) -> Iterator[None]:
        """The source as a generator: one ``yield`` per clock."""
        while True:
            if not self._ops:
                self._idle_cycle()
                if not self._pending_eos:
                    self._idle.set()
                yield
                continue
            op = self._ops[0]
            if op.kind == "frame":
                yield from self._frame(op)
            elif op.kind == "eos":
                yield from self._strobe(op)
            else:
                yield from self._reset(op)

    def _done(self) -> None:
        self._ops.popleft()

    def _frame(self, op: EthOp) -> Iterator[None]:
        for _ in range(op.gap):
            self._idle_cycle()
            yield
        while self._gap and self._rng.random() * 100 < self._gap:
            self.gap_cycles += 1
            self._idle_cycle()
            yield
        yield from self._beats(op.data, len(op.data), op.mac_error, tlast=True)
        self._done()

    def _beats(self, data: bytes, n: int, user: bool, tlast: bool) -> Iterator[None]:
        """Beats 0..n-1 of ``data``; the last one with tlast (and tuser) if ``tlast``."""
        tdata = self.dut.s_tdata_i
        k = 0
        while k < n:
            last = tlast and k == n - 1
            if last and self._pending_eos:
                # An overlapping strobe belongs before this frame's end: drive it first.
                self._set(s_tvalid_i=0, eos_i=1)
                self._pending_eos.pop(0)
                yield
                continue
            tdata.value = data[k]
            eos = self._eos_now()
            ready = self._ready()
            # A strobe with the tlast beat itself: the next op is an eos of delay 0.
            with_eos = last and ready and self._next_is_eos0()
            self._set(
                s_tvalid_i=1,
                s_tlast_i=int(last),
                s_tuser_i=int(last and user),
                eos_i=eos | with_eos,
            )
            if not ready:
                if k:
                    self.violations.append(
                        f"cycle {self.cycle}: s_tready_o low inside a frame at beat {k} (REQ-RX-18)"
                    )
                else:
                    if self.waited == 0 and len(self.stalls) < 8:
                        self.stalls.append(self.cycle)
                    self.tready_low_cycles += 1
                    self.waited += 1
            yield
            if ready:
                self.waited = 0
                k += 1
                self.beats += 1
                if last:
                    self.last_tlast = self.cycle - 1  # the cycle it was driven in
                    if with_eos:
                        del self._ops[1]  # the eos after this frame went with its tlast

    def _next_is_eos0(self) -> int:
        ops = self._ops
        return int(
            len(ops) > 1 and ops[1].kind == "eos" and ops[1].delay == 0 and not ops[1].overlap
        )

    def _strobe(self, op: EthOp) -> Iterator[None]:
        at = self.last_tlast + op.delay
        self._done()
        if op.overlap:
            self._pending_eos.append(max(at, self.cycle + 1))
            return
        while self.cycle < at:
            self._idle_cycle()
            yield
        self._idle_cycle(eos=1)
        yield

    def _reset(self, op: EthOp) -> Iterator[None]:
        while self._pending_eos:  # strobes queued before the reset go out before it
            self._pending_eos.pop(0)
            self._idle_cycle(eos=1)
            yield
        yield from self._beats(op.data, op.cut_at, False, tlast=False)
        while self._quiet() < SETTLE_CYCLES:
            self._idle_cycle()
            yield
        self._on_reset()  # the transport's snapshot and the monitors' cut
        self._set(s_tvalid_i=0, s_tlast_i=0, s_tuser_i=0, eos_i=0, rst_ni=0)
        for _ in range(max(1, op.cycles)):
            yield
        self._set(rst_ni=1)
        self.resets += 1
        self._done()
        yield
