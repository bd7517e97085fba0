"""pyuvm tests of dog_pyramid (SPEC section 4).  Each builds :class:`~.dog_env.DogEnv`,
streams grey frames through the grey agent, waits until every layer stream has
delivered what the model delivers and the outputs have gone quiet, closes the
open stream frames, and leaves the verdict to the scoreboard's check_phase:
every layer of every complete frame bit-exact against ``build_pyramid``, in
order, no value off its raster position, nothing missing, cut or extra, one
``err_sof_o`` pulse per frame abandoned by an early ``s_sof_i``.

The steps are :class:`~.dv_base_test.BlockTest`'s; the cocotb entry points
(dog_cocotb_tests.py) run them.  Every test runs under the DV library's
simulated-time watchdog: each sequence states a bound from its operations
(:meth:`DogBaseTest.send`), and the drain to idle a bound of its own.
"""

from __future__ import annotations

import itertools
from typing import Any, ClassVar

from siftqual.dut.dv import watchdog
from siftqual.uvm_env.agents.dog_transport import open_dog_transport

from .dog_env import DogEnv
from .dog_sequences import (
    EarlySofSeq,
    GreyOpsSeq,
    LongGapSeq,
    MixSeq,
    PatternSeq,
    PhotoSeq,
    RandomIdleSeq,
    ResetMidFrameSeq,
)
from .dog_stimulus import DogStimulus, cycles, tail_cycles
from .dv_base_test import BlockTest

#: Quiet output cycles after the last expected frame: an extra frame would have begun.
SETTLE = 256


class DogBaseTest(BlockTest):
    """Stream, wait for the layers; subclasses choose the stream.

    Context: the build's ``W`` and ``H`` (the RTL's defaults, 2048 x 1088, when
    not given); the ``signal`` transport only."""

    env_type = DogEnv

    @classmethod
    async def prepare(cls, dut: Any, ctx: dict[str, Any]) -> None:
        w, h = int(ctx["params"].get("W", 2048)), int(ctx["params"].get("H", 1088))
        ctx["transports"] = await open_dog_transport(dut, w, h, ctx["seed"], ctx["transport"])

    def configure(self, ctx: dict[str, Any]) -> dict[str, object]:
        self.w, self.h = self.tp.width, self.tp.height
        self.stim = DogStimulus(self.w, self.h, self.seed)
        return {"width": self.w, "height": self.h}

    async def send(self, seq: GreyOpsSeq) -> None:
        """Drive ``seq`` through the grey agent under a bound scaled to it, until drained."""
        ops = seq.ops()
        self.expect(watchdog.bound(cycles(ops, self.w)), f"{seq.get_name()}: {len(ops)} operations")
        await seq.start(self.env.grey.seqr)
        await self.tp.source.drained()

    async def wait_idle(self) -> None:
        """Until every stream delivered the model's frames and the outputs are quiet, or
        nothing moved for longer than the deepest latency (the scoreboard then names
        what is missing)."""
        tail = tail_cycles(self.w)
        self.expect_drain(watchdog.bound(tail + SETTLE))
        await self.tp.wait_idle(lambda: self.env.predictor.expected, SETTLE, tail)

    async def stream(self) -> None:
        """The stimulus part of run_phase."""
        await self.send(PhotoSeq("photos", self.stim))

    async def finish(self) -> None:
        self.tp.layers.flush()
        await self.settle()  # the monitors publish what the collector queued


class DogSmokeTest(DogBaseTest):
    """REQ-DOG-1..6, REQ-SYS-2: the five photographs, then flat 0 and 255, a
    checkerboard, impulses on every corner and border, and noise, back to back;
    all 24 layer streams of every frame bit-exact against build_pyramid."""

    async def stream(self) -> None:
        await self.send(PhotoSeq("photos", self.stim, 5))
        await self.send(PatternSeq("patterns", self.stim))


class DogBackToBackTest(DogBaseTest):
    """REQ-SYS-2, REQ-DOG-1..6: three photographs back to back at one pixel per clock:
    bit-exact, and every stream delivers its frames back to back, one frame every
    W*H cycles, none overlapping the next."""

    FRAMES: ClassVar[int] = 3

    async def stream(self) -> None:
        await self.send(PhotoSeq("back_to_back", self.stim, self.FRAMES))

    def check_phase(self) -> None:
        starts: dict[tuple[int, int], list[tuple[int, int]]] = {}
        for it in self.env.scoreboard.layers:
            starts.setdefault(it.stream, []).append((it.frame.first, it.frame.last))
        period = self.w * self.h
        bad = []
        for s, spans in sorted(starts.items()):
            for (f0, l0), (f1, _) in itertools.pairwise(spans):
                if f1 - f0 != period or f1 <= l0:
                    bad.append((s, f0, l0, f1))
        assert len(starts) == 24, f"{len(starts)} streams delivered frames"
        assert not bad, (
            f"(stream, first, last, next first) not one frame per {period} cycles: {bad[:6]}"
        )


