"""match_tx on Verilator: every Ethernet frame equals the model's Transmitter.

The cocotb tests (``@cocotb.test()``) run inside the simulator;
``test_match_tx_sim`` is the pytest wrapper that builds the design and runs
them, ``test_lint`` the Verilator lint.

The bench plays the rest of match_top: it pulses ``start_i`` with a frame's
job, answers record reads after a chosen latency as a bank would, holds the
frame's matches in a first-word-fall-through FIFO model, and sinks the
Ethernet stream with random stalls.  Expected bytes come from
``Transmitter(cfg).send(TxFrame(...))`` with the same matches and counters
and the bank's records as match_tx sends them (bit 1798 OR-ed with the
frame's flags, REQ-KPS-4); the IPv4 identification carries over from frame to frame as in the
model.  One coroutine drives every port once per clock: inputs are written
after the rising edge and handshakes read at the falling edge, when
everything has settled.
"""

from __future__ import annotations

import dataclasses
import random
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from cocotb.triggers import FallingEdge, RisingEdge

from siftqual.dut.dv import build, clock, diff, watchdog
from siftqual.dut.dv.axis import AxisSink
from siftqual.ground import sources as manifest
from siftqual.ground import toolchain
from siftqual.ground.regmap import CFG_FIELDS
from siftqual.model.config import PipelineConfig
from siftqual.model.record import RECORD_BYTES, mark_flagged, unpack
from siftqual.model.tx import Transmitter, pack_matches, parse_output
from siftqual.model.types import TxFrame

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
ROOT = DV.parents[2]
SOURCES = manifest.sources(manifest.MATCH_TOP)
TOP = "match_tx"
N_COCOTB_TESTS = 7
_U16 = 0xFFFF


# --- packing of the packed-struct ports (match_pkg, MSB field first) ---------


def pack_fields(fields: list[tuple[int, int]]) -> int:
    """(value, width) pairs, first pair in the most significant bits."""
    out = 0
    for value, width in fields:
        assert 0 <= value < 1 << width, (value, width)
        out = (out << width) | value
    return out


#: Odd values for the cfg_t fields match_tx does not read, to show they are ignored.
_NOT_TX = {
    "ratio_enable": 1,
    "match_threshold": 0x2AAAA,
    "feature_limit": 0x1555,
    "suppress_radius": 9,
    "ratio_q8": 0xA5,
}


def cfg_word(cfg: PipelineConfig) -> int:
    """``cfg_t`` (layout: regmap.CFG_FIELDS, generated from dut/regs/*.rdl); the
    non-tx fields get odd values to show they are ignored."""
    fields = []
    for name, width in CFG_FIELDS:
        v = _NOT_TX[name] if name in _NOT_TX else getattr(cfg, name)
        fields.append((int.from_bytes(v, "big") if isinstance(v, bytes) else int(v), width))
    return pack_fields(fields)


def meta_word(fr: TxFrame) -> int:
    """``frame_meta_t``."""
    return pack_fields([(fr.frame_count, 16), (fr.block_id, 16), (fr.flags, 16)])


def frame_end_word(fr: TxFrame) -> int:
    """``frame_end_t``: the u16-saturated counters the top hands over (REQ-TX-8)."""
    vals = [
        fr.kp_in,
        fr.kp_suppressed,
        fr.kp_over_limit,
        fr.kp_stored,
        fr.matches.shape[0],
        fr.prev_stored,
    ]
    return pack_fields([(min(v, _U16), 16) for v in vals])


# --- stimulus ----------------------------------------------------------------


def random_frame(rng: random.Random, frame_count: int, n_rec: int, n_match: int) -> TxFrame:
    """A frame's records (random bits: the transmitter passes them unchanged but for bit
    1798, REQ-KPS-4), its matches and its flags (0 in about a quarter of the frames)."""
    records = np.frombuffer(rng.randbytes(n_rec * RECORD_BYTES), dtype=np.uint8)
    matches = np.array(
        [
            [rng.randrange(1 << 16) for _ in range(6)] + [rng.randrange(1 << 32)]
            for _ in range(n_match)
        ],
        dtype=np.int64,
    ).reshape(n_match, 7)
    return TxFrame(
        frame_count=frame_count & _U16,
        block_id=rng.randrange(1 << 16),
        flags=rng.randrange(1 << 16) if rng.random() < 0.75 else 0,
        records=records.reshape(n_rec, RECORD_BYTES).copy(),
        matches=matches,
        kp_in=n_rec + rng.randrange(0, 100),
        kp_suppressed=rng.randrange(0, 50),
        kp_over_limit=rng.randrange(0, 50),
        prev_stored=rng.randrange(0, 4097),
    )


