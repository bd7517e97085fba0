"""The layer collector of the pyramid's signal transport: 24 streams into frames at the pins.

dog_pyramid leaves every layer as a stream of its own (REQ-DOG-1): stream
(k, i) is ``m_valid_o[k][i]`` with G[k][i] (``m_gauss_o[k][i]``) and, for
i >= 1, D[k][i-1] (``m_dog_o[k][i-1]``), at (``m_row_o[k][i]``,
``m_col_o[k][i]``) in octave pixels, raster order.  :class:`LayerStreams` is
sampled by the transport once per clock at the falling edge (the outputs are
registers): it reads the packed ``m_valid_o`` (24 bits) as an int and, only in
a cycle with any stream valid, the four packed value vectors once each as bit
strings, through their GPI handles (the public ``.value`` builds a LogicArray
per read).  Those raw words are kept; every :data:`BATCH` active cycles, and
whenever frames are asked for, numpy takes the packed fields apart for the
whole batch at once (a field per stream and cycle in Python costs more than
the simulator's clock).

Assembly follows the C++ harness (dut/dog/dv/harness/dog_tb.cpp): a stream's
frame starts at its (0, 0) (closing the open one, cut) and takes the values in
raster order; complete at W_k*H_k values.  A value at any other position than
the next one is an order error: recorded (cycle, position, expected position)
and not taken in.  A reset (:meth:`LayerStreams.cut`) and the end of a run
(:meth:`LayerStreams.flush`) close the open frames, cut.  Every frame, complete
or cut, is queued once as a :class:`~.dog_items.LayerFrameItem` for the layer
monitor: the monitor moves transactions, never values.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from typing import Any

import numpy as np
from cocotb.queue import Queue

from siftqual.dut.dog.dv.dog_harness import N_GAUSS, N_OCTAVES, LayerFrame, OrderError

from .dog_items import LayerFrameItem

#: Widths of a Gaussian and a DoG value (dog_pkg GW, DW; REQ-DOG-2).
GW, DW = 12, 13
#: Streams; DoG streams (layers 1..5 of each octave carry D[k][0..4]).
N_STREAMS, N_DOG = N_OCTAVES * N_GAUSS, N_OCTAVES * (N_GAUSS - 1)
#: Active cycles kept raw before numpy decodes them.
BATCH = 512
#: Order errors kept per stream frame (the first ones say what went wrong).
MAX_ORDER_ERRORS = 20


def clog2(n: int) -> int:
    """$clog2 of SystemVerilog."""
    return max(0, (int(n) - 1).bit_length())


def _long(handle: Any) -> Callable[[], int]:
    """A reader of a port of at most 32 bits as an int, through its GPI handle."""
    return handle._handle.get_signal_val_long


def _binstr(handle: Any) -> Callable[[], str]:
    """A reader of a wide packed port's bits, MSB first (VPI's form of a wide value)."""
    return handle._handle.get_signal_val_binstr


def fields(words: list[str], n: int, width: int) -> np.ndarray:
    """(len(words), n) int64: field j of each packed word, bits [j*width +: width]."""
    bits = np.frombuffer("".join(words).encode(), np.uint8).reshape(len(words), -1) - 48
    lsb_first = bits[:, ::-1][:, : n * width].reshape(len(words), n, width)
    return lsb_first.astype(np.int64) @ (1 << np.arange(width, dtype=np.int64))


class _Stream:
    """The open frame of one layer stream."""

    def __init__(self, octave: int, layer: int, width: int, height: int) -> None:
        self.octave, self.layer = octave, layer
        self.w, self.size = width, width * height
        self.n = 0  #: values of the open frame
        self.g: list[np.ndarray] = []
        self.d: list[np.ndarray] = []
        self.first = self.last = 0
        self.errors: list[OrderError] = []
        self.index = 0  #: frames closed in the current epoch
        self.done = 0  #: complete frames in the current epoch

    def take(self, cyc: np.ndarray, pos: np.ndarray, g: np.ndarray, d: np.ndarray | None) -> None:
        """Values in raster order from the open frame's next position on (the caller
        checked that they are)."""
        if not self.n:
            self.first = int(cyc[0])
        self.last = int(cyc[-1])
        self.n += pos.size
        self.g.append(g)
        if d is not None:
            self.d.append(d)

    def order_error(self, cycle: int, pos: int) -> None:
        if len(self.errors) < MAX_ORDER_ERRORS:
            er, ec = divmod(self.n, self.w) if self.n < self.size else (-1, -1)
            row, col = divmod(pos, self.w)
            self.errors.append(OrderError(self.octave, self.layer, cycle, row, col, er, ec))

    def close(self, epoch: int) -> LayerFrameItem | None:
        """The open frame (cut unless full) with its order errors; None if nothing is held."""
        if not self.n and not self.errors:
            return None
        g = np.concatenate(self.g).astype(np.int16) if self.g else np.zeros(0, np.int16)
        d = None
        if self.layer:
            d = np.concatenate(self.d).astype(np.int16) if self.d else np.zeros(0, np.int16)
        frame = LayerFrame(self.octave, self.layer, self.first, self.last, g, d)
        complete = self.n == self.size
        item = LayerFrameItem("layer_frame", frame, complete, self.errors, epoch, self.index)
        self.index += 1
        self.done += int(complete)
        self.n, self.g, self.d, self.errors = 0, [], [], []
        return item


class LayerStreams:
    """Every layer stream of dog_pyramid, assembled into frames (see the module doc).

    Statistics: ``quiet`` (cycles since any stream was valid), ``order_errors``
    (every order error seen), ``err_cycles`` ((epoch, cycle) of every cycle
    ``err_sof_o`` was high), ``cut_frames`` (frames queued cut).
    """

    def __init__(self, dut: Any, width: int, height: int) -> None:
        self.w, self.h = width, height
        self.row_w, self.col_w = clog2(height), clog2(width)
        self.valid, self.err = _long(dut.m_valid_o), _long(dut.err_sof_o)
        self.words = [_binstr(getattr(dut, f"m_{n}_o")) for n in ("gauss", "dog", "row", "col")]
        self.streams = [
            _Stream(k, i, width >> k, height >> k) for k in range(N_OCTAVES) for i in range(N_GAUSS)
        ]
        self.frames: Queue[LayerFrameItem] = Queue()
        self.errs: Queue[tuple[int, int]] = Queue()
        self._raw: list[tuple[Any, ...]] = []  # (cycle, valid, gauss, dog, row, col)
        self.epoch = 0
        self.quiet = 0
        self.order_errors = 0
        self.cut_frames = 0
        self.err_cycles: list[tuple[int, int]] = []
        #: Test-only (the layer monitor's ``misorder`` fault): (stream, frame index, row,
        #: col) whose value is taken as delivered one column to the right.
        self.misorder: tuple[int, int, int, int] | None = None

    def sample(self, cycle: int) -> None:
        """One clock of the outputs."""
        if self.err():
            self.err_cycles.append((self.epoch, cycle))
            self.errs.put_nowait((self.epoch, cycle))
        v = self.valid()
        if not v:
            self.quiet += 1
            return
        self.quiet = 0
        g, d, r, c = self.words
        self._raw.append((cycle, v, g(), d(), r(), c()))
        if len(self._raw) >= BATCH:
            self._decode()

    def _decode(self) -> None:
        """Take the kept cycles apart and assemble them, stream by stream."""
        raw, self._raw = self._raw, []
        if not raw:
            return
        cyc = np.array([x[0] for x in raw], np.int64)
        valid = np.array([x[1] for x in raw], np.int64)
        g = fields([x[2] for x in raw], N_STREAMS, GW)
        d = fields([x[3] for x in raw], N_DOG, DW)
        d = np.where(d & 0x1000, d - 0x2000, d)
        rows = fields([x[4] for x in raw], N_STREAMS, self.row_w)
        cols = fields([x[5] for x in raw], N_STREAMS, self.col_w)
        for s, st in enumerate(self.streams):
            at = np.flatnonzero((valid >> s) & 1)
            if not at.size:
                continue
            q = s - s // N_GAUSS - 1  # D[k][i-1]: index k*5 + i-1 of m_dog_o
            dq = d[at, q] if st.layer else None
            self._assemble(st, cyc[at], rows[at, s] * st.w + cols[at, s], g[at, s], dq)

    def _assemble(
        self, st: _Stream, cyc: np.ndarray, pos: np.ndarray, g: np.ndarray, d: np.ndarray | None
    ) -> None:
        """One stream's values of a batch: split at every (0, 0); a segment in raster
        order from the open frame's next position is taken at once, any other value
        by value (the rules of the module doc)."""
        starts = np.flatnonzero(pos == 0)
        bounds = [0, *starts.tolist(), pos.size]
        for a, b in itertools.pairwise(bounds):
            if a == b:
                continue
            if pos[a] == 0:
                self._queue(st.close(self.epoch))
            seg = pos[a:b] if self.misorder is None else self._misorder(st, pos[a:b])
            if st.n + seg.size <= st.size and np.array_equal(seg, np.arange(st.n, st.n + seg.size)):
                st.take(cyc[a:b], seg, g[a:b], None if d is None else d[a:b])
            else:
                for j in range(a, b):
                    self._one(st, cyc[j : j + 1], seg[j - a : j - a + 1], g, d, j)
            if st.n == st.size:
                self._queue(st.close(self.epoch))

    def _one(
        self,
        st: _Stream,
        cyc: np.ndarray,
        pos: np.ndarray,
        g: np.ndarray,
        d: np.ndarray | None,
        j: int,
    ) -> None:
        """Value ``j`` of a segment not all in order (a full frame closes at once, so
        the next position is ``st.n``)."""
        if int(pos[0]) != st.n:
            st.order_error(int(cyc[0]), int(pos[0]))
            self.order_errors += 1
            return
        st.take(cyc, pos, g[j : j + 1], None if d is None else d[j : j + 1])
        if st.n == st.size:
            self._queue(st.close(self.epoch))

    def _misorder(self, st: _Stream, seg: np.ndarray) -> np.ndarray:
        """The ``misorder`` fault on a segment of stream ``st``'s frame ``st.index``."""
        stream, index, frow, fcol = self.misorder  # type: ignore[misc]
        if self.streams.index(st) != stream or st.index != index:
            return seg
        at = frow * st.w + fcol
        return np.where(seg == at, at + 1, seg)

    def _queue(self, item: LayerFrameItem | None) -> None:
        if item is not None:
            self.cut_frames += int(not item.complete)
            self.frames.put_nowait(item)

    def done(self) -> int:
        """Complete frames of the current epoch in every stream (the fewest of any)."""
        self._decode()
        return min(st.done for st in self.streams)

    def flush(self) -> None:
        """The end of a run: the open frames, cut."""
        self._decode()
        for st in self.streams:
            self._queue(st.close(self.epoch))

    def cut(self) -> None:
        """A reset: the open frames, cut; a new epoch starts."""
        self.flush()
        self.epoch += 1
        for st in self.streams:
            st.index = st.done = 0

    async def next(self) -> LayerFrameItem:
        """The next frame of any stream, in the order they closed."""
        return await self.frames.get()

    async def next_err(self) -> tuple[int, int]:
        """The next cycle ``err_sof_o`` was high: (epoch, cycle)."""
        return await self.errs.get()
