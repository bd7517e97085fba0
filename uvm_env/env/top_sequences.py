"""Sequences of the pipeline top: register configuration and camera streams, and the
virtual sequence that runs them on the env's two sequencers.

The stimulus is the front end's (:class:`~.frontend_stimulus.FrontendStimulus`:
real photographs through the camera simulator, ``siftqual.camera``, with its
GVSP faults, REQ-CAM-4) sent as Ethernet source operations
(:class:`~.frontend_sequences.EthOpsSeq`), and the register sequences are
match_top's (:class:`~.match_sequences.RegWriteSeq`, :class:`~.match_sequences.RegReadSeq`)
on the top's byte addresses:

* :class:`ConfigSeq`: every configuration register of the top's windows
  (``regmap.pipeline_config_writes``), before a stream (REQ-TOP-3);
* :class:`CameraStreamSeq`: photographs, one block each, then the end-of-stream
  strobe (the end of a capture, REQ-RX-17);
* :class:`FaultStreamSeq`: blocks that carry every GVSP fault class of
  ``siftqual.camera.faults.FAULTS`` between them (three frames and three
  blocks that leave none), then the strobe;
* :class:`ResetMidFrameSeq`: photographs, then part of the next block and a reset
  in the middle of one of its packets (REQ-KPS-3), the pipeline holding frames
  in every stage;
* :class:`ReadRegistersSeq`: every status register the model predicts and every
  configuration register, at the end;
* :class:`TopVirtualSeq`: steps of either kind in order, each stream drained
  before the next step (so that a register write after a reset reaches the
  pipeline fresh from it, before the stream that follows).
"""

from __future__ import annotations

from collections.abc import Awaitable, Callable, Sequence

from pyuvm import uvm_sequence, uvm_sequencer

from siftqual.camera.faults import FAULTS
from siftqual.dut.top.dv import top_compare as compare
from siftqual.ground import regmap
from siftqual.model.config import PipelineConfig
from siftqual.model.gvsp_rx import GvspReceiver, counters_dict
from siftqual.uvm_env.agents.frontend_items import EthOp, Ops

from .frontend_sequences import EthOpsSeq
from .frontend_stimulus import FrontendStimulus, frames
from .match_sequences import RegReadSeq, RegWriteSeq

#: The camera's payload size (GigE Vision's usual 1500-byte MTU).
PAYLOAD = 1464
#: Payload size of the fault blocks: more packets a frame for the faults to pick from.
FAULT_PAYLOAD = 900
#: Status registers the model predicts (top_compare.STATUS_REGS), by address.
STATUS_ADDRS = tuple(sorted({regmap.REGISTERS[r].addr for r in compare.STATUS_REGS.values()}))
#: Every configuration register of the top's windows, by address.
CONFIG_ADDRS = tuple(regmap.REGISTERS[n].addr for n in regmap.PIPELINE_CONFIG_REGS)


#: The fault classes that leave their block a frame, three blocks of them.  A class
#: must not share a block with one that hides it: ``truncated`` is seen at the
#: trailer that ``missing_trailer`` takes away.
FRAME_FAULTS = (
    ("arp", "bad_udp_checksum", "not_udp_ipv4", "packet_id_gap", "truncated"),
    ("bad_ip_checksum", "missing_trailer", "oversize"),
    ("bad_length", "not_gvsp", "packet_id_dup", "wrong_port"),
)
#: Packets kept of a block whose leader a fault takes away (leader, some payload,
#: trailer): it yields no frame, so the rest would only cost cycles.
SHORT_BLOCK = 4
#: Draws of a fault block before giving up on one that shows every class it carries.
FAULT_DRAWS = 20


def fault_blocks() -> list[tuple[tuple[str, ...], bool]]:
    """(faults, short) per block: every class of FAULTS once, the :data:`FRAME_FAULTS`
    blocks each followed by a short block of one class that leaves no frame (a lost
    or bad leader: one leader a block, so one such class a block)."""
    killers = sorted(n for n, f in FAULTS.items() if f.flags is None)
    named = {n for g in FRAME_FAULTS for n in g} | set(killers)
    if named != set(FAULTS) or len(killers) != len(FRAME_FAULTS):
        raise ValueError(f"FRAME_FAULTS and FAULTS differ: {sorted(named ^ set(FAULTS))}")
    out: list[tuple[tuple[str, ...], bool]] = []
    for group, killer in zip(FRAME_FAULTS, killers, strict=True):
        out += [(group, False), ((killer,), True)]
    return out


class ConfigSeq(RegWriteSeq):
    """REQ-TOP-3, REQ-SYS-3: ``cfg`` written to every configuration register of the
    top's windows (unclamped: the top saturates)."""

    def __init__(self, name: str, cfg: PipelineConfig) -> None:
        super().__init__(name, regmap.pipeline_config_writes(cfg))