@dataclass
class Job:
    cfg: PipelineConfig
    frame: TxFrame


def expected(jobs: list[Job], identification: int = 0) -> tuple[list[bytes], int, int]:
    """The model's frames for the jobs in order, and its packets_sent/bytes_sent.

    A fresh Transmitter per configuration, the identification handed on: the
    register block latches the configuration per frame, the counter runs on.
    """
    out: list[bytes] = []
    packets = sent = 0
    for job in jobs:
        tx = Transmitter(job.cfg)
        tx.identification = identification
        fr = job.frame
        out.extend(tx.send(dataclasses.replace(fr, records=mark_flagged(fr.records, fr.flags))))
        identification = tx.identification
        packets += tx.packets_sent
        sent += tx.bytes_sent
    return out, packets, sent


# --- bench -------------------------------------------------------------------


@dataclass
class Knobs:
    p_ready: float = 1.0  #: chance that eth_tready_i is high in a cycle
    long_stalls: bool = False  #: now and then hold tready low for 50..400 cycles
    latency: tuple[int, int] = (1, 1)  #: record read latency range, cycles
    trickle: float = 1.0  #: chance per cycle that one more match becomes visible
    gap: tuple[int, int] = (0, 0)  #: idle cycles between done and the next start

    def cycles(self, jobs: list[Job], frame_bytes: int) -> float:
        """Cycles the jobs are expected to take: every byte at the sink's rate, every
        record after its read latency, the longest gaps, a long stall per 300 cycles."""
        n_rec = sum(job.frame.kp_stored for job in jobs)
        rate = frame_bytes / max(self.p_ready, 0.05) + n_rec * self.latency[1]
        stalls = rate / 300 * 400 if self.long_stalls else 0.0
        trickle = sum(job.frame.matches.shape[0] for job in jobs) / max(self.trickle, 0.01)
        return rate + stalls + trickle + len(jobs) * (self.gap[1] + 50)


