"""Sequences of the front end: Ethernet source operations through the eth agent.

Every sequence is a list of :class:`~siftqual.uvm_env.agents.frontend_items.EthOp`
built from a :class:`~.frontend_stimulus.FrontendStimulus` (the test's sensor,
seeded generator and camera state) and sent item by item; the driver queues each
on the Ethernet source without waiting, so the frames leave back to back.

* :class:`CleanCaptureSeq`: photographs at payload sizes 100..8192 (a frame in
  many packets and in one, the last packet short).
* :class:`ErrorClassSeq`: one error class of SPEC section 2 (``frontend_errors``:
  every camera fault and every further case), then a clean block.
* :class:`FuzzSeq`: seeded fuzz of every class with random damage (``frontend_fuzz``).
* :class:`EosSeq`: end-of-stream strobes in every position (REQ-RX-17).
* :class:`ResetMidPacketSeq`: a reset in the middle of a payload packet with a
  block open and its frame in delivery (REQ-KPS-3), then a block received clean.
"""

from __future__ import annotations

from collections.abc import Sequence

from siftqual.uvm_env.agents.frontend_items import EthOp, EthOpItem, Ops

from .dv_base_seq import OpsSeq
from .frontend_errors import ERROR_CLASSES, error_class_ops
from .frontend_fuzz import fuzz_ops
from .frontend_stimulus import CLEAN_PAYLOADS, FrontendStimulus, frames


class EthOpsSeq(OpsSeq):
    """Sends prepared Ethernet operations; subclasses build them in :meth:`build`."""

    item_type = EthOpItem
    item_name = "eth_op"

    def __init__(self, name: str = "eth_ops", ops: Ops | None = None) -> None:
        super().__init__(name, ops)


class CleanCaptureSeq(EthOpsSeq):
    """REQ-RX-9, REQ-RX-13: clean blocks of photographs at each payload size."""

    def __init__(
        self,
        name: str,
        stim: FrontendStimulus,
        payloads: Sequence[int] = CLEAN_PAYLOADS,
        per_payload: int = 1,
    ) -> None:
        super().__init__(name)
        self.stim, self.payloads, self.per_payload = stim, payloads, per_payload

    def build(self) -> Ops:
        return self.stim.clean(self.payloads, self.per_payload)


class ErrorClassSeq(EthOpsSeq):
    """One error class of SPEC section 2 (a key of ``ERROR_CLASSES``), then a clean block."""

    def __init__(self, name: str, stim: FrontendStimulus, error_class: str) -> None:
        super().__init__(name)
        if error_class not in ERROR_CLASSES:
            raise ValueError(f"unknown error class {error_class!r}")
        self.stim, self.error_class = stim, error_class

    def build(self) -> Ops:
        return error_class_ops(self.error_class, self.stim)


class FuzzSeq(EthOpsSeq):
    """REQ-RX-1..17: at least ``packets`` fuzzed frames, then an end of stream."""

    def __init__(self, name: str, stim: FrontendStimulus, packets: int) -> None:
        super().__init__(name)
        self.stim, self.packets = stim, packets

    def build(self) -> Ops:
        return fuzz_ops(self.stim, self.packets)


class EosSeq(EthOpsSeq):
    """REQ-RX-12, REQ-RX-17: the end-of-stream strobe with nothing open (twice), with a
    block open in the tlast cycle of its last frame, again at once, after a trailer, a
    cycle after the last frame of a block without trailer, during the next block's
    frames (it lands among their beats), behind packets queued in the receiver (a
    truncated block's fill still leaving), and a leader right after it."""

    def __init__(self, name: str, stim: FrontendStimulus) -> None:
        super().__init__(name)
        self.stim = stim

    def build(self) -> Ops:
        st = self.stim
        b = [st.block(1464) for _ in range(6)]
        return [
            EthOp.eos(),
            EthOp.eos(3),
            *frames(b[0][:4]),
            EthOp.eos(0),
            EthOp.eos(1),
            EthOp.eos(5),
            *frames(b[1]),
            EthOp.eos(0),
            *frames(b[2][:-1]),
            EthOp.eos(1),
            *frames(b[3][:3]),
            EthOp.eos(20, overlap=True),
            *frames(b[3][3:]),
            *frames([b[4][0], b[4][1], b[4][-1]]),
            *frames(b[5][:3]),
            EthOp.eos(0),
            EthOp.eos(2),
            *frames(b[5][:2]),
            EthOp.eos(0),
            *frames(st.block(1464)),
            EthOp.eos(0),
        ]


class ResetMidPacketSeq(EthOpsSeq):
    """REQ-KPS-3 (every state to its reset value, a frame cut by reset yields nothing):
    packets 0..``cut_packet``-1 of a block, a reset ``cut_at`` bytes into packet
    ``cut_packet`` (a payload packet: the block is open and its frame in delivery at
    the reset; 0: in the leader, nothing open), the rest of that Ethernet frame as a
    frame of its own (dropped by its checks), then a clean block and an end of stream,
    received as by a receiver fresh from reset."""

    def __init__(
        self, name: str, stim: FrontendStimulus, cut_packet: int = 3, cut_at: int = 300
    ) -> None:
        super().__init__(name)
        self.stim, self.cut_packet, self.cut_at = stim, cut_packet, cut_at

    def build(self) -> Ops:
        st = self.stim
        blk = st.block(1464)
        cut = blk[self.cut_packet]
        return [
            *frames(blk[: self.cut_packet]),
            EthOp.reset(25, cut, self.cut_at),
            EthOp.frame(cut[self.cut_at + 7 :]),
            *frames(st.block(1464)),
            EthOp.eos(),
        ]
