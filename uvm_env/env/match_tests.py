"""pyuvm tests of match_top: the base test and the stream tests.

Each builds :class:`~.match_env.MatchEnv`, programs the registers from a
PipelineConfig (REQ-REG-1), drives a keypoint stream, waits until the core is
idle, reads the status registers, and leaves the verdict to the scoreboards'
check_phase (:class:`~.dv_base_test.BlockTest`'s steps; the register tests are
in :mod:`.match_register_tests`).

Every test runs under the DV library's simulated-time watchdog (the entry
points are ``watchdog.test``): each stream the test sends states a bound
from the model's run of that stimulus (:meth:`MatchBaseTest.send`), and the
drain to idle gets that bound again plus the idle wait's own reads."""

from __future__ import annotations

import os
from typing import Any, ClassVar

import numpy as np

from siftqual.dut.dv import watchdog
from siftqual.dut.match.dv.match_dv import stream_timing
from siftqual.model.config import PipelineConfig
from siftqual.model.constants import DESC_LEN
from siftqual.uvm_env.agents.transport import open_transports

from .dv_base_test import BlockTest
from .match_env import MatchEnv
from .match_sequences import (
    ID_ADDR,
    STATUS_ADDR,
    EofFlagsSeq,
    KpFramesSeq,
    ReadStatusSeq,
    RegProgramSeq,
    RegReadSeq,
    SofEofFlagsSeq,
)
from .match_stimulus import (
    MALFORMED_ERRORS,
    SMALL,
    SOF_EOF_FLAG_ERRORS,
    Frames,
    corner_frames,
    frame_beats,
    malformed_frames,
    random_frames,
    real_image_frames,
    records,
)

#: Cycles :meth:`MatchBaseTest.wait_idle` may spend after the output is complete: its
#: 2000 idle STATUS reads, a few cycles each.
IDLE_WAIT_CYCLES = 2000 * 4