@dataclass
class Bench:
    dut: object
    rng: random.Random
    knobs: Knobs = field(default_factory=Knobs)

    def __post_init__(self) -> None:
        self.jobs: deque[Job] = deque()
        self.cycle = 0
        self.records: np.ndarray = np.zeros((0, RECORD_BYTES), np.uint8)
        self.fifo: deque[int] = deque()  # visible entries
        self.hidden: deque[int] = deque()  # not yet written into the FIFO
        self.pending: list[int] | None = None  # [slot, cycles to go]
        self.next_slot = 0
        self.started = False  # start_i driven in this cycle
        self.busy_seen = False
        self.wait_until = 0
        long_stall = (0.003, (50, 400)) if self.knobs.long_stalls else None
        self.sink = AxisSink(self.dut, "eth", self.rng, self.knobs.p_ready, long_stall)
        self.pkt_count = 0
        self.pkt_bytes = 0
        self.last_len: int | None = None
        self.end_pending = False
        self.done = 0

    def push(self, job: Job) -> None:
        self.jobs.append(job)

    # One cycle: drive after the rising edge.
    def _drive(self) -> None:
        d, rng, k = self.dut, self.rng, self.knobs
        d.start_i.value = 0
        self.started = False
        if self.jobs and not self.busy_seen and self.cycle >= self.wait_until:
            job = self.jobs.popleft()
            fr = job.frame
            d.start_i.value = 1
            d.meta_i.value = meta_word(fr)
            d.cfg_i.value = cfg_word(job.cfg)
            d.n_records_i.value = fr.kp_stored
            d.n_matches_i.value = fr.matches.shape[0]
            d.frame_end_i.value = frame_end_word(fr)
            self.records = fr.records
            self.next_slot = 0
            for row in fr.matches:
                self.hidden.append(int.from_bytes(pack_matches(row), "big"))
            self.started = True
        else:
            # The job's fields are valid in the start_i cycle only: scramble
            # them otherwise, so the block must have latched them.
            d.meta_i.value = rng.getrandbits(48)
            d.cfg_i.value = rng.getrandbits(247)
            d.n_records_i.value = rng.getrandbits(13)
            d.n_matches_i.value = rng.getrandbits(13)
            d.frame_end_i.value = rng.getrandbits(96)
        # Record read port: one answer, latency cycles after the request.
        d.rec_valid_i.value = 0
        if self.pending is not None:
            self.pending[1] -= 1
            if self.pending[1] == 0:
                slot = self.pending[0]
                d.rec_valid_i.value = 1
                d.rec_data_i.value = int.from_bytes(self.records[slot].tobytes(), "big")
                self.pending = None
        # FIFO: entries become visible one at a time.
        if self.hidden and rng.random() < k.trickle:
            self.fifo.append(self.hidden.popleft())
        d.m_valid_i.value = int(bool(self.fifo))
        if self.fifo:
            d.m_data_i.value = self.fifo[0]
        self.sink.drive(self.cycle)

    # ... and read at the falling edge what the next rising edge samples.
    def _sample(self) -> None:
        d = self.dut
        # Registered status pulses refer to the byte accepted one edge earlier.
        if d.pkt_sent_o.value:
            assert self.last_len is not None, "pkt_sent_o without a frame"
            assert int(d.pkt_bytes_o.value) == self.last_len
            self.pkt_count += 1
            self.pkt_bytes += int(d.pkt_bytes_o.value)
            self.last_len = None
        assert self.last_len is None, "a frame's last byte without pkt_sent_o"
        if d.done_o.value:
            assert self.end_pending, "done_o before the FRAME_END packet ended"
            assert not d.busy_o.value
            self.end_pending = False
            self.done += 1
        busy = bool(d.busy_o.value)
        if self.started:
            assert not busy, "start_i while busy"
        if self.busy_seen and not busy:
            assert d.done_o.value, "busy_o fell without done_o"
            self.wait_until = self.cycle + self.rng.randint(*self.knobs.gap) + 1
        self.busy_seen = busy or self.started
        # Record requests.
        if d.rec_req_o.value:
            assert self.pending is None, "a second record request outstanding"
            assert not d.rec_valid_i.value
            slot = int(d.rec_slot_o.value)
            assert slot == self.next_slot < self.records.shape[0], (slot, self.next_slot)
            self.next_slot += 1
            self.pending = [slot, self.rng.randint(*self.knobs.latency)]
        if d.m_pop_o.value:
            assert self.fifo, "m_pop_o on an empty FIFO"
            self.fifo.popleft()
        # Ethernet sink with the AXI4-Stream hold rule checked.
        beat = self.sink.sample()
        if beat is not None and beat[1]:
            self.last_len = len(self.frames[-1])
            # The last byte of a FRAME_END packet (payload type 3).
            self.end_pending = self.frames[-1][42 + 3] == 3

    @property
    def frames(self) -> list[bytes]:
        """The Ethernet frames received so far."""
        return self.sink.frames

    @property
    def cur(self) -> bytearray:
        """The bytes of the Ethernet frame in progress."""
        return self.sink.cur

    async def step(self) -> None:
        await RisingEdge(self.dut.clk_i)
        self._drive()
        await FallingEdge(self.dut.clk_i)
        self._sample()
        self.cycle += 1

    async def run(self, frame_bytes: int) -> None:
        """Clock until every queued job is done and the status pulses are out.

        The watchdog bounds it by the model's ``frame_bytes`` for the jobs.
        """
        jobs = list(self.jobs)
        watchdog.expect(
            watchdog.bound(self.knobs.cycles(jobs, frame_bytes)), f"{len(jobs)} transmissions"
        )
        target = self.done + len(self.jobs)
        while self.done < target or self.busy_seen:
            await self.step()
        await self.step()  # the last pkt_sent_o
        assert not self.hidden and not self.fifo, "matches left in the FIFO"
        assert self.pending is None and not self.cur

    def reset_ports(self) -> None:
        """What the rest of the core does at reset: no job, no answer, FIFO empty."""
        self.fifo.clear()
        self.hidden.clear()
        self.pending = None
        self.jobs.clear()
        self.sink.cut()
        self.busy_seen = False
        self.last_len = None
        self.end_pending = False


#: Inputs idle in reset: no job, no record answer, FIFO empty, sink not ready.
INPUTS = ("start_i", "rec_valid_i", "m_valid_i", "eth_tready_i")


async def setup(dut: object) -> None:
    await clock.start(dut, clock.SYNC3, INPUTS)


async def reset(dut: object) -> None:
    await clock.reset(dut, clock.SYNC3, INPUTS)


async def run_jobs(dut: object, rng: random.Random, jobs: list[Job], knobs: Knobs) -> Bench:
    """Reset, run the jobs back to back, compare with the model frame by frame."""
    bench = Bench(dut, rng, knobs)
    for job in jobs:
        bench.push(job)
    exp, packets, sent = expected(jobs)
    await bench.run(sum(len(f) for f in exp))
    assert len(bench.frames) == len(exp), (len(bench.frames), len(exp))
    assert bench.frames == exp, diff.packets(exp, bench.frames)
    assert (bench.pkt_count, bench.pkt_bytes) == (packets, sent)
    assert bench.done == len(jobs)
    return bench


