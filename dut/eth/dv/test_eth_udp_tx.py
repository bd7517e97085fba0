"""eth_udp_tx on Verilator: every frame equals build_udp_frame, byte for byte.

The cocotb tests (functions decorated with ``@cocotb.test()``) run inside the
simulator; ``test_eth_udp_tx_sim`` is the pytest wrapper that builds the
design and runs them, ``test_lint`` the Verilator lint.

One coroutine per test drives every port once per clock: inputs are written
after the rising edge, and handshakes are read at the falling edge, when
everything has settled, so the bench sees exactly what the next rising edge
will sample.
"""

from __future__ import annotations

import dataclasses
import random
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import dpkt
import pytest
from cocotb.triggers import FallingEdge, RisingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.dv.axis import AxisSink, AxisSource
from siftqual.ground import sources as manifest
from siftqual.ground import toolchain
from siftqual.net.checksum import ones_complement_sum
from siftqual.net.packets import build_udp_frame

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
ROOT = DV.parents[2]
SOURCES = manifest.sources("siftqual:eth:udp_tx")
TOP = "eth_udp_tx"
#: The build's parameters (the SPEC's when the build does not set them).
TTL = int(build.params().get("Ttl", 64))
MIN_FRAME = int(build.params().get("MinFrameBytes", 60))


@dataclass
class Hdr:
    """One header descriptor and its payload."""

    dst_mac: bytes
    src_mac: bytes
    src_ip: bytes
    dst_ip: bytes
    ident: int
    src_port: int
    dst_port: int
    payload: bytes

    @staticmethod
    def random(rng: random.Random, length: int) -> Hdr:
        return Hdr(
            dst_mac=rng.randbytes(6),
            src_mac=rng.randbytes(6),
            src_ip=rng.randbytes(4),
            dst_ip=rng.randbytes(4),
            ident=rng.randrange(1 << 16),
            src_port=rng.randrange(1 << 16),
            dst_port=rng.randrange(1 << 16),
            payload=rng.randbytes(length),
        )

    def expected(self) -> bytes:
        """The model's frame (REQ-TX-2..4: UDP checksum 0, DF, TTL 64, padded to 60).

        Another Ttl or MinFrameBytes of the build changes just that field or the padding.
        """
        frame = build_udp_frame(
            dst_mac=self.dst_mac,
            src_mac=self.src_mac,
            src_ip=self.src_ip,
            dst_ip=self.dst_ip,
            src_port=self.src_port,
            dst_port=self.dst_port,
            payload=self.payload,
            identification=self.ident,
            ttl=TTL,
            udp_checksum_on=False,
        )
        frame = frame[: 42 + len(self.payload)]
        return frame + bytes(max(0, MIN_FRAME - len(frame)))


def check_with_dpkt(frame: bytes, h: Hdr) -> None:
    """An independent parser agrees on every field (REQ-TX-2..4)."""
    eth = dpkt.ethernet.Ethernet(frame)
    assert eth.dst == h.dst_mac and eth.src == h.src_mac and eth.type == 0x0800
    ip = eth.data
    assert isinstance(ip, dpkt.ip.IP)
    assert (ip.v, ip.hl, ip.tos, ip.ttl, ip.p) == (4, 5, 0, TTL, 17)
    assert ip.off == dpkt.ip.IP_DF and ip.id == h.ident
    assert ip.len == 28 + len(h.payload)
    assert ip.src == h.src_ip and ip.dst == h.dst_ip
    assert ones_complement_sum(frame[14:34]) == 0xFFFF, "IPv4 header checksum"
    assert dpkt.in_cksum(frame[14:34]) == 0
    udp = ip.data
    assert isinstance(udp, dpkt.udp.UDP)
    assert (udp.sport, udp.dport, udp.ulen, udp.sum) == (
        h.src_port,
        h.dst_port,
        8 + len(h.payload),
        0,
    )
    assert bytes(udp.data) == h.payload
    assert len(frame) == max(MIN_FRAME, 42 + len(h.payload))
    assert not any(frame[42 + len(h.payload) :]), "padding is zero"