class MatchBaseTest(BlockTest):
    """Program, stream, wait for idle, read status; subclasses choose cfg and frames.

    Context (the entry point's, :meth:`prepare`): the build's LimitMax and P, its
    HW_VARIANT, ``SIFTQUAL_UVM_STALL`` (percent, overrides the test's) and
    ``SIFTQUAL_UVM_COVERAGE`` (the coverage JSON path, ``{test}`` the test's name);
    the ``fast`` transport besides ``signal``."""

    env_type = MatchEnv
    stall_percent: ClassVar[int] = 0
    #: Input idle cycles, where the transport supports them (signal).
    gap_percent: ClassVar[int] = 0

    @classmethod
    async def prepare(cls, dut: Any, ctx: dict[str, Any]) -> None:
        params, env = ctx["params"], os.environ.get
        ctx["transports"] = await open_transports(dut, ctx["transport"])
        ctx["limit_max"] = int(params.get("LimitMax", 4096))
        ctx["ways"] = int(params.get("P", 1))
        ctx["hw_variant"] = int(bool(params.get("Tmr", 0))) | int(bool(params.get("Ecc", 0))) << 1
        ctx["stall"] = int(env("SIFTQUAL_UVM_STALL")) if env("SIFTQUAL_UVM_STALL") else None
        cov = env("SIFTQUAL_UVM_COVERAGE")
        ctx["coverage_json"] = cov.replace("{test}", cls.__name__) if cov else None

    def config(self) -> PipelineConfig:
        """The registers of this test."""
        return SMALL

    def frames(self, rng: np.random.Generator) -> Frames:
        """The stream of this test."""
        return random_frames(rng, [5, 7, 6])

    def configure(self, ctx: dict[str, Any]) -> dict[str, object]:
        self.limit_max = int(ctx.get("limit_max", 4096))
        self.ways = int(ctx.get("ways", 1))
        self.last_bound = 0
        self.prev_frames: Frames = []
        self.cfg = self.config()
        stall = ctx.get("stall")
        self.stall = int(stall) if stall is not None else self.stall_percent
        out: dict[str, object] = {
            "transport": self.tp.name,
            "cfg": self.cfg,
            "limit_max": self.limit_max,
            "stall_percent": self.stall,
            "hw_variant": int(ctx.get("hw_variant", 0)),
        }
        if ctx.get("coverage_json") is not None:
            out["coverage_json"] = ctx["coverage_json"]
        return out

    async def wait_idle(self, limit: int = 2_000_000) -> None:
        """Until STATUS shows no open frame and nothing transmitting (REQ-REG-1) and every
        predicted frame arrived, or idle for long enough that a missing one never will."""
        idle = 0
        for _ in range(limit):
            status = await self.tp.reg.read(STATUS_ADDR)
            idle = idle + 1 if status & 0x5 == 0 else 0
            got = self.env.eth.monitor.count + self.tp.eth.pending()
            if idle >= 4 and got >= self.env.predictor.expected:
                return
            if idle >= 2000:
                return  # the scoreboard reports what is missing
        raise AssertionError("match_top did not go idle")

    def expect_frames(self, frames: Frames, what: str, per_beat: int = 0) -> None:
        """State the watchdog's bound for ``frames``: the model's cycles at this test's
        stall and gap, ``per_beat`` more cycles a beat (a paced input).

        A test may reprogram the registers between its streams, so the model runs
        the worst configuration (every keypoint stored up to LimitMax, searched and
        matched, one record a packet), and on the previous stream too: its output
        may still be leaving (the input waits from EOF until FRAME_END has left).
        """
        worst = self.cfg.replace(
            feature_limit=self.limit_max,
            suppress_radius=0,
            match_threshold=(1 << 18) - 1,
            ratio_enable=False,
            tx_max_payload=241,
        )
        beats = [b for f in [*self.prev_frames, *frames] for b in f]
        self.prev_frames = list(frames)
        timing = stream_timing(
            beats, worst, self.limit_max, self.ways, 1 - self.stall / 100, self.gap_percent / 100
        )
        self.last_bound = watchdog.bound(timing.cycles + per_beat * len(beats))
        self.expect(self.last_bound, f"{what}: {len(beats)} beats")
        # A stall (a ready that never rises) ends in a window or two, not at the bound:
        # the longest stretch the model allows without a beat taken or a frame out, and
        # never shorter than wait_idle's quiet reads, which name a missing frame better.
        watchdog.watch_progress(
            self._progress,
            max(watchdog.bound(timing.quiet + per_beat), 2 * IDLE_WAIT_CYCLES),
            f"{type(self).__name__} {what} (beats taken, frames out)",
            self._work_pending,
        )

    def _frames_out(self) -> int:
        return self.env.eth.monitor.count + self.tp.eth.pending()

    def _progress(self) -> int:
        """Beats the DUT took plus Ethernet frames it delivered."""
        return self.tp.kp.accepted() + self._frames_out()

    def _work_pending(self) -> bool:
        """Beats still queued, or frames the model predicts that have not arrived."""
        return self.tp.kp.pending() > 0 or self._frames_out() < self.env.predictor.expected

    async def send(self, name: str, frames: Frames, per_beat: int = 0) -> None:
        """Drive ``frames`` through the keypoint agent under a bound scaled to them."""
        self.expect_frames(frames, name, per_beat)
        await KpFramesSeq(name, frames).start(self.env.kp.seqr)

    async def stream(self) -> None:
        """The stimulus part of run_phase (tests with several phases override it)."""
        rng = np.random.default_rng(self.seed)
        await self.send("kp", self.frames(rng))

    async def start(self) -> None:
        self.tp.eth.set_stall(self.stall, self.seed)
        set_gap = getattr(self.tp.kp, "set_gap", None)
        if set_gap is not None and self.gap_percent:
            set_gap(self.gap_percent, self.seed + 1)
        await RegReadSeq("id", [ID_ADDR]).start(self.env.reg.seqr)
        await RegProgramSeq("program", self.cfg).start(self.env.reg.seqr)

    async def drain(self) -> None:
        await self.tp.kp.drained()
        self.expect_drain(self.last_bound + IDLE_WAIT_CYCLES)
        await self.wait_idle()

    async def finish(self) -> None:
        await ReadStatusSeq().start(self.env.reg.seqr)
        # Let the monitors publish what the last cycles delivered.
        for _ in range(4):
            await self.tp.reg.read(STATUS_ADDR)