DEFAULT = PipelineConfig()
OTHER = PipelineConfig(
    tx_src_mac=bytes.fromhex("a0b1c2d3e4f5"),
    tx_dst_mac=bytes.fromhex("fedcba987654"),
    tx_src_ip=bytes([10, 1, 254, 3]),
    tx_dst_ip=bytes([172, 31, 0, 255]),
    tx_src_port=1,
    tx_dst_port=65535,
    tx_max_payload=2047,
)


@watchdog.test()
async def empty_frame(dut: object) -> None:
    """REQ-TX-1, REQ-TX-8: no records and no matches: one FRAME_END (count 1, first 0)."""
    await setup(dut)
    rng = random.Random(10)
    fr = random_frame(rng, 0, 0, 0)
    bench = await run_jobs(dut, rng, [Job(DEFAULT, fr)], Knobs())
    assert len(bench.frames) == 1 and len(bench.frames[0]) == 74
    assert bench.frames[0][42 + 10 : 42 + 14] == bytes([0, 1, 0, 0])


@watchdog.test()
async def packet_boundaries(dut: object) -> None:
    """REQ-TX-1, REQ-TX-3, REQ-TX-5, REQ-TX-6, REQ-TX-7: 6 and 7 records, 91 and 92
    matches at the default payload; frames in a row keep identification and seq rules."""
    await setup(dut)
    rng = random.Random(11)
    sizes = [(6, 0), (7, 0), (0, 91), (0, 92), (7, 92), (1, 1), (12, 182)]
    jobs = [Job(DEFAULT, random_frame(rng, i, n, m)) for i, (n, m) in enumerate(sizes)]
    bench = await run_jobs(dut, rng, jobs, Knobs(latency=(2, 2)))
    parsed = parse_output(bench.frames, DEFAULT, first_identification=0)
    assert [p.kp_stored for p in parsed] == [n for n, _ in sizes]
    assert [p.packets for p in parsed] == [2, 3, 2, 3, 5, 3, 5]


@watchdog.test()
async def payload_and_addresses(dut: object) -> None:
    """REQ-TX-2, REQ-TX-3, REQ-TX-4, REQ-TX-6, REQ-REG-2: tx_max_payload 241 (one
    record, 14 matches a packet) and 2047 (9 and 126) with other addresses and ports;
    the configuration changes between frames and each transmission keeps its own
    (the inputs are scrambled after start_i); counters above 65535 saturated."""
    await setup(dut)
    rng = random.Random(12)
    small = DEFAULT.replace(tx_max_payload=241, tx_src_port=7, tx_dst_ip=bytes([1, 2, 3, 4]))
    fr0 = random_frame(rng, 0, 3, 30)
    fr1 = random_frame(rng, 1, 19, 130)
    fr1.kp_in = 70000  # the top saturates it to 65535 (REQ-TX-8)
    fr2 = random_frame(rng, 2, 2, 15)
    jobs = [Job(small, fr0), Job(OTHER, fr1), Job(small, fr2)]
    await run_jobs(dut, rng, jobs, Knobs(latency=(1, 4), gap=(0, 5)))


@watchdog.test()
async def backpressure(dut: object) -> None:
    """REQ-TX-9, REQ-TX-1: random tready with long stalls, random record latency
    (up to longer than a record), matches trickling into the FIFO; nothing lost."""
    await setup(dut)
    rng = random.Random(13)
    jobs = [
        Job(DEFAULT, random_frame(rng, i, rng.randrange(0, 14), rng.randrange(0, 120)))
        for i in range(4)
    ]
    # No records: the MATCHES packets start at once and outrun the FIFO.
    jobs.append(Job(DEFAULT, random_frame(rng, 4, 0, 60)))
    jobs.append(Job(DEFAULT.replace(tx_max_payload=241), random_frame(rng, 5, 3, 20)))
    knobs = Knobs(p_ready=0.55, long_stalls=True, latency=(1, 300), trickle=0.03, gap=(0, 20))
    await run_jobs(dut, rng, jobs, knobs)


@watchdog.test()
async def full_rate(dut: object) -> None:
    """REQ-TX-1, REQ-TX-9: no stalls and a short bank latency: about one byte a clock."""
    await setup(dut)
    rng = random.Random(14)
    jobs = [Job(DEFAULT, random_frame(rng, 0, 13, 100))]
    bench = await run_jobs(dut, rng, jobs, Knobs(latency=(3, 3)))
    total = sum(len(f) for f in bench.frames)
    # At most 3 cycles between packets, none inside one (the record prefetch).
    assert bench.cycle <= total + 3 * len(bench.frames), (bench.cycle, total)


