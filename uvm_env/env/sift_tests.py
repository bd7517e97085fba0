"""pyuvm tests of the keypoint core (sift_core_tb: dog_pyramid into sift_core).  Each
builds :class:`~.sift_env.SiftEnv`, streams grey frames through the grey agent,
waits until the stream has given every EOF the model gives and has been quiet,
and leaves the verdict to the scoreboard's check_phase: every beat of every
complete frame bit-exact against ``siftqual.model.keypoint_stream`` (SOF, each
record with its score in REQ-KP-6 order, EOF with the flags and KP_OVERFLOW), a
cut frame's beats the model's SOF and some of its records in order, nothing
else.

The steps are :class:`~.dv_base_test.BlockTest`'s; the cocotb entry points
(sift_cocotb_tests.py) run them.  Every test runs under the DV library's
simulated-time watchdog: each sequence states a bound from its operations
(:meth:`SiftBaseTest.send`), the drain a bound of its own, and a progress window
fails a stream that stops while work is pending.
"""

from __future__ import annotations

import os
from typing import Any

from siftqual.dut.dv import watchdog
from siftqual.ground.regmap import RESETS
from siftqual.model.constants import DEFAULT_ENGINES
from siftqual.uvm_env.agents.sift_items import EARLY, RESET
from siftqual.uvm_env.agents.sift_transport import open_sift_transport

from .dog_stimulus import DogStimulus, cycles
from .dv_base_test import BlockTest
from .sift_env import SiftEnv
from .sift_sequences import (
    RESET_SETTLE,
    EarlySofSeq,
    GreyOpsSeq,
    LongGapSeq,
    MarginSeq,
    PatternSeq,
    PhotoSeq,
    RandomIdleSeq,
    ResetSeq,
    core_tail,
)

#: Quiet stream cycles after the last EOF due: an extra beat would have come.
SETTLE = 512
#: REQ-RX-14 flags the testbench gives with each frame's last pixel (the EOF's).
FLAGS = 0x11
#: The environment's small build (the smoke entry's, the pytest's): at 128 columns 2
#: octave-0 engines' credit (REQ-KP-7: 4 x 224 cycles) holds no keypoint (1,215 at
#: least); at 256 it holds one per row and still drops some of a photograph's.  Keys
#: in sorted order: runner.run passes them to Verilator in the order given and
#: run_once sorted, and another order of one build's -G options rebuilds it.
SMALL = {"H": 128, "NE0": 2, "NE1": 1, "NE2": 1, "NE3": 1, "W": 256}


class SiftBaseTest(BlockTest):
    """Stream, wait for the EOFs; subclasses choose the stream and the output's stall.

    Context: the build's ``W``, ``H``, ``NE0``..``NE3`` (the RTL's defaults when not
    given); the ``signal`` transport only; ``SIFTQUAL_UVM_COVERAGE`` (a path,
    ``{test}`` the test's name): the coverage's plain hits as JSON."""

    env_type = SiftEnv
    #: kp_ready_i low this % of clocks (seeded).
    stall: int = 0

    @classmethod
    async def prepare(cls, dut: Any, ctx: dict[str, Any]) -> None:
        p = ctx["params"]
        w, h = int(p.get("W", 2048)), int(p.get("H", 1088))
        ctx["engines"] = tuple(int(p.get(f"NE{k}", n)) for k, n in enumerate(DEFAULT_ENGINES))
        ctx["contrast"] = RESETS["contrast_threshold"]
        tp = await open_sift_transport(
            dut, w, h, ctx["seed"], FLAGS, ctx["contrast"], ctx["transport"]
        )
        ctx["transports"] = tp
        cov = os.environ.get("SIFTQUAL_UVM_COVERAGE")
        ctx["coverage_json"] = cov.replace("{test}", cls.__name__) if cov else None

    def configure(self, ctx: dict[str, Any]) -> dict[str, object]:
        self.w, self.h = self.tp.width, self.tp.height
        self.stim = DogStimulus(self.w, self.h, self.seed)
        self.tail = core_tail(self.w)
        out: dict[str, object] = {
            "width": self.w,
            "height": self.h,
            "flags": self.tp.flags,
            "contrast": self.tp.contrast,
            "engines": ctx["engines"],
        }
        if ctx.get("coverage_json"):
            out["coverage_json"] = ctx["coverage_json"]
        return out

    async def start(self) -> None:
        pred, src, sink = self.env.predictor, self.tp.source, self.tp.sink
        self.tp.due = pred.due  # a settled reset waits for the EOFs the model gives
        sink.set_stall(self.stall, self.seed)
        # The input never waits (no s_ready): progress is pixels driven and beats taken,
        # pending while the source has work; a reset's settle waits at most a tail.
        watchdog.watch_progress(
            lambda: src.pixels + sink.beats, 4 * self.tail, "pixels and beats",
            lambda: not src.is_drained(),
        )  # fmt: skip

    def _stretch(self, n: int) -> int:
        """``n`` output cycles at the stall: a beat waits 100 / (100 - stall) clocks."""
        return n * 100 // (100 - self.stall)

    async def send(self, seq: GreyOpsSeq) -> None:
        """Drive ``seq`` through the grey agent under a bound scaled to it, until drained."""
        ops = seq.ops()
        resets = sum(op.kind == "reset" for op in ops)
        n = cycles(ops, self.w) + self._stretch((resets + 1) * (self.tail + RESET_SETTLE))
        self.expect(watchdog.bound(n), f"{seq.get_name()}: {len(ops)} operations")
        await seq.start(self.env.grey.seqr)
        await self.tp.source.drained()

    async def wait_idle(self) -> None:
        """Until the stream gave the model's EOFs of this epoch and has been quiet, or
        quiet for longer than the core's tail (the scoreboard then names what is
        missing)."""
        limit = self._stretch(self.tail)
        self.expect_drain(watchdog.bound(limit + SETTLE))
        await self.tp.wait_idle(lambda: self.env.predictor.expected, SETTLE, limit)

    async def stream(self) -> None:
        """The stimulus part of run_phase."""
        await self.send(PhotoSeq("photos", self.stim, 2))


