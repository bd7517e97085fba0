"""AXI4-Stream byte/beat streams of the blocks: a source and a sink, both checking the rules.

The blocks name their stream ports ``<prefix>_tdata_o``/``_tvalid_o``/
``_tlast_o`` (``_tuser_o`` where present) with ``<prefix>_tready_i`` on an
output, and ``_i``/``_o`` the other way round on an input.  The benches are
cycle-accurate and one coroutine per clock: inputs are written after the
rising edge and everything is read at the falling edge, when it has settled
and is what the next rising edge samples.  :class:`AxisSink` and
:class:`AxisSource` are therefore stepped by the bench (``drive`` then
``sample``) or run their own falling-edge loop (:meth:`AxisSink.start`);
why this is not cocotbext-axi is in the README.

The hold rule (AXI4-Stream, REQ-TX-9): while ``tvalid && !tready``,
``tvalid`` stays high and ``tdata``/``tlast``/``tuser`` stay stable.
"""

from __future__ import annotations

import random
from typing import Any

import cocotb
from cocotb.simtime import get_sim_time
from cocotb.triggers import FallingEdge

from siftqual.dut.dv.clock import PERIOD_NS


class HoldRule:
    """The AXI4-Stream hold rule on one stream, checked once per clock."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.held: tuple[int, ...] | None = None

    def check(self, valid: int, ready: int, beat: tuple[int, ...]) -> None:
        """One cycle's ``tvalid``, ``tready`` and (``tdata``, ``tlast``[, ``tuser``])."""
        if self.held is not None:
            assert valid, f"{self.name}: tvalid fell before tready (AXI4-Stream)"
            assert beat == self.held, (
                f"{self.name}: tdata/tlast/tuser changed while stalled (AXI4-Stream): "
                f"{self.held} -> {beat}"
            )
        self.held = beat if valid and not ready else None

    def clear(self) -> None:
        """A reset ends the stall (and the beat on offer)."""
        self.held = None


class AxisSink:
    """Receiver of a byte stream: seeded random ``tready``, frames on ``tlast``, the rule.

    ``p_ready`` is the chance that ``tready`` is high in a cycle (1.0: always,
    without drawing); with ``long_stall`` = (chance, (min, max)) it is now and
    then held low for a random number of cycles.  ``frames`` collects every
    completed frame, ``ends`` the cycle of each accepted ``tlast`` beat,
    ``quiet`` counts the cycles since ``tvalid`` was last high.
    """

    def __init__(
        self,
        dut: Any,
        prefix: str,
        rng: random.Random,
        p_ready: float = 1.0,
        long_stall: tuple[float, tuple[int, int]] | None = None,
        clk: str = "clk_i",
    ) -> None:
        self.dut = dut
        self.clk = getattr(dut, clk)
        self.rng = rng
        self.p_ready = p_ready
        self.long_stall = long_stall
        self.tdata = getattr(dut, f"{prefix}_tdata_o")
        self.tvalid = getattr(dut, f"{prefix}_tvalid_o")
        self.tlast = getattr(dut, f"{prefix}_tlast_o")
        self.tready = getattr(dut, f"{prefix}_tready_i")
        self.tuser = getattr(dut, f"{prefix}_tuser_o", None)
        self.rule = HoldRule(prefix)
        self.frames: list[bytes] = []
        self.cur = bytearray()
        self.ends: list[int] = []
        self.quiet = 0
        self.stall_until = 0
        self.ready = 0

    @staticmethod
    def stall_percent(percent: int) -> float:
        """``p_ready`` of a sink that stalls ``percent`` % of the cycles."""
        return 1.0 - percent / 100.0

    def drive(self, cycle: int) -> int:
        """Decide and drive ``tready`` for the coming rising edge; returns it."""
        if self.long_stall is not None and cycle >= self.stall_until:
            chance, (lo, hi) = self.long_stall
            if chance > 0 and self.rng.random() < chance:
                self.stall_until = cycle + self.rng.randrange(lo, hi)
        ready = cycle >= self.stall_until and (
            self.p_ready >= 1.0 or self.rng.random() < self.p_ready
        )
        self.ready = int(ready)
        self.tready.value = self.ready
        return self.ready

    def sample(self) -> tuple[int, int] | None:
        """At the falling edge: check the rule; the (data, last) beat taken, if one is."""
        valid = int(self.tvalid.value)
        beat = (int(self.tdata.value), int(self.tlast.value))
        full = beat if self.tuser is None else (*beat, int(self.tuser.value))
        self.rule.check(valid, self.ready, full)
        if not valid:
            self.quiet += 1
            return None
        self.quiet = 0
        if not self.ready:
            return None
        self.cur.append(beat[0])
        if beat[1]:
            self.frames.append(bytes(self.cur))
            self.cur = bytearray()
            self.ends.append(int(get_sim_time(unit="ns")) // PERIOD_NS)
        return beat

    def cut(self) -> None:
        """A reset: the frame in progress is left unfinished (REQ-KPS-3)."""
        self.cur = bytearray()
        self.rule.clear()

    def start(self, rst: str = "rst_ni") -> None:
        """Run on its own: every falling edge drive ``tready``, then sample (cut in reset)."""
        self.tready.value = 1
        cocotb.start_soon(self._loop(getattr(self.dut, rst)))

    async def _loop(self, rst: Any) -> None:
        cycle = 0
        while True:
            await FallingEdge(self.clk)
            self.drive(cycle)
            cycle += 1
            if not int(rst.value):
                self.cut()
                continue
            self.sample()


class AxisSource:
    """Sender of (data, last) beats: ``tvalid`` with chance ``p_valid``, held until taken.

    Ports ``<prefix>_tdata_i``/``_tvalid_i``/``_tlast_i`` and ``<prefix>_tready_o``.
    """

    def __init__(self, dut: Any, prefix: str, rng: random.Random, p_valid: float = 1.0) -> None:
        self.rng = rng
        self.p_valid = p_valid
        self.tdata = getattr(dut, f"{prefix}_tdata_i")
        self.tvalid = getattr(dut, f"{prefix}_tvalid_i")
        self.tlast = getattr(dut, f"{prefix}_tlast_i")
        self.tready = getattr(dut, f"{prefix}_tready_o")
        self.beats: list[tuple[int, int]] = []
        self._next = 0
        self.on = False  #: a beat is on offer

    def push(self, beats: list[tuple[int, int]]) -> None:
        """Queue beats behind the ones not yet sent."""
        self.beats.extend(beats)

    def pending(self) -> int:
        """Beats not yet taken."""
        return len(self.beats) - self._next

    def drive(self) -> None:
        """After the rising edge: offer the next beat (a beat on offer stays as it is)."""
        if not self.on and self.pending() and self.rng.random() < self.p_valid:
            data, last = self.beats[self._next]
            self.tdata.value = data
            self.tlast.value = last
            self.on = True
        self.tvalid.value = int(self.on)

    def sample(self) -> bool:
        """At the falling edge: whether the beat on offer is taken by the coming edge."""
        if self.on and int(self.tready.value):
            self._next += 1
            self.on = False
            return True
        return False

    def clear(self) -> None:
        """A reset: nothing on offer, the queue forgotten."""
        self.beats = []
        self._next = 0
        self.on = False
        self.tvalid.value = 0
