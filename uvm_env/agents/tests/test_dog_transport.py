"""The pyramid's layer collector and grey source on fake pins, clock by clock, without a
simulator.

Collector (REQ-DOG-1, REQ-DOG-2): the packed fields of all 24 streams taken apart
(G, signed D, row, column), frames assembled in raster order across decode
batches, complete at W_k*H_k values; a value off its raster position recorded and
not taken in; a new (0, 0) cuts the open frame; a reset cuts every open frame and
starts an epoch.  Source (REQ-SYS-2): one pixel per clock with s_sof_i on a frame's
first, seeded idle cycles, pixels without s_sof_i, resets after the outputs are
quiet."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from siftqual.uvm_env.agents.dog_items import GreyOp, LayerFrameItem
from siftqual.uvm_env.agents.dog_layers import BATCH, DW, GW, N_DOG, N_STREAMS, LayerStreams, clog2
from siftqual.uvm_env.agents.dog_source import GreySource

W, H = 128, 64


class _Handle:
    def __init__(self, read: Callable[[], object]) -> None:
        self.read = read

    def get_signal_val_long(self) -> object:
        return self.read()

    def get_signal_val_binstr(self) -> object:
        return self.read()


class _Port:
    def __init__(self, read: Callable[[], object] = lambda: 0) -> None:
        self.value = 0
        self._handle = _Handle(read)


class _Outputs:
    """dog_pyramid's output ports as packed ints set by the test."""

    def __init__(self) -> None:
        self.now: dict[str, int] = {}
        rw, cw = clog2(H), clog2(W)
        widths = {"gauss": N_STREAMS * GW, "dog": N_DOG * DW, "row": N_STREAMS * rw}
        widths["col"] = N_STREAMS * cw
        self.m_valid_o = _Port(lambda: self.now.get("valid", 0))
        self.err_sof_o = _Port(lambda: self.now.get("err", 0))
        for n, wd in widths.items():
            port = _Port(lambda n=n, wd=wd: format(self.now.get(n, 0), f"0{wd}b"))
            setattr(self, f"m_{n}_o", port)

    def put(self, values: dict[int, tuple[int, int, int, int]]) -> None:
        """{stream: (row, col, G, D)} valid this cycle."""
        rw, cw = clog2(H), clog2(W)
        now = dict.fromkeys(("valid", "gauss", "dog", "row", "col"), 0)
        for s, (row, col, g, d) in values.items():
            now["valid"] |= 1 << s
            now["gauss"] |= g << (s * GW)
            now["row"] |= row << (s * rw)
            now["col"] |= col << (s * cw)
            if s % 6:
                now["dog"] |= (d & 0x1FFF) << ((s - s // 6 - 1) * DW)
        self.now = now


def _items(ls: LayerStreams) -> list[LayerFrameItem]:
    out = []
    while not ls.frames.empty():
        out.append(ls.frames.get_nowait())
    return out


def _raster(dut: _Outputs, ls: LayerStreams, s: int, w: int, n: int, start: int = 0) -> int:
    """``n`` values of stream ``s`` (octave width ``w``) from position ``start``."""
    for p in range(start, start + n):
        dut.put({s: (p // w, p % w, p % 4000, (p % 300) - 150)})
        ls.sample(p)
    return n


def test_all_streams_decode_and_assemble() -> None:
    """REQ-DOG-1, REQ-DOG-2: every stream's frame at once, across decode batches: G, the
    signed D, row and column of all 24 streams taken apart; octave 3's complete."""
    dut = _Outputs()
    ls = LayerStreams(dut, W, H)
    for p in range((W >> 3) * (H >> 3)):  # octave 3's frame size: every stream has it
        vals = {}
        for s in range(N_STREAMS):
            w = W >> (s // 6)
            vals[s] = (p // w, p % w, (p * 7 + s) % 4081, (p % 500) - 250 - s)
        dut.put(vals)
        ls.sample(p)
    ls.flush()
    items = {it.stream: it for it in _items(ls)}
    assert len(items) == N_STREAMS
    p = np.arange((W >> 3) * (H >> 3))
    for (k, i), it in items.items():
        s = k * 6 + i
        assert it.complete == (k == 3), it
        assert np.array_equal(it.frame.gauss, (p * 7 + s) % 4081)
        if i:
            assert it.frame.dog is not None
            assert np.array_equal(it.frame.dog, (p % 500) - 250 - s)
        assert not it.order_errors


def test_frame_complete_across_batches() -> None:
    """REQ-DOG-1: a whole G[0][0] frame (more than one batch) is one complete item."""
    dut = _Outputs()
    ls = LayerStreams(dut, W, H)
    assert W * H > BATCH
    _raster(dut, ls, 0, W, W * H)
    _raster(dut, ls, 0, W, 10)
    assert ls.done() == 0  # the other streams delivered nothing
    ls.flush()
    a, b = _items(ls)
    assert (
        a.complete
        and a.frame.gauss.size == W * H
        and (a.frame.first, a.frame.last) == (0, W * H - 1)
    )
    assert not b.complete and b.frame.gauss.size == 10 and b.index == 1


def test_value_off_position_is_recorded_and_not_taken() -> None:
    """REQ-DOG-1 (raster order): a skipped position is recorded, and every later value
    is off position until the next (0, 0), which cuts the frame."""
    dut = _Outputs()
    ls = LayerStreams(dut, W, H)
    for p in [*range(5), *range(6, 9)]:
        dut.put({7: (p // (W >> 1), p % (W >> 1), 1, 0)})
        ls.sample(p)
    _raster(dut, ls, 7, W >> 1, 3, start=0)  # a new frame: (0, 0) cuts the open one
    ls.flush()
    a, b = _items(ls)
    assert a.frame.gauss.size == 5 and not a.complete
    e = a.order_errors[0]
    assert (e.octave, e.layer, e.row, e.col, e.expected_row, e.expected_col) == (1, 1, 0, 6, 0, 5)
    assert len(a.order_errors) == 3 and ls.order_errors == 3
    assert b.frame.gauss.size == 3 and not b.order_errors


def test_value_after_a_full_frame_is_off_position() -> None:
    """REQ-DOG-1: a full frame closes complete; a value after it other than (0, 0) is
    off position."""
    dut = _Outputs()
    ls = LayerStreams(dut, W, H)
    n = (W >> 3) * (H >> 3)
    _raster(dut, ls, 18, W >> 3, n)
    dut.put({18: (0, 1, 0, 0)})
    ls.sample(n)
    ls.flush()
    a, b = _items(ls)
    assert a.complete and not a.order_errors
    assert b.frame.gauss.size == 0 and len(b.order_errors) == 1


def test_reset_cuts_and_starts_an_epoch() -> None:
    """REQ-KPS-3: a reset cuts the open frames; what follows is epoch 1, frame 0."""
    dut = _Outputs()
    ls = LayerStreams(dut, W, H)
    _raster(dut, ls, 0, W, 100)
    ls.cut()
    _raster(dut, ls, 0, W, 20)
    ls.flush()
    a, b = _items(ls)
    assert (a.epoch, a.index, a.frame.gauss.size, a.complete) == (0, 0, 100, False)
    assert (b.epoch, b.index, b.frame.gauss.size) == (1, 0, 20)
    assert ls.cut_frames == 2


def test_misorder_fault_takes_its_value_one_column_on() -> None:
    """REQ-DOG-1: the test-only fault of the environment's own tests reaches the order
    check (test_dog_env_catches_bugs.py relies on it)."""
    dut = _Outputs()
    ls = LayerStreams(dut, W, H)
    ls.misorder = (0, 0, 0, 3)
    _raster(dut, ls, 0, W, 6)
    ls.flush()
    (a,) = _items(ls)
    assert a.frame.gauss.size == 3
    assert (a.order_errors[0].col, a.order_errors[0].expected_col) == (4, 3)


class _Inputs:
    """dog_pyramid's input ports; records what each rising edge takes."""

    def __init__(self) -> None:
        for n in ("s_valid_i", "s_data_i", "s_sof_i", "rst_ni"):
            setattr(self, n, _Port())
        self.taken: list[tuple[int, int, int]] = []  # (cycle, data, sof)
        self.reset: list[int] = []

    def edge(self, cycle: int) -> None:
        if not self.rst_ni.value:
            self.reset.append(cycle)
        elif self.s_valid_i.value:
            self.taken.append((cycle, self.s_data_i.value, self.s_sof_i.value))


def _drive(src: GreySource, pins: _Inputs, cycles: int) -> None:
    for c in range(1, cycles + 1):
        src.step(c)
        pins.edge(c)


def test_source_frames_stray_pixels_idle_and_reset() -> None:
    """REQ-SYS-2: a cut frame at one pixel per clock, s_sof_i on its first; seeded idle
    cycles; stray pixels without s_sof_i; a reset once the outputs are quiet."""
    pins = _Inputs()
    quiet = [0]
    resets: list[int] = []
    src = GreySource(pins, 4, on_reset=lambda: resets.append(1), quiet=lambda: quiet[0])
    grey = (np.arange(W * H) % 251).astype(np.uint8).reshape(H, W)
    src.push(GreyOp.frame(grey, pixels=10, gap=3))
    src.push(GreyOp.stray(np.array([7, 8, 9])))
    src.push(GreyOp.frame(grey, pixels=200, idle_percent=50))
    src.push(GreyOp.reset(2, settle=5))
    _drive(src, pins, 700)
    assert not resets, "reset before the outputs were quiet"
    quiet[0] = 5
    _drive(src, pins, 10)
    assert resets == [1] and len(pins.reset) == 2 and src.is_drained()
    data = [d for _, d, _ in pins.taken]
    assert data == [*range(10), 7, 8, 9, *range(200)]
    sofs = [c for c, _, s in pins.taken if s]
    assert sofs == src.sof_cycles and sofs[0] == 4
    first_pixels = [c for c, _, _ in pins.taken]
    assert first_pixels[:10] == list(range(4, 14)), "the frame's pixels one per clock"
    assert 100 < src.idle_cycles < 400, src.idle_cycles