class Bench:
    """Descriptor and payload drivers, a sink with random stalls, AXI checks."""

    def __init__(
        self,
        dut: object,
        rng: random.Random,
        p_ready: float = 1.0,
        p_valid: float = 1.0,
        p_hdr: float = 1.0,
    ) -> None:
        self.dut = dut
        self.rng = rng
        self.p_hdr = p_hdr
        self.hdrs: deque[Hdr] = deque()
        #: payload beats (data, last), all frames in order
        self.payload = AxisSource(dut, "s", rng, p_valid)
        # Now and then a long stall, when the sink stalls at all.
        long_stall = (0.01, (20, 200)) if p_ready < 1 else None
        self.sink = AxisSink(dut, "m", rng, p_ready, long_stall)
        self.frames = self.sink.frames
        self.errors = 0
        self.hdr_on = False
        self.cycle = 0

    @property
    def cur(self) -> bytearray:
        """The bytes of the frame in progress."""
        return self.sink.cur

    def cycles(self) -> float:
        """Cycles the queued frames are expected to take at the drivers' and sink's rates."""
        n = sum(max(MIN_FRAME, 42 + len(h.payload)) for h in self.hdrs)
        rate = min(self.sink.p_ready, self.payload.p_valid, 1.0)
        stalls = n * 0.01 * 200 if self.sink.long_stall else 0.0
        return n / max(rate, 0.05) + stalls + len(self.hdrs) * (10 / self.p_hdr)

    def push(self, h: Hdr, beats: list[tuple[int, int]] | None = None) -> None:
        """Queue a frame; ``beats`` overrides the payload beats (tlast tests)."""
        self.hdrs.append(h)
        if beats is None:
            n = len(h.payload)
            beats = [(b, int(i == n - 1)) for i, b in enumerate(h.payload)]
        self.payload.push(beats)

    def _drive(self) -> None:
        d, rng = self.dut, self.rng
        if not self.hdr_on and self.hdrs and rng.random() < self.p_hdr:
            h = self.hdrs[0]
            d.s_eth_dst_mac_i.value = int.from_bytes(h.dst_mac, "big")
            d.s_eth_src_mac_i.value = int.from_bytes(h.src_mac, "big")
            d.s_ip_src_ip_i.value = int.from_bytes(h.src_ip, "big")
            d.s_ip_dst_ip_i.value = int.from_bytes(h.dst_ip, "big")
            d.s_ip_identification_i.value = h.ident
            d.s_udp_src_port_i.value = h.src_port
            d.s_udp_dst_port_i.value = h.dst_port
            d.s_udp_payload_len_i.value = len(h.payload)
            self.hdr_on = True
        d.s_hdr_valid_i.value = int(self.hdr_on)
        # A valid beat stays valid with the same data until taken (AXI4-Stream).
        self.payload.drive()
        self.sink.drive(self.cycle)

    def _sample(self) -> None:
        d = self.dut
        if self.hdr_on and d.s_hdr_ready_o.value:
            self.hdrs.popleft()
            self.hdr_on = False
        self.payload.sample()
        self.errors += int(d.err_payload_o.value)
        self.sink.sample()  # the AXI4-Stream hold rule on m_*

    async def run(self, n_frames: int) -> None:
        """Clock until ``n_frames`` frames have left and the block is idle."""
        watchdog.expect(watchdog.bound(self.cycles()), f"{n_frames} frames")
        while len(self.frames) < n_frames or self.dut.busy_o.value:
            await RisingEdge(self.dut.clk_i)
            self._drive()
            await FallingEdge(self.dut.clk_i)
            self._sample()
            self.cycle += 1


async def setup(dut: object) -> None:
    inputs = ("s_hdr_valid_i", "s_tvalid_i", "s_tlast_i", "m_tready_i", "s_tdata_i")
    await clock.start(dut, clock.SYNC3_SETTLE2, inputs)


def check_frames(bench: Bench, hdrs: list[Hdr]) -> None:
    assert len(bench.frames) == len(hdrs)
    for k, (got, h) in enumerate(zip(bench.frames, hdrs, strict=True)):
        exp = h.expected()
        assert got == exp, f"frame {k} (payload {len(h.payload)}): {got.hex()} != {exp.hex()}"
        check_with_dpkt(got, h)


@watchdog.test()
async def frames_full_rate(dut: object) -> None:
    """REQ-TX-2, REQ-TX-3, REQ-TX-4: frames back to back, no stalls; lengths 0, 1, pad edge."""
    await setup(dut)
    rng = random.Random(1)
    lengths = [0, 1, 2, 17, 18, 19, 64, 255, 1472, 0, 1]
    hdrs = [Hdr.random(rng, n) for n in lengths]
    bench = Bench(dut, rng)
    for h in hdrs:
        bench.push(h)
    await bench.run(len(hdrs))
    check_frames(bench, hdrs)
    # Back to back: the whole sequence costs little more than its bytes.
    total = sum(len(h.expected()) for h in hdrs)
    assert bench.cycle < total + 4 * len(hdrs) + 10, (bench.cycle, total)
    assert bench.errors == 0