class SmokeRealImagesTest(MatchBaseTest):
    """REQ-MATCH-1..8, REQ-TX-1..9, REQ-STAT-1: every detection of the model pipeline on
    shifted RGGB mosaics of two photographs; the limit bites, suppression on, ratio test."""

    def config(self) -> PipelineConfig:
        return SMALL.replace(feature_limit=24, suppress_radius=6, ratio_enable=True)

    def frames(self, rng: np.random.Generator) -> Frames:
        return real_image_frames(self.cfg)


class RandomStreamTest(MatchBaseTest):
    """REQ-MATCH-1..8, REQ-TX-6: random related frames of random sizes around the limit,
    one keypoint per packet (tx_max_payload 241)."""

    def config(self) -> PipelineConfig:
        return SMALL.replace(feature_limit=12, suppress_radius=1, tx_max_payload=241)

    def frames(self, rng: np.random.Generator) -> Frames:
        return random_frames(rng, [int(c) for c in rng.integers(0, 16, 6)])


class CornerCasesTest(MatchBaseTest):
    """REQ-MATCH-2/3/5/6/7, REQ-TX-5: empty first frame, one keypoint, exactly the limit,
    beyond, limit-1, everything suppressed, ties, threshold-1/threshold/threshold+1, then
    more than 20 frames in a row (bank swaps, frame_count/block_id wrap, REQ-TX-9)."""

    def config(self) -> PipelineConfig:
        return SMALL.replace(feature_limit=20, suppress_radius=2, match_threshold=6000)

    def frames(self, rng: np.random.Generator) -> Frames:
        corners = corner_frames(rng, 20, 6000)
        counts = [int(c) for c in rng.integers(0, 6, 21)]
        return corners + random_frames(rng, counts, fc0=0xFFF0)


class BackpressureTest(RandomStreamTest):
    """REQ-TX-1, REQ-KPS-1: the same stream with 60 % tready stalls (AXI4-Stream hold rule
    checked) and, on the signal transport, 30 % idle cycles on the keypoint input."""

    stall_percent = 60
    gap_percent = 30

    def config(self) -> PipelineConfig:
        return SMALL.replace(feature_limit=12, suppress_radius=1, ratio_enable=True)


class MalformedStreamTest(MatchBaseTest):
    """REQ-KPS-1, REQ-KPS-2: beats outside frames, reserved beats, SOF without EOF, KP after
    EOF; each counted once in KP_STREAM_ERRORS, output bit-exact."""

    stall_percent = 30

    def config(self) -> PipelineConfig:
        return SMALL.replace(feature_limit=8, suppress_radius=0)

    def frames(self, rng: np.random.Generator) -> Frames:
        return malformed_frames(rng)

    def check_phase(self) -> None:
        errors = self.env.predictor.core.counters["kp_stream_errors"]
        assert errors == MALFORMED_ERRORS, f"model counted {errors} stream errors"


class LateFlagsTest(MatchBaseTest):
    """REQ-KPS-4, REQ-KPS-2, REQ-TX-5: a frame's flags are SOF | EOF, in every header and in
    bit 1798 of every record sent: first flags on EOF only (the whole pipeline's
    detector), then on both, a frame closed by a SOF (its own SOF flags only) and a
    stray EOF; bit-exact against the model, with output stalls."""

    stall_percent = 20

    def config(self) -> PipelineConfig:
        return SMALL.replace(feature_limit=8, suppress_radius=1, ratio_enable=True)

    async def stream(self) -> None:
        rng = np.random.default_rng(self.seed)
        for seq in (EofFlagsSeq("eof_flags", rng), SofEofFlagsSeq("sof_eof_flags", rng, 100)):
            self.expect_frames(seq.frames, seq.get_name())
            await seq.start(self.env.kp.seqr)

    def check_phase(self) -> None:
        core = self.env.predictor.core
        errors = core.counters["kp_stream_errors"]
        assert errors == SOF_EOF_FLAG_ERRORS, f"model counted {errors} stream errors"
        seen = {(fr.sof_flags != 0, fr.eof_flags != 0) for fr in core.frames}
        assert seen == {(False, False), (True, False), (False, True), (True, True)}, seen
        for fr in core.frames:  # what the scoreboard compared the DUT's bytes with
            assert fr.tx.flags == fr.sof_flags | fr.eof_flags
            if fr.tx.flags:
                assert (fr.tx.records[:, 0] & 0x40).all(), "a flagged frame's record unflagged"


