"""Stage collectors of the front-end signal transport: whole frames taken at the pins.

:class:`BayerStage` watches the receiver's output (``bayer_*``: one mosaic byte
per valid cycle, ``bayer_sof_o``/``bayer_eof_o``, frame_count, block_id and the
final flags with the last pixel, REQ-RX-13/14); :class:`RgbStage` the demosaic's
(``m_*``: R, G, B and grey per valid cycle, ``m_eol_o`` at every row's last pixel,
the frame's metadata with ``m_eof_o``, REQ-BAYER-4, REQ-GREY-1).  Each turns the
pixels of one frame into one :class:`~siftqual.dut.frontend.dv.frontend_harness.Frame`
(as the C++ harness does) and queues it for the stage monitor: the monitors
move transactions, never pixels.

:class:`RgbStage` takes its pin names (:data:`RGB_PINS`, frontend_top's ``m_*``)
so that the pipeline top, whose RGB stream has other names (``rgb_*``,
``grey_o``, ``frame_count_o``, ...), is collected by the same code.

Both are sampled by the transport once per clock at the falling edge, when the
outputs (registers) have settled.  They read through the GPI handles as ints
(as dut/bayer/dv does): the public ``.value`` builds a LogicArray from a binary
string on every read, several times the cost (the ports are two-state in
Verilator).  Stream rules are checked on the way and
collected in ``violations``: a pixel outside a frame, a start inside one,
``m_eol_o`` off a row end; a frame whose pixel count is not W*H is still
delivered, with its count, so the scoreboard names it.  A reset cuts the frame
in delivery (:meth:`_Stage.cut`): it is dropped and counted in ``cut_frames``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from cocotb.queue import Queue

from siftqual.dut.frontend.dv.frontend_harness import Frame

#: At most this many stream-rule violations are kept per stage (the first ones matter).
MAX_VIOLATIONS = 20
_META = ("frame_count", "block_id", "flags")
_CHANNELS = ("r", "g", "b", "grey")
#: The demosaic's output pins of frontend_top, by role (RgbStage's default).
RGB_PINS: Mapping[str, str] = {
    "valid": "m_valid_o",
    **{c: f"m_{c}_o" for c in _CHANNELS},
    "sof": "m_sof_o",
    "eol": "m_eol_o",
    "eof": "m_eof_o",
    **{n: f"m_{n}_o" for n in _META},
}


def _raw(handle: Any) -> Callable[[], int]:
    """A reader of ``handle``'s value as an int, through its GPI handle."""
    return handle._handle.get_signal_val_long


class _Stage:
    """What both stages share: the open frame, the queue, the epoch, the counts."""

    name = ""
    bytes_per_px = 1

    def __init__(self, dut: Any, width: int, height: int) -> None:
        self.dut = dut
        self.w, self.h = width, height
        self.frames: Queue[tuple[int, int, Frame]] = Queue()
        self.px = bytearray()
        self.open = False
        self.sof_cycle = 0
        self.epoch = 0
        self.done = 0  #: frames completed in the current epoch
        self.total = 0  #: frames completed since the start
        self.quiet = 0  #: cycles since the last valid pixel
        self.cut_frames = 0
        self.spans: list[int] = []  #: cycles from first to last pixel of each frame
        self.violations: list[str] = []

    def _violation(self, cycle: int, what: str) -> None:
        if len(self.violations) < MAX_VIOLATIONS:
            self.violations.append(f"{self.name} stage, cycle {cycle}: {what}")

    def _start(self, cycle: int, sof: int) -> bool:
        """Frame bookkeeping of one valid pixel; False when it belongs to no frame."""
        if sof:
            if self.open:
                self._violation(cycle, f"start of frame after {self.pixels()} pixels of one")
            self.px = bytearray()
            self.open = True
            self.sof_cycle = cycle
        elif not self.open:
            self._violation(cycle, "a pixel outside a frame")
            return False
        return True

    def sample(self, cycle: int) -> None:
        """One clock of the stage's output (the transport calls it at each falling edge)."""
        if not self.valid():
            self.quiet += 1
            return
        self.quiet = 0
        if not self._start(cycle, self.sof()):
            return
        self._take(cycle)
        if self.eof():
            self._finish(cycle, *(m() for m in self.meta))

    def _take(self, cycle: int) -> None:
        """The valid pixel of this clock into the open frame (the stage's ports)."""
        raise NotImplementedError

    def pixels(self) -> int:
        """Pixels of the open frame so far."""
        return len(self.px) // self.bytes_per_px

    def _finish(self, cycle: int, fc: int, bid: int, flags: int) -> None:
        arr = np.frombuffer(bytes(self.px), np.uint8)
        if self.bytes_per_px > 1:
            arr = arr.reshape(-1, self.bytes_per_px)
        frame = Frame(fc, bid, flags, self.sof_cycle, cycle, arr)
        self.frames.put_nowait((self.epoch, self.done, frame))
        self.spans.append(cycle - self.sof_cycle + 1)
        self.done += 1
        self.total += 1
        self.open = False
        self.px = bytearray()

    def cut(self) -> None:
        """A reset: the frame in delivery is dropped, a new epoch starts."""
        if self.open:
            self.cut_frames += 1
        self.open = False
        self.px = bytearray()
        self.epoch += 1
        self.done = 0

    async def frame(self) -> tuple[int, int, Frame]:
        """The next whole frame: (epoch, index in the epoch, frame)."""
        return await self.frames.get()


class BayerStage(_Stage):
    """The receiver's frames (``bayer_*``): W*H mosaic bytes each."""

    name = "bayer"

    def __init__(self, dut: Any, width: int, height: int) -> None:
        super().__init__(dut, width, height)
        self.valid, self.data = _raw(dut.bayer_valid_o), _raw(dut.bayer_data_o)
        self.sof, self.eof = _raw(dut.bayer_sof_o), _raw(dut.bayer_eof_o)
        self.meta = [_raw(getattr(dut, f"bayer_{n}_o")) for n in _META]

    def _take(self, cycle: int) -> None:
        self.px.append(self.data())


class RgbStage(_Stage):
    """The demosaic's frames (``pins``, by default frontend_top's ``m_*``): (W*H, 4)
    R G B grey each."""

    name = "rgb"
    bytes_per_px = 4

    def __init__(
        self, dut: Any, width: int, height: int, pins: Mapping[str, str] = RGB_PINS
    ) -> None:
        super().__init__(dut, width, height)

        def pin(role: str) -> Callable[[], int]:
            return _raw(getattr(dut, pins[role]))

        self.eol_name = pins["eol"]
        self.valid = pin("valid")
        self.r, self.g, self.b, self.y = (pin(c) for c in _CHANNELS)
        self.sof, self.eol, self.eof = pin("sof"), pin("eol"), pin("eof")
        self.meta = [pin(n) for n in _META]

    def _take(self, cycle: int) -> None:
        n = len(self.px) >> 2
        self.px += bytes((self.r(), self.g(), self.b(), self.y()))
        eol = self.eol()
        if eol != (n % self.w == self.w - 1):
            self._violation(cycle, f"{self.eol_name} {eol} at pixel {n} (row length {self.w})")
