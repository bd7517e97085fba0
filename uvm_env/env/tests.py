"""pyuvm tests of match_top.  Each builds :class:`MatchEnv`, programs the
registers from a PipelineConfig (REQ-REG-1), drives a keypoint stream, waits
until the core is idle, reads the status registers, and leaves the verdict to
the scoreboards' check_phase.

The cocotb entry points (cocotb_tests.py) fill :data:`CONTEXT` before
``run_test`` (run_test clears ConfigDB, so the values travel through here and
the test's build_phase publishes them in ConfigDB).

Every test runs under the DV library's simulated-time watchdog (the entry
points are ``watchdog.test``): each stream the test sends states a bound
from the model's run of that stimulus (:meth:`MatchBaseTest.send`), and the
drain to idle gets that bound again plus the idle wait's own reads."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from pyuvm import ConfigDB, uvm_test

from siftqual.dut.dv import watchdog
from siftqual.dut.match.dv.match_dv import stream_timing
from siftqual.ground.regmap import RESETS
from siftqual.model.config import PipelineConfig
from siftqual.model.constants import DESC_BITS, DESC_LEN
from siftqual.uvm_env.agents.transport import Transports

from .env import MatchEnv
from .predictor import CONFIG_ADDRS, held_register
from .sequences import (
    COUNTER_ADDRS,
    HARDENED_ADDRS,
    HW_VARIANT_ADDR,
    ID_ADDR,
    ID_VALUE,
    SCRUB_PASSES_ADDR,
    STATUS_ADDR,
    KpFramesSeq,
    ReadStatusSeq,
    RegProgramSeq,
    RegReadSeq,
    RegWriteSeq,
)
from .stimulus import (
    MALFORMED_ERRORS,
    SMALL,
    Frames,
    corner_frames,
    frame_beats,
    malformed_frames,
    random_frames,
    random_records,
    real_image_frames,
    records,
)

#: Filled by the cocotb entry point: transports, seed, stall, limit_max, ways, fault,
#: fault_frame, coverage_json.
CONTEXT: dict[str, Any] = {}
#: Cycles :meth:`MatchBaseTest.wait_idle` may spend after the output is complete: its
#: 2000 idle STATUS reads, a few cycles each.
IDLE_WAIT_CYCLES = 2000 * 4


class MatchBaseTest(uvm_test):
    """Program, stream, wait for idle, read status; subclasses choose cfg and frames."""

    stall_percent: ClassVar[int] = 0
    #: Input idle cycles, where the transport supports them (signal).
    gap_percent: ClassVar[int] = 0

    def config(self) -> PipelineConfig:
        """The registers of this test."""
        return SMALL

    def frames(self, rng: np.random.Generator) -> Frames:
        """The stream of this test."""
        return random_frames(rng, [5, 7, 6])

    def build_phase(self) -> None:
        ctx = CONTEXT
        self.tp: Transports = ctx["transports"]
        self.seed = int(ctx.get("seed", 1))
        self.limit_max = int(ctx.get("limit_max", 4096))
        self.ways = int(ctx.get("ways", 1))
        self.last_bound = 0
        self.prev_frames: Frames = []
        self.cfg = self.config()
        stall = ctx.get("stall")
        self.stall = int(stall) if stall is not None else self.stall_percent
        db = ConfigDB()
        db.set(None, "*", "transports", self.tp)
        db.set(None, "*", "transport", self.tp.name)
        db.set(None, "*", "cfg", self.cfg)
        db.set(None, "*", "limit_max", self.limit_max)
        db.set(None, "*", "stall_percent", self.stall)
        db.set(None, "*", "seed", self.seed)
        db.set(None, "*", "hw_variant", int(ctx.get("hw_variant", 0)))
        for key in ("fault", "fault_frame", "coverage_json"):
            if ctx.get(key) is not None:
                db.set(None, "*", key, ctx[key])
        self.env = MatchEnv("env", self)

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
        watchdog.expect(self.last_bound, f"{type(self).__name__} {what}: {len(beats)} beats")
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

    async def run_phase(self) -> None:
        self.raise_objection()
        self.tp.eth.set_stall(self.stall, self.seed)
        set_gap = getattr(self.tp.kp, "set_gap", None)
        if set_gap is not None and self.gap_percent:
            set_gap(self.gap_percent, self.seed + 1)
        ident = RegReadSeq("id", [ID_ADDR])
        await ident.start(self.env.reg.seqr)
        await RegProgramSeq("program", self.cfg).start(self.env.reg.seqr)
        await self.stream()
        await self.tp.kp.drained()
        watchdog.expect(self.last_bound + IDLE_WAIT_CYCLES, f"{type(self).__name__}: drain")
        await self.wait_idle()
        await ReadStatusSeq().start(self.env.reg.seqr)
        # Let the monitors publish what the last cycles delivered.
        for _ in range(4):
            await self.tp.reg.read(STATUS_ADDR)
        self.drop_objection()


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


class RegisterChangeTest(MatchBaseTest):
    """REQ-REG-2, REQ-REG-1: registers rewritten between frames and in the middle of a
    frame take effect at the next SOF (threshold, limit, radius, ratio test, payload
    size, addresses); a saturating feature_limit write counts in CFG_CLAMPED."""

    def config(self) -> PipelineConfig:
        return SMALL.replace(feature_limit=10, suppress_radius=1)

    async def stream(self) -> None:
        rng = np.random.default_rng(self.seed)
        reg = self.env.reg.seqr
        frames = random_frames(rng, [8, 9, 12, 7, 11, 6, 10])
        await self.send("a", frames[:2])
        second = self.cfg.replace(
            feature_limit=8, match_threshold=9000, ratio_enable=True, tx_max_payload=241
        )
        await RegProgramSeq("between", second).start(seqr=reg)
        await self.send("b", frames[2:4])
        # A write inside frame 4 (after its SOF): frame 4 keeps `second`, frame 5 sees it.
        f4 = frames[4]
        await self.send("c", [f4[:5]])
        third = second.replace(
            suppress_radius=0,
            feature_limit=100_000,  # saturates to LimitMax
            tx_dst_port=40000,
            tx_src_ip=bytes((10, 0, 0, 7)),
        )
        await RegProgramSeq("inside", third).start(seqr=reg)
        await self.send("d", [f4[5:], *frames[5:]])


def _addresses(byte: int) -> dict[str, object]:
    """Every output address field filled with one byte pattern (REQ-TX-2..4)."""
    word = int.from_bytes(bytes([byte]) * 2, "big")
    return {
        "tx_src_mac": bytes([byte]) * 6,
        "tx_dst_mac": bytes([byte]) * 6,
        "tx_src_ip": bytes([byte]) * 4,
        "tx_dst_ip": bytes([byte]) * 4,
        "tx_src_port": word,
        "tx_dst_port": word,
    }


_ONES = 0xFFFFFFFF
#: One configuration per frame of ConfigExtremesTest, applied at that frame's SOF
#: (REQ-REG-2).  The first four are bit patterns (all zeros, all ones, 0x55.., 0xAA..)
#: so that every configuration bit rises and falls through registers, filter, engine
#: and transmitter; out-of-range values are written unclamped for the core to saturate
#: (REQ-SYS-3).  With the rest, every match_threshold bin (0, below, at and above the
#: reset value, the largest 2^18-1) runs with the ratio test on and off, and
#: feature_limit 1 / small / LimitMax and suppress_radius 0 / 3 / other / 15 all occur.
_RESET_T = RESETS["match_threshold"]
_HIGH_T = (_RESET_T + (1 << 18) - 1) // 2  # between the reset value and the largest
EXTREMES: list[dict[str, object]] = [
    dict(ratio_enable=False, match_threshold=0, feature_limit=0, suppress_radius=0,
         ratio_q8=0, tx_max_payload=0, **_addresses(0x00)),
    dict(ratio_enable=True, match_threshold=_ONES, feature_limit=_ONES, suppress_radius=_ONES,
         ratio_q8=_ONES, tx_max_payload=_ONES, **_addresses(0xFF)),
    dict(ratio_enable=False, match_threshold=0x15555, feature_limit=5, suppress_radius=5,
         ratio_q8=0x55, tx_max_payload=0x555, **_addresses(0x55)),
    dict(ratio_enable=True, match_threshold=0x2AAAA, feature_limit=0xAA, suppress_radius=10,
         ratio_q8=0xAA, tx_max_payload=0x2AA, **_addresses(0xAA)),
    dict(ratio_enable=True, match_threshold=0, feature_limit=1, suppress_radius=3),
    dict(ratio_enable=False, match_threshold=6000, feature_limit=12, suppress_radius=1),
    dict(ratio_enable=True, match_threshold=6000, feature_limit=12, suppress_radius=2),
    dict(ratio_enable=True, match_threshold=_RESET_T, feature_limit=9, suppress_radius=15),
    dict(ratio_enable=False, match_threshold=(1 << 18) - 1, feature_limit=9, suppress_radius=3),
    dict(ratio_enable=False, match_threshold=_HIGH_T, feature_limit=12, suppress_radius=3),
    dict(ratio_enable=True, match_threshold=14000, feature_limit=11, suppress_radius=4),
    dict(ratio_enable=False, match_threshold=_RESET_T, feature_limit=_ONES, suppress_radius=0,
         tx_max_payload=241),
]  # fmt: skip
#: Keypoints per frame of ConfigExtremesTest (frames 0 and 1 get one more, see
#: extreme_frames): frame 4 is empty, so frame 5 searches an
#: empty bank (prev_valid set, prev_count 0); the last frame has more matches than one
#: packet of tx_max_payload 241 holds.
EXTREMES_COUNTS = [9, 12, 8, 13, 0, 11, 10, 12, 9, 10, 11, 30]


#: SOF fields (frame_count, block_id, flags) of ConfigExtremesTest's frames: the same
#: bit patterns as the registers, so every SOF field bit rises and falls too (REQ-KPS-1).
_SOF_PATTERNS = (0x0000, 0xFFFF, 0x5555, 0xAAAA)


def extreme_frames(rng: np.random.Generator) -> Frames:
    """ConfigExtremesTest's stream: random related frames of EXTREMES_COUNTS keypoints,
    the first led by a keypoint whose descriptor is all zeros and the second by one of
    all 8191s (the largest L1 distance, 136 x 8191 = 1,113,976: the top bit of the
    21-bit distance, REQ-MATCH-4), with SOF fields of the patterns above."""
    recs = random_records(rng, EXTREMES_COUNTS)
    for k, v in ((0, 0), (1, (1 << DESC_BITS) - 1)):
        lead = records(np.full((1, DESC_LEN), v), np.array([5]), np.array([7]), rng)
        recs[k] = np.concatenate([lead, recs[k]])
    out = []
    for k, r in enumerate(recs):
        pat = _SOF_PATTERNS[k % len(_SOF_PATTERNS)]
        out.append(frame_beats(r, pat ^ k, pat, pat))
    return out


class ConfigExtremesTest(MatchBaseTest):
    """REQ-REG-1, REQ-REG-2, REQ-SYS-3, REQ-MATCH-2/3/6/7, REQ-TX-2..6: one frame per
    configuration of :data:`EXTREMES` (bit patterns and range ends, written between
    frames), each compared bit-exactly; every saturating write counts in CFG_CLAMPED."""

    def config(self) -> PipelineConfig:
        return SMALL.replace(**EXTREMES[0])

    async def stream(self) -> None:
        rng = np.random.default_rng(self.seed)
        frames = extreme_frames(rng)
        for k, (frame, change) in enumerate(zip(frames, EXTREMES, strict=True)):
            if k:
                await RegProgramSeq(f"cfg{k}", SMALL.replace(**change)).start(self.env.reg.seqr)
            await self.send(f"frame{k}", [frame])


#: Addresses REQ-REG-1 maps to nothing: between the blocks, past the end, and
#: addresses that are not a multiple of 4 (they must not alias a register).
UNMAPPED_ADDRS = (0x38, 0x3C, 0x80, 0xFC, 0x01, 0x06, 0x43, 0x6B)
#: Write patterns of RegisterReadbackTest: every bit written 0 and 1, both phases.
READBACK_PATTERNS = (0x00000000, _ONES, 0x55555555, 0xAAAAAAAA, 0x00000001, 0x0001FFFF)


class RegisterReadbackTest(MatchBaseTest):
    """REQ-REG-1, REQ-HARD-7: each RW register written with every pattern of
    :data:`READBACK_PATTERNS` reads back its field bits or its saturated value (the
    model's saturation, :func:`held_register`); writes to the RO registers (ID,
    counters, STATUS, the REQ-HARD-7 registers) change nothing; unmapped addresses read
    0 whatever was written; the hardened registers are read right after reset and at
    the end.  Then the test's registers are restored and one frame (the first after
    reset: nothing to search, so the input never waits) is compared bit-exactly."""

    def config(self) -> PipelineConfig:
        return SMALL.replace(feature_limit=16, suppress_radius=3)

    def check_phase(self) -> None:
        assert not self.readback_errors, "; ".join(self.readback_errors[:8])

    async def _read(self, addrs: list[int]) -> list[int]:
        seq = RegReadSeq("rb", addrs)
        await seq.start(self.env.reg.seqr)
        return seq.values

    async def stream(self) -> None:
        self.readback_errors: list[str] = []
        errors = self.readback_errors
        hard = [*HARDENED_ADDRS.values(), SCRUB_PASSES_ADDR, HW_VARIANT_ADDR]
        await self._read(hard)  # before the first scrub sweep: SCRUB_PASSES reads 0
        reg = self.env.reg.seqr
        for addr in CONFIG_ADDRS:
            for v in READBACK_PATTERNS:
                await RegWriteSeq("w", [(addr, v)]).start(reg)
                (got,) = await self._read([addr])
                want = held_register(addr, v, self.limit_max)
                if got != want:
                    errors.append(
                        f"0x{addr:02x} after writing 0x{v:08x}: read 0x{got:08x}, "
                        f"expected 0x{want:08x}"
                    )
        ro = [ID_ADDR, *COUNTER_ADDRS.values(), STATUS_ADDR, *hard]
        before = await self._read(ro)
        await RegWriteSeq("ro", [(a, _ONES) for a in ro]).start(reg)
        after = await self._read(ro)
        errors += [
            f"RO register 0x{a:02x} changed by a write: 0x{b:08x} -> 0x{c:08x}"
            for a, b, c in zip(ro, before, after, strict=True)
            if c != b and a not in (SCRUB_PASSES_ADDR,)  # the scrubber runs meanwhile
        ]
        if before[0] != ID_VALUE:
            errors.append(f"ID read 0x{before[0]:08x}")
        for v in (_ONES, 0x5A5A5A5A):
            await RegWriteSeq("unmapped", [(a, v) for a in UNMAPPED_ADDRS]).start(reg)
            for a, got in zip(UNMAPPED_ADDRS, await self._read(list(UNMAPPED_ADDRS)), strict=True):
                if got:
                    errors.append(f"unmapped 0x{a:02x} read 0x{got:08x}")
        await RegProgramSeq("restore", self.cfg).start(reg)
        rng = np.random.default_rng(self.seed)
        await self.send("frame", random_frames(rng, [12]))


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