class SparseStreamTest(MatchBaseTest):
    """REQ-SYS-2, REQ-KPS-1, REQ-TX-1: keypoints one every ``PACE`` cycles, the next
    frame after the last one has been sent (at 1 pixel per clock a 2048x1088 frame
    lasts 2.2 million cycles, so both are far denser than the detector's real output):
    the core accepts every beat the cycle it is offered, so the input never waits
    (busy cycles 0), and the output is bit-exact.  Signal transport only (it times
    the input cycle by cycle)."""

    #: Worst-case cycles per keypoint at LimitMax 64, P 1: a search of 64 slots, plus
    #: the filter's and engine's pipeline, with margin.
    PACE = 160

    def config(self) -> PipelineConfig:
        return SMALL.replace(feature_limit=40, suppress_radius=2, ratio_enable=True)

    async def stream(self) -> None:
        kp = self.tp.kp
        if not hasattr(kp, "set_pace"):
            raise AssertionError(f"SparseStreamTest needs the signal transport, not {self.tp.name}")
        kp.set_pace(self.PACE)
        rng = np.random.default_rng(self.seed)
        for k, frame in enumerate(random_frames(rng, [30, 36, 41, 25])):
            await self.send(f"frame{k}", [frame], per_beat=self.PACE)
            await kp.drained()
            await self.wait_idle()

    def check_phase(self) -> None:
        waited = int(self.tp.kp.busy_cycles)
        assert waited == 0, f"the input waited {waited} cycles at one keypoint per {self.PACE}"


class KeypointFloodTest(MatchBaseTest):
    """REQ-TX-8, REQ-MATCH-3, REQ-STAT-1: a frame of :attr:`FLOOD` keypoints, more than a
    u16 FRAME_END field holds: its kp_in and kp_over_limit saturate at 65,535 while the
    KP_IN and KP_OVER_LIMIT registers count every keypoint; the next frame searches the
    one stored.  Bit-exact against the model.  feature_limit 1: a candidate admitted
    once the bank is full makes the next wait for a scan of feature_limit slots
    (REQ-MATCH-3), so the smallest limit keeps the 65,560 candidates (a margin of 24
    over 2^16 for the few the radius suppresses) at a few cycles each."""

    FLOOD = 65_560

    def config(self) -> PipelineConfig:
        return SMALL.replace(feature_limit=1, suppress_radius=1)

    def frames(self, rng: np.random.Generator) -> Frames:
        return random_frames(rng, [self.FLOOD, 9])

    def check_phase(self) -> None:
        first = self.env.predictor.core.frames[0].tx
        assert min(first.kp_in, first.kp_over_limit) > 0xFFFF, (
            f"{first.kp_in} in, {first.kp_over_limit} over the limit: a u16 field not exceeded"
        )


class FifoFullTest(MatchBaseTest):
    """REQ-MATCH-1, REQ-MATCH-8, REQ-TX-5: a frame whose every keypoint matches, as many
    as the build stores (LimitMax), after a frame of the same descriptors: the match
    FIFO holds a whole frame's matches until the frame closes, so it fills to its depth
    exactly, and every match still leaves bit-exact."""

    def config(self) -> PipelineConfig:
        return SMALL.replace(
            feature_limit=self.limit_max, suppress_radius=0, match_threshold=(1 << 18) - 1
        )

    def frames(self, rng: np.random.Generator) -> Frames:
        n = self.limit_max
        desc = rng.integers(0, 256, (n, DESC_LEN))
        x, y = rng.integers(0, 2000, n), rng.integers(0, 2000, n)
        a, b = records(desc, x, y, rng), records(desc[::-1], x, y, rng)
        return [frame_beats(a, 1, 2), frame_beats(b, 2, 3), frame_beats(a[: n // 2], 3, 4)]