class ReadRegistersSeq(RegReadSeq):
    """The status registers (REQ-STAT-1, REQ-RX-15, REQ-TOP-3/4) and the configuration
    registers; the registers scoreboard sees the values through the monitor."""

    def __init__(self, name: str = "read_registers") -> None:
        super().__init__(name, [*STATUS_ADDRS, *CONFIG_ADDRS])


class CameraStreamSeq(EthOpsSeq):
    """REQ-TOP-2: ``photos`` photographs (the front end's, in turn), one block each at
    ``payload`` bytes a packet, back to back at line rate, then the end of stream."""

    def __init__(
        self, name: str, stim: FrontendStimulus, photos: int, payload: int = PAYLOAD
    ) -> None:
        super().__init__(name)
        self.stim, self.photos, self.payload = stim, photos, payload

    def build(self) -> Ops:
        return [*self.stim.clean((self.payload,), self.photos), EthOp.eos()]


class FaultStreamSeq(EthOpsSeq):
    """REQ-RX-1..15, REQ-TOP-4: the blocks of :func:`fault_blocks`, each a photograph
    with its faults applied by the camera's injectors, then the end of stream (a
    block whose trailer is missing is closed by the next leader or by it)."""

    def __init__(self, name: str, stim: FrontendStimulus) -> None:
        super().__init__(name)
        self.stim = stim

    def build(self) -> Ops:
        ops: Ops = []
        for faults, short in fault_blocks():
            ops += frames(self.block(faults, short))
        return [*ops, EthOp.eos()]

    def block(self, faults: Sequence[str], short: bool) -> list[bytes]:
        """A block with ``faults`` in which each shows in its counter.  The injectors
        pick their packets at random, and two on one packet hide one (a checksum not
        checked on a packet that is not UDP), so a block is drawn again until the
        model's receiver counts every class (seeded: the same blocks every run)."""
        for _ in range(FAULT_DRAWS):
            blk = self.stim.block(FAULT_PAYLOAD, faults=list(faults))
            blk = [*blk[:SHORT_BLOCK], blk[-1]] if short else blk
            rx = GvspReceiver(self.stim.cfg)
            for p in blk:
                rx.feed(p)
            rx.finish()
            counts = counters_dict(rx.counters)
            if all(counts[FAULTS[n].counter] for n in faults):
                return blk
        raise RuntimeError(f"no block in {FAULT_DRAWS} draws shows every fault of {faults}")


class ResetMidFrameSeq(EthOpsSeq):
    """REQ-KPS-3: ``photos`` photographs, then ``fraction`` of the next block's packets
    and ``cut_at`` bytes of the packet after them, and a reset of ``cycles`` clocks:
    the earlier frames are in the keypoint core, the matching core or the output
    when it comes, the cut one in the receiver and the demosaic."""

    def __init__(
        self,
        name: str,
        stim: FrontendStimulus,
        photos: int = 1,
        fraction: float = 0.4,
        cut_at: int = 300,
        cycles: int = 8,
    ) -> None:
        super().__init__(name)
        self.stim, self.photos, self.fraction = stim, photos, fraction
        self.cut_at, self.cycles = cut_at, cycles

    def build(self) -> Ops:
        ops = self.stim.clean((PAYLOAD,), self.photos)
        blk = self.stim.block(PAYLOAD)
        k = min(len(blk) - 2, max(1, int(len(blk) * self.fraction)))  # a payload packet
        return [*ops, *frames(blk[:k]), EthOp.reset(self.cycles, blk[k], self.cut_at)]


class TopVirtualSeq(uvm_sequence):
    """``steps`` in order: a register sequence on ``reg_seqr``, a stream on ``eth_seqr``
    followed by ``drained()`` (its last operation performed at the pins)."""

    def __init__(
        self,
        name: str,
        steps: Sequence[uvm_sequence],
        reg_seqr: uvm_sequencer,
        eth_seqr: uvm_sequencer,
        drained: Callable[[], Awaitable[None]],
    ) -> None:
        super().__init__(name)
        self.steps = list(steps)
        self.reg_seqr, self.eth_seqr, self.drained = reg_seqr, eth_seqr, drained

    def ops(self) -> Ops:
        """Every Ethernet operation of the steps (the watchdog's estimate)."""
        return [op for s in self.steps if isinstance(s, EthOpsSeq) for op in s.ops()]

    async def body(self) -> None:
        for step in self.steps:
            if isinstance(step, EthOpsSeq):
                await step.start(self.eth_seqr)
                await self.drained()
            else:
                await step.start(self.reg_seqr)