async def cut(dut: object, bench: Bench, after_bytes: int) -> bytes:
    """Run until ``after_bytes`` more bytes have left, then reset (REQ-KPS-3)."""
    sent = len(bench.cur) + sum(len(f) for f in bench.frames)
    watchdog.expect(watchdog.bound(after_bytes / bench.knobs.p_ready), f"{after_bytes} bytes")
    while len(bench.cur) + sum(len(f) for f in bench.frames) < sent + after_bytes:
        await bench.step()
    partial = bytes(bench.cur)
    await reset(dut)
    bench.reset_ports()
    assert not dut.busy_o.value and not dut.eth_tvalid_o.value
    return partial


@watchdog.test()
async def reset_mid_packet(dut: object) -> None:
    """REQ-KPS-3, REQ-TX-3: reset inside a KEYPOINTS and inside a MATCHES packet leaves
    it unfinished; afterwards the identification restarts at 0 and a frame is clean."""
    await setup(dut)
    rng = random.Random(15)
    # Cut in the second KEYPOINTS packet of a frame.
    a = random_frame(rng, 0, 10, 50)
    bench = Bench(dut, rng, Knobs(p_ready=0.7, latency=(1, 5)))
    bench.push(Job(DEFAULT, a))
    exp_a, _, _ = expected([Job(DEFAULT, a)])
    partial = await cut(dut, bench, len(exp_a[0]) + 300)
    assert bench.frames == exp_a[:1] and exp_a[1].startswith(partial) and len(partial) == 300
    # A clean frame, then a cut in its successor's MATCHES packet.
    b = random_frame(rng, 0, 2, 40)
    c = random_frame(rng, 1, 0, 60)
    exp_bc, _, _ = expected([Job(DEFAULT, b), Job(DEFAULT, c)])
    bench = Bench(dut, rng, Knobs(p_ready=0.8, latency=(1, 3)))
    bench.push(Job(DEFAULT, b))
    bench.push(Job(DEFAULT, c))
    n_b = len(expected([Job(DEFAULT, b)])[0])
    partial = await cut(dut, bench, sum(len(f) for f in exp_bc[:n_b]) + 100)
    assert bench.frames == exp_bc[:n_b] and exp_bc[n_b].startswith(partial)
    assert exp_bc[n_b][42 + 3] == 2 and len(partial) == 100  # inside c's MATCHES packet
    # After the reset: identification 0 again.
    d = random_frame(rng, 0, 7, 93)
    await run_jobs(dut, rng, [Job(DEFAULT, d)], Knobs(p_ready=0.8, latency=(1, 3)))


@watchdog.test()
async def late_flags(dut: object) -> None:
    """REQ-KPS-4, REQ-TX-5: the frame's flags (one bit, all bits, none) in every header and
    in bit 1798 of every record sent, whichever the bank's record holds; a clean frame
    sends the bank's records as they are."""
    await setup(dut)
    rng = random.Random(17)
    jobs = []
    for k, flags in enumerate((0x0001, 0, 0xFFFF, 0x8000, 0)):
        fr = random_frame(rng, k, 8, 3)
        fr.flags = flags
        fr.records[::2, 0] &= 0xBF  # bit 1798 0 and 1 in the bank
        fr.records[1::2, 0] |= 0x40
        jobs.append(Job(DEFAULT, fr))
    bench = await run_jobs(dut, rng, jobs, Knobs(p_ready=0.7, latency=(1, 3)))
    parsed = parse_output(bench.frames, DEFAULT, first_identification=0)
    for job, got in zip(jobs, parsed, strict=True):
        assert got.flags == job.frame.flags
        want = [1] * 8 if job.frame.flags else [0, 1] * 4
        assert unpack(got.records).flagged.tolist() == want


# --- pytest ------------------------------------------------------------------


def test_match_tx_sim() -> None:
    """REQ-TX-1..9, REQ-KPS-3, REQ-KPS-4: the cocotb tests above on Verilator, bytes equal
    to the model."""
    build.run(TOP, SOURCES, Path(__file__).stem, DV, n_tests=N_COCOTB_TESTS)


def test_lint() -> None:
    """REQ-TX-1..8: match_tx (with eth_udp_tx and match_pkg) is Verilator -Wall lint clean,
    also with Tmr = 1 (REQ-HARD-1)."""
    for extra in ([], ["-GTmr=1"]):
        r = toolchain.run_verilator(
            ["--lint-only", "-Wall", "--top-module", TOP, *extra, *(str(s) for s in SOURCES)]
        )
        assert r.returncode == 0, r.stderr
