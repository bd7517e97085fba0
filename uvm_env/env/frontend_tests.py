"""pyuvm tests of frontend_top (SPEC sections 2 and 3).  Each builds
:class:`~.frontend_env.FrontendEnv`, streams Ethernet frames through the eth
agent, waits until the receiver is idle and both stages have delivered what the
model delivers, takes the status snapshot, and leaves the verdict to the
scoreboard's check_phase: every frame of both stages (metadata, mosaic, RGB,
grey) and every REQ-RX counter bit-exact against the model.

The steps are :class:`~.dv_base_test.BlockTest`'s; the cocotb entry points
(frontend_cocotb_tests.py) run them.  Every test runs under the DV library's
simulated-time watchdog: each sequence states a bound from the model's run of
its operations (:meth:`FrontendBaseTest.send`), and the drain to idle a bound
of its own.
"""

from __future__ import annotations

from typing import Any, ClassVar

from siftqual.dut.dv import watchdog
from siftqual.model.config import PipelineConfig
from siftqual.uvm_env.agents.frontend_items import EthOp
from siftqual.uvm_env.agents.frontend_transport import open_frontend_transport

from .dv_base_test import BlockTest
from .frontend_env import FrontendEnv
from .frontend_errors import ERROR_CLASSES
from .frontend_sequences import (
    CleanCaptureSeq,
    EosSeq,
    ErrorClassSeq,
    EthOpsSeq,
    FuzzSeq,
    ResetMidPacketSeq,
)
from .frontend_stimulus import FrontendStimulus, cycles, frames, quiet_cycles


class FrontendBaseTest(BlockTest):
    """Stream, wait for idle, read the status; subclasses choose the stream.

    Context: the build's ``W`` and ``H`` (the RTL's defaults, 2048 x 1088, when
    not given); the ``signal`` transport only."""

    env_type = FrontendEnv
    #: Percent chance of an idle cycle before a frame (the source's seeded gap setting).
    gap_percent: ClassVar[int] = 0

    @classmethod
    async def prepare(cls, dut: Any, ctx: dict[str, Any]) -> None:
        params = ctx["params"]
        cfg = PipelineConfig(width=int(params.get("W", 2048)), height=int(params.get("H", 1088)))
        ctx["cfg"] = cfg
        ctx["transports"] = await open_frontend_transport(dut, cfg, ctx["transport"])

    def configure(self, ctx: dict[str, Any]) -> dict[str, object]:
        self.cfg: PipelineConfig = ctx["cfg"]
        self.stim = FrontendStimulus(self.cfg, self.seed)
        self.w, self.h = self.cfg.width, self.cfg.height
        return {"cfg": self.cfg}

    async def send(self, seq: EthOpsSeq) -> None:
        """Drive ``seq`` through the eth agent under a bound scaled to it, until drained."""
        ops = seq.ops()
        bound = watchdog.bound(cycles(self.cfg, ops, self.gap_percent))
        self.expect(bound, f"{seq.get_name()}: {len(ops)} operations")
        # The receiver can push back (s_tready_o): a stall ends in a window or two, not
        # at the deadline of a long stimulus.
        src = self.tp.eth_source
        watchdog.watch_progress(
            lambda: src.beats + src.resets,
            watchdog.bound(quiet_cycles(self.cfg, ops, self.gap_percent)),
            f"{type(self).__name__} {seq.get_name()} (bytes taken)",
            lambda: not src.is_drained(),
        )
        await seq.start(self.env.eth.seqr)
        await self.tp.eth_source.drained()

    async def wait_idle(self) -> None:
        """Until the receiver is idle and both stages delivered the model's frames, or
        nothing moved long enough that a missing frame never will (the scoreboard
        reports it)."""
        quiet = 8 * self.w + 256  # the demosaic's tail is a few rows
        frame = self.w * self.h + 8 * self.w
        self.expect_drain(watchdog.bound(3 * frame + quiet))
        await self.tp.wait_idle(lambda: self.env.predictor.expected, quiet)

    async def stream(self) -> None:
        """The stimulus part of run_phase."""
        await self.send(CleanCaptureSeq("clean", self.stim))

    async def start(self) -> None:
        if self.gap_percent:
            self.tp.eth_source.set_gap(self.gap_percent, self.seed + 1)

    async def finish(self) -> None:
        self.tp.status.request()
        await self.settle()  # the monitors publish what the last cycles delivered


class FrontendSmokeTest(FrontendBaseTest):
    """REQ-RX-9, REQ-RX-13, REQ-BAYER-1..5, REQ-GREY-1: five photographs in clean
    captures with payloads of 100, 1000, 1464, 4000 and 8192 bytes (a frame in many
    packets, the last short, and in one), then the end of stream; both stages and
    every counter equal to the model."""

    async def stream(self) -> None:
        await self.send(CleanCaptureSeq("clean", self.stim))
        await self.send(EthOpsSeq("eos", [EthOp.eos()]))


