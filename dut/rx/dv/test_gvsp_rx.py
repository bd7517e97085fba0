"""gvsp_rx on Verilator: clean captures, end of stream, reset, back-pressure, lint.

Every check compares with the reference model (siftqual/model/gvsp_rx.py)
fed the same events: every pixel, frame_count, block_id, flags and every
counter.  The fault classes are in test_gvsp_rx_faults.py, the fuzz test in
test_gvsp_rx_fuzz.py; all share rx_dv's bench and one build.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.rx.dv import rx_dv
from siftqual.dut.rx.dv.rx_dv import Bench, Eos, Frame

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent


async def start(dut, cfg):  # noqa: ANN001, ANN201
    """Clock, reset, configuration; the bench."""
    bench = Bench(dut, cfg)
    await clock.start(dut, clock.PULSE, rx_dv.INPUTS)
    return bench


@watchdog.test()
async def clean_captures(dut) -> None:  # noqa: ANN001
    """REQ-RX-9..13, REQ-RX-18: real images at payloads 100, 1464 and 8192 (the
    frame in one packet and in many, the last short), back to back at line
    rate with no idle cycle between Ethernet frames: everything equals the
    model, and s_tready_o never drops."""
    cfg = rx_dv.config()
    bench = await start(dut, cfg)
    images = rx_dv.mosaics(cfg, 3)
    events: list[rx_dv.Event] = []
    blocks = []
    for payload in (100, 1464, 8192):
        blocks += rx_dv.blocks(cfg, payload, images, first_block_id=payload % 997 + 1)
    for blk in blocks:
        events += rx_dv.frames(blk)
    events.append(Eos())
    expected = rx_dv.model_run(cfg, events)
    assert len(expected[0]) == 9 and all(f.flags == 0 for f in expected[0])
    watchdog.expect(watchdog.bound(rx_dv.cycles(events, 9, cfg)), "the clean captures")
    await bench.run(events)
    rx_dv.compare(expected, bench.frames, bench.counters(), "clean captures")
    st = bench.stats
    assert st.stall_between == 0, f"s_tready_o low {st.stall_between} cycles on a clean stream"
    # Latencies: a block's first payload tlast to its sof, its trailer's tlast to its eof.
    n_in = sum(len(e.data) for e in events if isinstance(e, Frame))
    ends = list(itertools.accumulate(len(b) for b in blocks))
    first = [
        st.first_pixel[k] - st.tlast_cycle[e - n + 1]
        for k, (e, n) in enumerate(zip(ends, map(len, blocks), strict=True))
    ]
    last = [st.eof_cycle[k] - st.tlast_cycle[e - 1] for k, e in enumerate(ends)]
    dut._log.info(
        "clean: %d bytes in, %d frames, %d cycles; payload tlast to sof %s, "
        "trailer tlast to eof %s",
        n_in,
        len(bench.frames),
        st.cycles,
        sorted(set(first)),
        sorted(set(last)),
    )


@watchdog.test()
async def line_rate_payload_sizes(dut) -> None:  # noqa: ANN001
    """REQ-RX-18: slot sizes whose last packet is long (P + short last > 16 KiB
    in flight), at rx_max_payload 16383, back to back: s_tready_o never drops."""
    cfg = rx_dv.config(rx_max_payload=16383)
    bench = await start(dut, cfg)
    images = rx_dv.mosaics(cfg, 2, 3)
    events: list[rx_dv.Event] = []
    for payload in (3000, 5000, 7000, 8000, 16383):
        for blk in rx_dv.blocks(cfg, payload, images, first_block_id=payload):
            events += rx_dv.frames(blk)
    expected = rx_dv.model_run(cfg, events)
    watchdog.expect(watchdog.bound(rx_dv.cycles(events, 10, cfg)), "the payload sizes")
    await bench.run(events)
    rx_dv.compare(expected, bench.frames, bench.counters(), "payload sizes")
    assert bench.stats.stall_between == 0, f"s_tready_o low {bench.stats.stall_between} cycles"
    eofs = bench.stats.eof_cycle
    per = [b - a for a, b in itertools.pairwise(eofs)]
    dut._log.info("cycles between frames at line rate: %s (W*H %d)", per, cfg.width * cfg.height)


@watchdog.test()
async def source_holes_and_tuser(dut) -> None:  # noqa: ANN001
    """REQ-RX-16: tvalid low inside a frame only pauses it; s_tuser_i belongs to
    the tlast beat of each frame, also for back-to-back one-byte frames."""
    cfg = rx_dv.config()
    bench = await start(dut, cfg)
    blk = rx_dv.blocks(cfg, 2048, rx_dv.mosaics(cfg, 1, 2), first_block_id=30)[0]
    holey = [Frame(p, holes=frozenset(range(1, len(p), 7))) for p in blk]
    ones = [Frame(bytes([k]), user=bool(k % 3 == 0)) for k in range(12)]
    flagged = [Frame(blk[2], user=True), Frame(blk[2], user=False)]
    groups = [
        rx_dv.Group("tvalid holes", holey[:3] + ones + flagged[:1] + holey[3:]),
        rx_dv.Group("MAC flag on one frame of two", [Frame(blk[0]), *flagged, Eos()]),
    ]
    await rx_dv.check_groups(bench, groups)


@watchdog.test()
async def end_of_stream(dut) -> None:  # noqa: ANN001
    """REQ-RX-12, REQ-RX-17: eos closes the open block as the model's finish(), in
    order behind every frame already received: in the tlast cycle, a cycle
    later, during the next frame, behind queued packets; none when no block is open."""
    cfg = rx_dv.config()
    bench = await start(dut, cfg)
    b = [blk for blk in rx_dv.blocks(cfg, 1464, rx_dv.mosaics(cfg, 6), first_block_id=40)]
    f = rx_dv.frames
    groups = [
        rx_dv.Group("nothing open", [Eos(), Eos(3)]),
        rx_dv.Group("open block, eos with the last tlast", [*f(b[0][:4]), Eos(0)]),
        rx_dv.Group("eos again", [Eos(1), Eos(5)]),
        rx_dv.Group("after the trailer", [*f(b[1]), Eos(0)]),
        rx_dv.Group("eos a cycle later", [*f(b[2][:-1]), Eos(1)]),
        # During the next frame (the leader): the close comes before it.
        rx_dv.Group("eos during the next leader", [*f(b[3][:3]), Eos(20), *f(b[3][3:])]),
        # Behind queued packets: block 4 misses most of its data, so its
        # trailer's fill keeps the engine busy while block 5 is queued.
        rx_dv.Group(
            "behind queued packets",
            [*f([b[4][0], b[4][1], b[4][-1]]), *f(b[5][:3]), Eos(0), Eos(2)],
        ),
        rx_dv.Group("leader after eos", [*f(b[5][:2]), Eos(0), *f(b[0]), Eos(0)]),
    ]
    await rx_dv.check_groups(bench, groups)


@watchdog.test()
async def reset_mid_packet(dut) -> None:  # noqa: ANN001
    """REQ-RX-19: reset in the middle of a payload packet, with a block open and a
    frame being delivered: everything back to reset state; the rest of the cut
    Ethernet frame is taken as a frame of its own (counted, and dropped by its
    checks); the next block is received cleanly, as by a receiver fresh from reset."""
    cfg = rx_dv.config()
    bench = await start(dut, cfg)
    b = rx_dv.blocks(cfg, 1464, rx_dv.mosaics(cfg, 3), first_block_id=70)
    cut_at, lost = 300, 7
    wh = cfg.width * cfg.height
    for k in range(2):
        # 0: block 0 open, cut in its payload packet 3; 1: block 1's trailer
        # came after packet 1, its fill is being delivered at the cut.
        head = rx_dv.frames(b[0][:3] if k == 0 else b[1][:2])
        cut_pkt = b[0][3] if k == 0 else b[1][2]
        expected = rx_dv.model_run(cfg, head)
        watchdog.expect(watchdog.bound(rx_dv.cycles(head, 1, cfg) + 3 * wh), f"reset {k}")
        await bench.run(head)
        rx_dv.compare(expected, bench.frames, bench.counters(), f"before reset {k}")
        if k == 1:
            await bench.run([Frame(b[1][-1])], drain=False)
            await clock.falling_edges(dut, 100)
            assert int(dut.m_valid_o.value), "no frame in delivery at the reset"
        await bench.run([Frame(cut_pkt)], drain=False, cut_at=cut_at)
        assert int(dut.block_open_o.value) == 1 and int(dut.busy_o.value) == 1
        await clock.pulse_reset(dut, 25)
        bench.cut()
        bench.resync()
        assert int(dut.busy_o.value) == 0 and int(dut.block_open_o.value) == 0
        assert int(dut.s_tready_o.value) == 1 and int(dut.m_valid_o.value) == 0
        assert all(c == 0 for c in bench.counters().values()), "counters not reset"
        bench.frames = []
        tail = [Frame(cut_pkt[cut_at + lost :]), *rx_dv.frames(b[2]), Eos()]
        expected = rx_dv.model_run(cfg, tail)
        assert expected[1]["rx_packets"] == len(b[2]) + 1 and len(expected[0]) == 1
        await bench.run(tail)
        rx_dv.compare(expected, bench.frames, bench.counters(), f"after reset {k}")
        bench.frames = []
        await clock.reset(dut, clock.PULSE, rx_dv.INPUTS)
        bench.resync()


@watchdog.test()
async def back_pressure(dut) -> None:  # noqa: ANN001
    """REQ-RX-18: a lost run of packets and three blocks lost but for their leader
    and trailer make fills longer than the ring absorbs (about 30,000 cycles, in
    which 200 short packets arrive): s_tready_o goes low, only between frames and
    only while the receiver delivers; nothing is lost or reordered (everything
    equals the model)."""
    cfg = rx_dv.config()
    bench = await start(dut, cfg)
    b = rx_dv.blocks(cfg, 100, rx_dv.mosaics(cfg, 6), first_block_id=90)
    lossy = [b[0][0], *b[0][1:3], *b[0][60:]]  # packets 3..59 lost
    events = rx_dv.frames(lossy)
    for blk in b[3:6]:  # a whole frame of fill each
        events += rx_dv.frames([blk[0], blk[-1]])
    events += rx_dv.frames(b[1]) + rx_dv.frames(b[2][:30])
    # A truncated block whose trailer needs a whole frame of fill, then a leader.
    events += rx_dv.frames([b[2][0], b[2][-1]]) + rx_dv.frames(b[1]) + [Eos()]
    expected = rx_dv.model_run(cfg, events)
    watchdog.expect(watchdog.bound(rx_dv.cycles(events, len(expected[0]), cfg)), "the fills")
    await bench.run(events)
    rx_dv.compare(expected, bench.frames, bench.counters(), "back-pressure")
    assert bench.stats.stall_between > 100, "the fills never made s_tready_o low"
    # Low only while delivering: a few decision cycles of the engine at most.
    quiet = bench.stats.stall_quiet_max
    assert quiet <= 8, f"s_tready_o low for {quiet} cycles with no pixel delivered"
    dut._log.info(
        "back-pressure: %d stalled cycles between frames, longest wait %d",
        bench.stats.stall_between,
        bench.stats.stall_max,
    )


@watchdog.test()
async def back_pressure_jumbo(dut) -> None:  # noqa: ANN001
    """REQ-RX-18 with jumbo packets: three empty blocks' closes (a whole frame of
    fill each) put the engine frames behind the line; the ring then fills with
    8000-byte packets until s_tready_o must go low between frames."""
    cfg = rx_dv.config(rx_max_payload=16383)
    bench = await start(dut, cfg)
    b = rx_dv.blocks(cfg, 8000, rx_dv.mosaics(cfg, 6, 1), first_block_id=60)
    events: list[rx_dv.Event] = []
    for blk in b[:3]:
        events += rx_dv.frames([blk[0], blk[-1]])  # leader and trailer only
    for blk in b[3:]:
        events += rx_dv.frames(blk)
    expected = rx_dv.model_run(cfg, events)
    watchdog.expect(watchdog.bound(rx_dv.cycles(events, len(expected[0]), cfg)), "the jumbo lag")
    await bench.run(events)
    rx_dv.compare(expected, bench.frames, bench.counters(), "jumbo back-pressure")
    assert bench.stats.stall_between > 0, "the ring never filled"
    assert bench.stats.stall_quiet_max <= 8


def test_gvsp_rx() -> None:
    """REQ-RX-1..19 at 128 x 64 (the bench's sensor)."""
    build.run(rx_dv.TOP, rx_dv.SRCS, "test_gvsp_rx", DV, rx_dv.PARAMS)


def test_lint() -> None:
    """Verilator -Wall clean at the test size and at the paper's 2048 x 1088."""
    for p in (rx_dv.PARAMS, {"W": 2048, "H": 1088}, {"W": 2048, "H": 1088, "NumBufs": 4}):
        build.lint(rx_dv.TOP, rx_dv.SRCS, p)