@watchdog.test()
async def frames_random_stalls(dut: object) -> None:
    """REQ-TX-2, REQ-TX-3, REQ-TX-4, REQ-TX-9: random headers and lengths, random
    tready (with long stalls), gaps in payload and descriptor valid; AXI stability."""
    await setup(dut)
    rng = random.Random(2)
    lengths = [0, 1] + [
        rng.choice([rng.randrange(0, 24), rng.randrange(0, 400)]) for _ in range(24)
    ]
    hdrs = [Hdr.random(rng, n) for n in lengths]
    bench = Bench(dut, rng, p_ready=0.6, p_valid=0.7, p_hdr=0.5)
    for h in hdrs:
        bench.push(h)
    await bench.run(len(hdrs))
    check_frames(bench, hdrs)
    assert bench.errors == 0


@watchdog.test()
async def payload_tlast_mismatch(dut: object) -> None:
    """REQ-TX-9: an early tlast zero-fills, a missing one drops the excess; the length
    announced in the headers holds, the next frame is intact and err_payload_o counts both."""
    await setup(dut)
    rng = random.Random(3)
    early, late, good = (Hdr.random(rng, n) for n in (40, 30, 25))
    bench = Bench(dut, rng, p_ready=0.8, p_valid=0.8)
    # early: 10 bytes, tlast on the 10th; the frame carries 30 zeros after them
    bench.push(early, [(b, int(i == 9)) for i, b in enumerate(early.payload[:10])])
    # late: 30 bytes without tlast, then 5 extra bytes, tlast on the last
    extra = [(b, 0) for b in late.payload] + [(0xA5, 0)] * 4 + [(0x5A, 1)]
    bench.push(late, extra)
    bench.push(good)
    await bench.run(3)
    early_sent = dataclasses.replace(early, payload=early.payload[:10] + bytes(30))
    check_frames(bench, [early_sent, late, good])
    assert bench.errors == 2


@watchdog.test()
async def reset_mid_frame(dut: object) -> None:
    """REQ-KPS-3: reset in the middle of a frame leaves it unfinished; the next is intact."""
    await setup(dut)
    rng = random.Random(4)
    cut, good = Hdr.random(rng, 200), Hdr.random(rng, 50)
    bench = Bench(dut, rng, p_ready=0.9)
    bench.push(cut)
    watchdog.expect(watchdog.bound(120), "120 cycles into a frame")
    for _ in range(120):
        await RisingEdge(dut.clk_i)
        bench._drive()
        await FallingEdge(dut.clk_i)
        bench._sample()
    assert not bench.frames and len(bench.cur) > 42
    # Two clocks in reset; read before any edge after the release.
    await clock.reset(dut, clock.ResetShape(hold_rises=2), ("s_hdr_valid_i", "s_tvalid_i"))
    assert not dut.m_tvalid_o.value and not dut.busy_o.value
    bench = Bench(dut, rng, p_ready=0.9)
    bench.push(good)
    await bench.run(1)
    check_frames(bench, [good])


# --- pytest ------------------------------------------------------------------


@pytest.mark.parametrize(
    ("ttl", "min_frame", "tmr"),
    [(64, 60, 0), (128, 0, 0), (64, 60, 1)],
    ids=["spec", "ttl128-nopad", "spec-tmr"],
)
def test_eth_udp_tx_sim(ttl: int, min_frame: int, tmr: int) -> None:
    """REQ-TX-2, REQ-TX-3, REQ-TX-4, REQ-TX-9, REQ-KPS-3: the cocotb tests above on
    Verilator, with the SPEC's parameters and with another TTL and no padding;
    REQ-HARD-1, REQ-HARD-8: the same bytes with every flop triplicated."""
    params = {"Ttl": ttl, "MinFrameBytes": min_frame}
    if tmr:
        params["Tmr"] = 1
    build.run(TOP, SOURCES, Path(__file__).stem, DV, params, n_tests=4)


def test_lint() -> None:
    """REQ-TX-2, REQ-TX-3, REQ-TX-4, REQ-HARD-1: eth_udp_tx is Verilator -Wall lint clean,
    also with Tmr = 1."""
    for extra in ([], ["-GTmr=1"]):
        r = toolchain.run_verilator(
            ["--lint-only", "-Wall", "--top-module", TOP, *extra, *map(str, SOURCES)]
        )
        assert r.returncode == 0, r.stderr