class FrontendErrorClassesTest(FrontendBaseTest):
    """REQ-RX-1..17: every error class of SPEC section 2 (every camera fault of
    REQ-CAM-4, the MAC's bad-frame flag, IPv4 options, VLAN/IPv6/ARP/GVCP traffic,
    runts, the REQ-RX-2 and REQ-RX-6 variants, duplicate leaders, a leader while a
    block is open, packet 1 lost, reordering, data beyond the slot and the frame, a
    zero UDP checksum, the end of stream with a block open), each followed by a clean
    block; every counter of REQ-RX-15/16 is hit at least once."""

    async def stream(self) -> None:
        for name in ERROR_CLASSES:
            await self.send(ErrorClassSeq(name, self.stim, name))
        await self.send(EthOpsSeq("eos", [EthOp.eos()]))

    def check_phase(self) -> None:
        zero = [k for k, v in self.env.predictor.current().counters.items() if not v]
        assert not zero, f"the error classes never hit the counters {zero}"


class FrontendFuzzTest(FrontendBaseTest):
    """REQ-RX-1..17, REQ-BAYER, REQ-GREY: :attr:`PACKETS` seeded fuzzed frames (every
    error class mixed with random byte corruption, truncation, reordering, foreign
    traffic, MAC errors and end-of-stream strobes), bit-exact against the model."""

    PACKETS: ClassVar[int] = 300

    async def stream(self) -> None:
        await self.send(FuzzSeq("fuzz", self.stim, self.PACKETS))


class FrontendFuzzLongTest(FrontendFuzzTest):
    """The fuzz at 3000 frames with 20 % idle gaps before frames (nightly)."""

    PACKETS = 3000
    gap_percent = 20

    def check_phase(self) -> None:
        gaps = self.tp.eth_source.gap_cycles
        assert gaps > 0, f"{self.gap_percent} % gaps set, none made"


class FrontendLineRateTest(FrontendBaseTest):
    """REQ-RX-18: clean captures back to back at one byte per clock (no gap), two
    photographs at each payload size, the sizes growing: the source never waits for
    s_tready_o, and a frame's first to last pixel takes no longer than its block's
    bytes take to arrive."""

    PAYLOADS: ClassVar[tuple[int, ...]] = (100, 700, 1464, 4000, 8192)

    async def stream(self) -> None:
        blocks = [self.stim.block(p) for p in self.PAYLOADS for _ in range(2)]
        self.block_bytes = [sum(len(f) + 1 for f in b) for b in blocks]
        await self.send(EthOpsSeq("line_rate", [op for b in blocks for op in frames(b)]))

    def check_phase(self) -> None:
        src = self.tp.eth_source
        assert src.tready_low_cycles == 0, (
            f"s_tready_o low for {src.tready_low_cycles} cycles on a clean stream at line "
            f"rate (REQ-RX-18); first waits at cycles {src.stalls}"
        )
        spans = zip(self.tp.bayer.spans, self.block_bytes, strict=False)
        slow = [(k, s, b) for k, (s, b) in enumerate(spans) if s > b]
        assert not slow, f"(frame, cycles, block bytes) slower than the wire: {slow}"


class FrontendPayloadDropTest(FrontendLineRateTest):
    """REQ-RX-18: the same at line rate with the camera's packet size shrinking between
    blocks (one 8192-byte packet per frame, then 700-byte packets; 1464, then 100): a
    clean stream, so s_tready_o must never be low.  Store and forward delays the big
    packet's pixels by its length, and the small packets arriving meanwhile must all
    be queued."""

    PAYLOADS = (8192, 700, 1464, 100)


class FrontendEosTest(FrontendBaseTest):
    """REQ-RX-12, REQ-RX-17: the end-of-stream strobe in every position
    (:class:`EosSeq`): it closes the open block exactly as the model's finish(), in
    order behind every frame already received, and does nothing with none open."""

    async def stream(self) -> None:
        await self.send(EosSeq("eos", self.stim))


class FrontendResetTest(FrontendBaseTest):
    """REQ-KPS-3, REQ-RX-13, REQ-RX-15, REQ-RX-19: a clean block, then a reset in the
    middle of a payload packet with a block open and its frame in delivery (dropped at
    both stages), and a reset in the middle of a leader; after each the counters
    restart from 0, frame_count from 0, and the next block is received clean."""

    async def stream(self) -> None:
        await self.send(CleanCaptureSeq("before", self.stim, (1000,)))
        await self.wait_idle()
        await self.send(ResetMidPacketSeq("mid_payload", self.stim, 3, 300))
        await self.wait_idle()
        await self.send(ResetMidPacketSeq("mid_leader", self.stim, 0, 20))

    def check_phase(self) -> None:
        resets = self.tp.eth_source.resets
        cut = self.tp.bayer.cut_frames
        assert resets == 2, f"{resets} resets performed"
        assert cut == 1, f"{cut} receiver frames cut by the resets (expected the open block's)"


#: The front end's pyuvm tests, in the order they run (frontend_cocotb_tests.py).
TESTS = [
    FrontendSmokeTest,
    FrontendErrorClassesTest,
    FrontendFuzzTest,
    FrontendFuzzLongTest,
    FrontendLineRateTest,
    FrontendPayloadDropTest,
    FrontendEosTest,
    FrontendResetTest,
]
