"""pyuvm tests of match_top's registers (REQ-REG-1, REQ-REG-2, REQ-SYS-3, REQ-HARD-7).

Registers rewritten between and inside frames, one frame per extreme
configuration, and every register's read-back; on :class:`~.match_tests.MatchBaseTest`
(program, stream, wait for idle, read status, the scoreboards' verdict)."""

from __future__ import annotations

import numpy as np

from siftqual.ground.regmap import RESETS
from siftqual.model.config import PipelineConfig
from siftqual.model.constants import DESC_BITS, DESC_LEN

from . import match_sequences as regs
from .match_predictor import CONFIG_ADDRS, held_register
from .match_sequences import RegProgramSeq, RegReadSeq, RegWriteSeq
from .match_stimulus import SMALL, Frames, frame_beats, random_frames, random_records, records
from .match_tests import MatchBaseTest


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
        hard = [*regs.HARDENED_ADDRS.values(), regs.SCRUB_PASSES_ADDR, regs.HW_VARIANT_ADDR]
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
        ro = [regs.ID_ADDR, *regs.COUNTER_ADDRS.values(), regs.STATUS_ADDR, *hard]
        before = await self._read(ro)
        await RegWriteSeq("ro", [(a, _ONES) for a in ro]).start(reg)
        after = await self._read(ro)
        errors += [
            f"RO register 0x{a:02x} changed by a write: 0x{b:08x} -> 0x{c:08x}"
            for a, b, c in zip(ro, before, after, strict=True)
            if c != b and a not in (regs.SCRUB_PASSES_ADDR,)  # the scrubber runs meanwhile
        ]
        if before[0] != regs.ID_VALUE:
            errors.append(f"ID read 0x{before[0]:08x}")
        for v in (_ONES, 0x5A5A5A5A):
            await RegWriteSeq("unmapped", [(a, v) for a in UNMAPPED_ADDRS]).start(reg)
            for a, got in zip(UNMAPPED_ADDRS, await self._read(list(UNMAPPED_ADDRS)), strict=True):
                if got:
                    errors.append(f"unmapped 0x{a:02x} read 0x{got:08x}")
        await RegProgramSeq("restore", self.cfg).start(reg)
        rng = np.random.default_rng(self.seed)
        await self.send("frame", random_frames(rng, [12]))
