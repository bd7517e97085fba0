"""Python side of the fast transport (uvm_env/README.md, ConfigDB ``transport="fast"``).

The classes move whole transactions between Python and the C queues of
``c/sq_fastpath.cpp`` through ctypes; ``sv/match_tb_top.sv`` works the pins
every clock without Python.  Coroutines wait only on the tb top's few
VPI-visible control signals (``frames_done``, ``reads_done``, ``src_empty``),
never on the clock, so Python wakes once per output frame, per register read
and per drained queue.
"""

from __future__ import annotations

import ctypes
from collections.abc import Iterable
from functools import cache
from typing import TYPE_CHECKING, Any

from cocotb.triggers import RisingEdge, Timer, ValueChange

if TYPE_CHECKING:
    # The model (numpy, scipy) costs seconds of simulator start-up; only
    # encode_beats needs it, and only for SOF beats.
    from siftqual.model.match_core import Beat

RECORD_BYTES = 225
#: One queued beat: kind byte, score (u16 little-endian), the 1800-bit word MSB first.
BEAT_BYTES = 1 + 2 + RECORD_BYTES
#: Large enough for any Ethernet frame the core sends (tx_max_payload <= 2047).
_MAX_FRAME = 4096

_u64, _i64, _u32, _int = ctypes.c_uint64, ctypes.c_int64, ctypes.c_uint32, ctypes.c_int
_SIGNATURES: dict[str, tuple[Any, list[Any]]] = {
    "sq_instance": (ctypes.c_void_p, []),
    "sq_dpi_calls": (_u64, []),
    "sq_clear": (None, []),
    "sq_kp_push": (None, [ctypes.c_char_p, ctypes.c_size_t]),
    "sq_kp_pending": (_u64, []),
    "sq_kp_accepted": (_u64, []),
    "sq_eth_set_stall": (None, [_u32, _u32]),
    "sq_eth_pending": (_u64, []),
    "sq_eth_frames": (_u64, []),
    "sq_eth_cuts": (_u64, []),
    "sq_eth_front_len": (_i64, []),
    "sq_eth_pop": (_i64, [ctypes.c_void_p, ctypes.c_size_t]),
    "sq_reg_push": (_u64, [_int, _int, _u32]),
    "sq_reg_results": (_u64, []),
    "sq_reg_result_at": (_u32, [_u64]),
}


@cache
def lib() -> ctypes.CDLL:
    """The C side inside this simulator process.

    ``CDLL(None)`` is ``dlopen(NULL)``: the executable's own symbols, exported
    by ``-rdynamic``, i.e. the very state the DPI calls use.  Outside the
    fast-path simulator the lookup fails (AttributeError), never binds a copy.
    """
    dll = ctypes.CDLL(None)
    for name, (res, args) in _SIGNATURES.items():
        fn = getattr(dll, name)
        fn.restype = res
        fn.argtypes = args
    return dll


def encode_beats(beats: Iterable[Beat]) -> bytes:
    """Beats as the C queue's records: kind byte, score, then the 1800-bit word MSB first."""
    parts: list[bytes] = []
    for b in beats:
        kind = int(b.kind)
        parts.append(bytes((kind,)) + b.score.to_bytes(2, "little"))
        if kind == 0:  # KP: the data word is the record's bytes
            parts.append(b.record)
        else:
            from siftqual.model.match_core import beat_data

            parts.append(beat_data(b).to_bytes(RECORD_BYTES, "big"))
    return b"".join(parts)