class SiftQuickTest(SiftBaseTest):
    """REQ-KP-1..7, REQ-DESC-1..4, REQ-KPS-1: two photographs back to back (the
    environment's own bug-catching runs)."""


class SiftMainSequencesTest(SiftBaseTest):
    """The main sequences, one frame or two each: photographs back to back; then, with
    the output ready 40 % of clocks from here on, one photograph, one at 30 % idle
    input, a frame cut by an early start and one cut by a reset, each followed by a
    complete frame: bit-exact, the cut frames the model's SOF and records in order
    (REQ-KPS-1/3, REQ-KP-7, REQ-SYS-2)."""

    async def stream(self) -> None:
        await self.send(PhotoSeq("photos", self.stim, 2))
        self.stall = 60
        self.tp.sink.set_stall(self.stall, self.seed)
        await self.send(PhotoSeq("back_pressure", self.stim, 1))
        await self.send(PhotoSeq("idle_input", self.stim, 1, idle_percent=30))
        await self.send(EarlySofSeq("early_sof", self.stim, cuts=(0.75,)))
        await self.send(ResetSeq("reset_mid_frame", self.stim, short=True))

    def check_phase(self) -> None:
        fates = {c.fate for c in self.env.scoreboard.checked}
        assert {EARLY, RESET} <= fates, f"cut frames checked: {fates}"
        assert self.tp.sink.stall_cycles, "no beat ever waited for kp_ready_i"


class SiftSmokeTest(SiftBaseTest):
    """REQ-KP-1..7, REQ-ORI-1..5, REQ-DESC-1..4, REQ-REC-1, REQ-KPS-1/4: three
    photographs back to back, then the margin frame between two more: every beat
    bit-exact."""

    async def stream(self) -> None:
        await self.send(PhotoSeq("photos", self.stim, 3))
        await self.send(MarginSeq("margins", self.stim))


class SiftPatternTest(SiftBaseTest):
    """REQ-KPS-1, REQ-KP-7: flat 0 and 255 (no keypoint: SOF and EOF only), a
    checkerboard, impulses and noise (a burst beyond the credit: keypoints dropped,
    the EOF flagged KP_OVERFLOW) back to back: bit-exact."""

    async def stream(self) -> None:
        await self.send(PatternSeq("patterns", self.stim))


class SiftBackPressureTest(SiftBaseTest):
    """REQ-KPS-1, REQ-KP-7: the output ready 40 % of clocks: the same beats (what the
    credit rule drops never depends on timing)."""

    stall = 60

    async def stream(self) -> None:
        await self.send(PhotoSeq("photos", self.stim, 3))

    def check_phase(self) -> None:
        assert self.tp.sink.stall_cycles, "no beat ever waited for kp_ready_i"


class SiftIdleTest(SiftBaseTest):
    """REQ-SYS-2, REQ-KP-6: photographs with 10 and 40 % idle input cycles, idle gaps of a
    frame between frames and in the middle of one: the same beats."""

    async def stream(self) -> None:
        await self.send(RandomIdleSeq("random_idle", self.stim, (10, 40)))
        await self.send(LongGapSeq("long_gaps", self.stim))


class SiftResetTest(SiftBaseTest):
    """REQ-KPS-3: resets in the middle of frames and with nothing open: a frame cut by
    reset gives the model's SOF and some of its records, no EOF; frames count from 0
    again; the next frames are bit-exact."""

    async def stream(self) -> None:
        await self.send(ResetSeq("reset_mid_frame", self.stim))

    def check_phase(self) -> None:
        assert self.tp.source.resets == 4, f"{self.tp.source.resets} resets performed"
        cut = [f for fates in self.env.predictor.fates for f in fates if f == RESET]
        assert len(cut) == 3, f"{len(cut)} frames cut by reset"


class SiftEarlySofTest(SiftBaseTest):
    """REQ-DOG-6, REQ-KP-7: frames cut by the next frame's start end with the model's
    SOF, some of its records in order and an EOF flagged KP_OVERFLOW; the frames
    after them are bit-exact."""

    async def stream(self) -> None:
        await self.send(EarlySofSeq("early_sof", self.stim))

    def check_phase(self) -> None:
        early = [c for c in self.env.scoreboard.checked if c.fate == EARLY]
        assert len(early) == 2, f"{len(early)} frames cut by an early start were checked"


class SiftLongStreamTest(SiftBaseTest):
    """(nightly) Eight photographs, the patterns and the margin frame back to back,
    then photographs at 25 % idle input with the output ready half the time."""

    stall = 50

    async def stream(self) -> None:
        await self.send(PhotoSeq("photos", self.stim, 8))
        await self.send(PatternSeq("patterns", self.stim))
        await self.send(MarginSeq("margins", self.stim))
        await self.send(PhotoSeq("idle_photos", self.stim, 3, idle_percent=25))


#: The keypoint core's pyuvm tests, in the order they run (sift_cocotb_tests.py).
TESTS = [
    SiftQuickTest,
    SiftMainSequencesTest,
    SiftSmokeTest,
    SiftPatternTest,
    SiftBackPressureTest,
    SiftIdleTest,
    SiftResetTest,
    SiftEarlySofTest,
    SiftLongStreamTest,
]
