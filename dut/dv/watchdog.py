"""A watchdog in simulated time: a hung design fails its test in seconds, not hours.

A cocotb test that waits for a design that never finishes (a transmitter
that loops, a handshake that never comes) would otherwise keep its job busy
until a wall-clock timeout.  Every block test and every pyuvm test therefore
runs under a :class:`Watchdog`: the test states how long its stimulus may
take in simulated time, scaled to that stimulus (:func:`bound`: expected
cycles x factor + margin), and the watchdog raises :class:`WatchdogExpired`
when the simulated time passes that deadline.  An exception in a background
task fails the running cocotb test at once, so the test is marked failed
with the watchdog's message and the next test starts.

A deadline alone lets a stalled design run until it: a stimulus of 65,000
beats has a bound of millions of cycles, minutes of wall time at the speed
of a stalled simulation.  So a test whose design can push back (a ready
that may stay low) also states a *progress* window
(:func:`watch_progress`): a count of the beats the design took and gave
must move within ``window`` cycles whenever work is pending, and a stall
fails the test within two windows, whatever the stimulus length.  The check
samples the count once a window, never per clock.

Tests declare themselves with :func:`test` instead of ``cocotb.test``: it
starts the test's watchdog with a setup bound, and fails a test that never
stated the bound of its stimulus (:func:`expect`), so no test can run
unbounded by omission.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Awaitable, Callable
from typing import Any

import cocotb
from cocotb.simtime import get_sim_time
from cocotb.triggers import Timer

from siftqual.dut.dv.clock import PERIOD_NS

#: Cycles a test may spend on clock start, reset and setup before it states its bound.
SETUP_CYCLES = 10_000
#: Default slack on an expected cycle count: stalls and latencies the estimate leaves out.
FACTOR = 4.0
#: Default cycles added to every bound (pipeline fill, drain, reads at the end).
MARGIN = 2_000


class WatchdogExpired(AssertionError):  # noqa: N818 (an assertion of the test, by name)
    """The stimulus did not complete within its bound in simulated time."""


def bound(expected_cycles: float, factor: float = FACTOR, margin: int = MARGIN) -> int:
    """Cycles allowed for a stimulus expected to take ``expected_cycles``."""
    return math.ceil(max(0.0, expected_cycles) * factor) + margin


class Watchdog:
    """One deadline in simulated time, moved by :meth:`expect`, checked by a task."""

    def __init__(self, name: str, period_ns: int = PERIOD_NS) -> None:
        self.name = name
        self.period_ns = period_ns
        self.deadline_ns: int | None = None
        self.what = ""
        self.stated = False  #: a bound scaled to the stimulus was given
        self._task: cocotb.task.Task[None] | None = None
        self._progress: cocotb.task.Task[None] | None = None

    def arm(self, cycles: int, what: str) -> None:
        """Deadline ``cycles`` clock periods from now, for the part of the test ``what``."""
        now = int(get_sim_time(unit="ns"))
        self.deadline_ns = now + max(1, int(cycles)) * self.period_ns
        self.what = what
        # A new task: the running one may sleep until a later, older deadline.
        self._cancel()
        self._task = cocotb.start_soon(self._watch())

    def expect(self, cycles: int, what: str) -> None:
        """Like :meth:`arm`, and counts as the test's stimulus bound."""
        self.arm(cycles, what)
        self.stated = True

    def watch_progress(
        self,
        probe: Callable[[], int],
        window: int,
        what: str,
        busy: Callable[[], bool] | None = None,
    ) -> None:
        """Fail when ``probe()`` has not changed for ``window`` cycles while ``busy()``.

        ``probe`` counts what the design did (beats accepted, frames delivered);
        ``busy`` says that work is pending (beats queued, output still due), so an
        idle design between streams is no stall.  Stating a new window replaces
        the old one.  The count is sampled once a window: a stall fails after at
        least one and at most two windows without progress.
        """
        if self._progress is not None and not self._progress.done():
            self._progress.cancel()
        self._progress = cocotb.start_soon(
            self._watch_progress(probe, max(1, int(window)), what, busy)
        )

    async def _watch_progress(
        self, probe: Callable[[], int], window: int, what: str, busy: Callable[[], bool] | None
    ) -> None:
        last = probe()
        while True:
            await Timer(window * self.period_ns, unit="ns")
            now = probe()
            if now == last and (busy is None or busy()):
                cycles = int(get_sim_time(unit="ns")) // self.period_ns
                raise WatchdogExpired(
                    f"watchdog of {self.name}: no progress of {what} for {window} cycles "
                    f"at cycle {cycles} (count {now}) with work pending: the design stalls"
                )
            last = now

    def stop(self) -> None:
        """No deadline and no progress window any more (the test is over)."""
        self.deadline_ns = None
        self._cancel()
        if self._progress is not None and not self._progress.done():
            self._progress.cancel()
        self._progress = None

    def _cancel(self) -> None:
        if self._task is not None and not self._task.done():
            self._task.cancel()
        self._task = None

    async def _watch(self) -> None:
        while self.deadline_ns is not None:
            now = int(get_sim_time(unit="ns"))
            if now >= self.deadline_ns:
                cycles = now // self.period_ns
                raise WatchdogExpired(
                    f"watchdog of {self.name}: {self.what} not complete at cycle {cycles} "
                    f"({now} ns simulated): the design hangs or the bound is too tight"
                )
            await Timer(self.deadline_ns - now, unit="ns")


_current: Watchdog | None = None


def current() -> Watchdog:
    """The running test's watchdog (only :func:`test` tests have one)."""
    if _current is None:
        raise RuntimeError(
            "no watchdog: declare the cocotb test with siftqual.dut.dv.watchdog.test"
        )
    return _current


def expect(cycles: int, what: str) -> None:
    """State the running test's bound: ``what`` must complete within ``cycles`` from now."""
    current().expect(cycles, what)


def watch_progress(
    probe: Callable[[], int], window: int, what: str, busy: Callable[[], bool] | None = None
) -> None:
    """State the running test's progress window (:meth:`Watchdog.watch_progress`)."""
    current().watch_progress(probe, window, what, busy)


TestFunc = Callable[[Any], Awaitable[None]]


def test(cycles: int | None = None, **kwargs: Any) -> Callable[[TestFunc], Any]:
    """``@cocotb.test(**kwargs)`` under a watchdog.

    ``cycles`` states the bound of a test whose stimulus is fixed (a loop
    of so many cycles); otherwise the test calls :func:`expect` once it knows
    its stimulus, within :data:`SETUP_CYCLES` of its start.
    """

    def decorate(func: TestFunc) -> Any:
        @functools.wraps(func)
        async def run(dut: Any) -> None:
            global _current
            wd = Watchdog(func.__qualname__)
            _current = wd
            if cycles is not None:
                wd.expect(cycles, "the test")
            else:
                wd.arm(SETUP_CYCLES, "setup (no stimulus bound stated yet)")
            try:
                await func(dut)
            finally:
                wd.stop()
                _current = None
            assert wd.stated, f"{func.__qualname__} never stated the bound of its stimulus"

        return cocotb.test(**kwargs)(run)

    return decorate