class FastKpSource:
    """Keypoint-stream source (REQ-KPS-1): beats go to the tb top's DPI queue."""

    def __init__(self, dut: Any) -> None:
        self.dut = dut
        self.lib = lib()

    def push(self, beats: list[Beat]) -> None:
        """Queue beats; they follow every register operation queued before them."""
        data = encode_beats(beats)
        self.lib.sq_kp_push(data, len(data) // BEAT_BYTES)

    def push_encoded(self, data: bytes) -> None:
        """Queue beats already in :func:`encode_beats` form (a stimulus file, say)."""
        if len(data) % BEAT_BYTES:
            raise ValueError(f"{len(data)} bytes is not a whole number of {BEAT_BYTES}-byte beats")
        self.lib.sq_kp_push(data, len(data) // BEAT_BYTES)

    def pending(self) -> int:
        """Beats queued or offered, not yet accepted."""
        return int(self.lib.sq_kp_pending())

    def accepted(self) -> int:
        """Beats accepted by the DUT since the last clear."""
        return int(self.lib.sq_kp_accepted())

    async def drained(self) -> None:
        """Return once every queued beat has been accepted by the DUT."""
        while self.lib.sq_kp_pending():
            # src_empty rises on the edge after the last beat is taken.
            await RisingEdge(self.dut.src_empty)


class FastEthSink:
    """Ethernet sink (REQ-TX-9): whole frames, in order, with seeded backpressure."""

    def __init__(self, dut: Any) -> None:
        self.dut = dut
        self.lib = lib()
        self._buf = ctypes.create_string_buffer(_MAX_FRAME)

    def set_stall(self, percent: int, seed: int) -> None:
        """tready low with probability ``percent``/100 per cycle, pattern from ``seed``."""
        self.lib.sq_eth_set_stall(max(0, min(100, int(percent))), int(seed) & 0xFFFFFFFF)

    def pending(self) -> int:
        """Complete frames waiting to be taken by :meth:`frame`."""
        return int(self.lib.sq_eth_pending())

    def _pop(self) -> bytes:
        n = self.lib.sq_eth_pop(self._buf, _MAX_FRAME)
        if n < 0:
            raise RuntimeError("no complete frame in the sink (or one over 4096 bytes)")
        return self._buf.raw[:n]

    def take_all(self) -> list[bytes]:
        """Every complete frame now waiting, in order, without waiting for more."""
        return [self._pop() for _ in range(self.pending())]

    async def frame(self) -> bytes:
        """The next complete Ethernet frame."""
        while not self.lib.sq_eth_pending():
            await ValueChange(self.dut.frames_done)
        return self._pop()


class FastRegPort:
    """Register port (REQ-REG-1): one queued operation per clock, in order."""

    def __init__(self, dut: Any) -> None:
        self.dut = dut
        self.lib = lib()

    def write(self, addr: int, value: int) -> None:
        """Queue a write; beats pushed afterwards wait until it is issued."""
        self.lib.sq_reg_push(1, addr & 0xFF, value & 0xFFFFFFFF)

    async def read(self, addr: int) -> int:
        """Queue a read behind the operations already queued; its value."""
        ticket = self.lib.sq_reg_push(0, addr & 0xFF, 0)
        while self.lib.sq_reg_results() <= ticket:
            await ValueChange(self.dut.reads_done)
        return int(self.lib.sq_reg_result_at(ticket))


async def start(dut: Any, ns: int = 40) -> None:
    """Empty queues and a reset pulse: call once before using the transactors.

    The clock runs inside match_tb_top, and its reset is held until this runs.
    """
    dut.rst_ni.value = 0
    await Timer(ns, unit="ns")
    lib().sq_clear()
    dut.rst_ni.value = 1
    await Timer(ns, unit="ns")


class FastPath:
    """The three transactors of one match_tb_top plus its reset and cycle counter."""

    def __init__(self, dut: Any) -> None:
        self.dut = dut
        self.lib = lib()
        self.lib.sq_clear()
        self.src = FastKpSource(dut)
        self.eth = FastEthSink(dut)
        self.reg = FastRegPort(dut)

    def cycles(self) -> int:
        """Rising clock edges since time 0 (the tb top's counter)."""
        return int(self.dut.cycles.value)

    async def reset(self, ns: int = 40) -> None:
        """Reset pulse (REQ-KPS-3); every queue emptied, no stall."""
        await start(self.dut, ns)