class DogLongGapTest(DogBaseTest):
    """REQ-SYS-2, REQ-DOG-1..6: idle gaps of a frame and half a frame between frames
    and of a frame in the middle of one (its rest as pixels without s_sof_i), each
    longer than a frame's tail: every frame bit-exact."""

    async def stream(self) -> None:
        await self.send(LongGapSeq("long_gaps", self.stim))


class DogRandomIdleTest(DogBaseTest):
    """REQ-SYS-2, REQ-DOG-1..6: photographs with 10, 40 and 75 % seeded idle cycles
    between pixels: every frame bit-exact."""

    PERCENTS: ClassVar[tuple[int, ...]] = (10, 40, 75)

    async def stream(self) -> None:
        await self.send(RandomIdleSeq("random_idle", self.stim, self.PERCENTS))


class DogRandomIdleLongTest(DogRandomIdleTest):
    """The same at 1, 5, 25, 50, 90 and 95 % idle (nightly)."""

    PERCENTS = (1, 5, 25, 50, 90, 95)


class DogEarlySofTest(DogBaseTest):
    """REQ-DOG-1..6, REQ-SYS-2: frames abandoned by an early s_sof_i in every position
    (EarlySofSeq) give no complete layer frame, only a raster prefix at most;
    err_sof_o pulses once each, in the cycle after the abandoning s_sof_i; the
    complete frame before each (its tail in flight) and after each are bit-exact;
    pixels outside a frame are dropped."""

    async def stream(self) -> None:
        await self.send(EarlySofSeq("early_sof", self.stim))

    def check_phase(self) -> None:
        pred, src = self.env.predictor, self.tp.source
        sofs = [src.sof_cycles[j] for j in pred.abandoning]
        errs = [e.cycle for e in self.env.scoreboard.errs]
        assert len(sofs) == 7, f"{len(sofs)} frames abandoned (the sequence cuts 7)"
        # Driven at a falling edge, taken at the next rising edge, err_sof_o is seen at
        # the falling edge after it: one cycle later (dut/dog/README.md, "Errors").
        delays = {e - s for s, e in zip(sofs, errs, strict=True)}
        assert delays == {1}, (
            f"err_sof_o {sorted(delays)} cycles after the abandoning s_sof_i "
            f"(sof cycles {sofs}, err cycles {errs})"
        )
        assert pred.inputs.dropped_pixels == 3 * self.w, "the stray rows were not counted"


class DogResetTest(DogBaseTest):
    """REQ-KPS-3, REQ-DOG-1..6: resets in the middle of the first frame, two rows into
    a frame while the previous frame's tail is in flight (the reset waits for the
    outputs: the previous frame must be whole), at once three rows and a pixel and
    two rows into a frame, and with nothing open (ResetMidFrameSeq): the frame cut
    by reset gives no further output, pixels without s_sof_i after it are dropped,
    and the next frames are bit-exact."""

    async def stream(self) -> None:
        await self.send(ResetMidFrameSeq("reset_mid_frame", self.stim))

    def check_phase(self) -> None:
        resets = self.tp.source.resets
        assert resets == 5, f"{resets} resets performed"
        assert len(self.env.predictor.epochs) == 5


class DogMixTest(DogBaseTest):
    """REQ-DOG-1..6, REQ-SYS-2, REQ-KPS-3: a seeded mix of photographs and noise, whole
    and cut, with gaps, idle cycles, stray pixels and resets (nightly)."""

    OPS: ClassVar[int] = 24

    async def stream(self) -> None:
        await self.send(MixSeq("mix", self.stim, self.OPS))


#: The pyramid's pyuvm tests, in the order they run (dog_cocotb_tests.py).
TESTS = [
    DogSmokeTest,
    DogBackToBackTest,
    DogLongGapTest,
    DogRandomIdleTest,
    DogRandomIdleLongTest,
    DogEarlySofTest,
    DogResetTest,
    DogMixTest,
]
