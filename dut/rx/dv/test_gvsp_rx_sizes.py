"""gvsp_rx on Verilator at other sensor sizes: the ring's own limit, and full size.

At 128 x 64 a close fills at most 8 KiB, so the descriptor queue always
fills before the ring; at 256 x 128 a close of an empty block keeps the
engine busy for 32768 cycles while two 16383-byte packets arrive, and the
ring's rule (REQ-RX-18) must hold the third back.  The 2048 x 1088 run (the
paper's sensor, slow) checks the widths of the pixel counter and of o.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.rx.dv import rx_dv
from siftqual.dut.rx.dv import rx_pkts as pk
from siftqual.dut.rx.dv.rx_dv import Bench, Eos
from siftqual.model.config import PipelineConfig

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
RING_PARAMS = {"W": 256, "H": 128}
FULL_PARAMS = {"W": 2048, "H": 1088}


def sensor() -> PipelineConfig:
    """The configuration of the build's sensor, rx_max_payload at its top."""
    p = rx_dv.params()
    return PipelineConfig(width=p["W"], height=p["H"], rx_max_payload=16383)


@watchdog.test()
async def ring_full(dut) -> None:  # noqa: ANN001
    """REQ-RX-18: s_tready_o low between frames while the ring cannot take a
    16383-byte frame; nothing lost (everything equals the model)."""
    cfg = sensor()
    bench = Bench(dut, cfg)
    await clock.start(dut, clock.PULSE, rx_dv.INPUTS)
    img = rx_dv.mosaics(cfg, 1)[0].reshape(-1).tobytes()
    p = 16383
    big = [pk.udp(cfg, pk.payload(2, i, img[(i - 1) * p : i * p])) for i in (1, 2, 3)]
    events = rx_dv.frames(
        [
            pk.udp(cfg, pk.leader(cfg, 1)),
            pk.udp(cfg, pk.trailer(cfg, 1, 1)),  # an empty block: a whole frame of fill
            pk.udp(cfg, pk.leader(cfg, 2)),
            *big,
            pk.udp(cfg, pk.trailer(cfg, 2, 4)),
        ]
    )
    events.append(Eos())
    expected = rx_dv.model_run(cfg, events)
    assert [f.flags for f in expected[0]] == [3, 0]  # MISSING_DATA | TRUNCATED, then clean
    watchdog.expect(watchdog.bound(rx_dv.cycles(events, 2, cfg)), "the ring-full stream")
    await bench.run(events)
    rx_dv.compare(expected, bench.frames, bench.counters(), "ring full")
    assert bench.stats.stall_between > 1000, "the ring never held a frame back"
    assert bench.stats.stall_quiet_max <= 8


@watchdog.test()
async def full_size(dut) -> None:  # noqa: ANN001
    """REQ-RX-1..14 at the build's sensor: a clean block at payload 8192, then one
    with a lost packet, a duplicate and a truncated end; every pixel equal."""
    cfg = sensor().replace(rx_max_payload=8964)
    bench = Bench(dut, cfg)
    await clock.start(dut, clock.PULSE, rx_dv.INPUTS)
    faults = {1: ["packet_id_gap", "packet_id_dup", "truncated"]}
    bl = rx_dv.blocks(cfg, 8192, rx_dv.mosaics(cfg, 2), faults, seed=4)
    events = [*rx_dv.frames(bl[0]), *rx_dv.frames(bl[1]), Eos()]
    await rx_dv.check_groups(bench, [rx_dv.Group("full size", events)])


def test_ring_full() -> None:
    """REQ-RX-18: the ring's rule at 256 x 128."""
    build.run(rx_dv.TOP, rx_dv.SRCS, "test_gvsp_rx_sizes", DV, RING_PARAMS, "ring_full")


@pytest.mark.slow
def test_full_size() -> None:
    """REQ-RX-1..14 at 2048 x 1088 (about 4.5 million cycles)."""
    build.run(rx_dv.TOP, rx_dv.SRCS, "test_gvsp_rx_sizes", DV, FULL_PARAMS, "full_size")
