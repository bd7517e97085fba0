"""gvsp_rx on Verilator: a seeded fuzz of everything at once, against the model.

Camera blocks of real images with random payload sizes, the camera's faults
(REQ-CAM-4) and, on top, random byte corruption, truncation, reordering,
drops, duplicates, foreign frames, MAC bad-frame flags, random packet and
block ids, idle gaps, end-of-stream pulses and rx_max_payload changes.  The
stream is cut into groups of a few blocks; after each group every frame and
every counter must equal the model's (rx_dv.check_groups), under a watchdog
scaled to the model's run.  The regular test sends a few thousand Ethernet
frames, the slow one more than ten thousand.
"""

from __future__ import annotations

import contextlib
import json
import os
import random
from pathlib import Path

import numpy as np
import pytest

from siftqual.camera.camera import GvspCamera
from siftqual.camera.faults import FAULTS, apply_faults
from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.rx.dv import rx_dv
from siftqual.dut.rx.dv import rx_pkts as pk
from siftqual.dut.rx.dv.rx_dv import Bench, Eos, Frame, Group
from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig
from siftqual.net.packets import UdpFrame, add_vlan_tag

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
#: Environment variable with the fuzz knobs (JSON: seed, frames).
KNOBS_ENV = "RX_FUZZ"
PAYLOADS = (100, 100, 256, 512, 1000, 1464, 1464, 2900, 4096, 8192, 9000)
MAX_PAYLOADS = (8964, 8964, 16383, 1000, 2048)


def _repid(frame: bytes, rng: random.Random) -> bytes:
    """The packet with a random packet_id (or block_id), checksums valid."""
    try:
        u = UdpFrame.unpack(frame)
    except ValueError:
        return frame
    g = bytearray(u.payload)
    if len(g) < 8:
        return frame
    if rng.random() < 0.5:
        g[5:8] = rng.choice([0, 1, 2, rng.randrange(1 << 24)]).to_bytes(3, "big")
    else:
        g[2:4] = rng.randrange(1 << 16).to_bytes(2, "big")
    return UdpFrame(u.eth, u.ip, u.udp, bytes(g)).pack(udp_checksum_on=u.udp.checksum != 0)


def _foreign(cfg: PipelineConfig, rng: random.Random, ref: bytes) -> bytes:
    """A frame that is not the stream's: ARP, runt, noise, GVCP, VLAN."""
    kind = rng.randrange(5)
    if kind == 0:
        return pk.arp()
    if kind == 1:
        return rng.randbytes(rng.randrange(1, 60))
    if kind == 2:
        return ref[:14] + rng.randbytes(rng.randrange(0, 300))
    if kind == 3:
        return pk.udp(cfg, rng.randbytes(rng.randrange(0, 40)), dst_port=pk.GVCP_PORT)
    return add_vlan_tag(ref, rng.randrange(1, 4095))


def mangle(cfg: PipelineConfig, pkts: list[bytes], rng: random.Random, rate: float) -> list[bytes]:
    """Random damage on one block's frames, each kind at about ``rate`` per frame."""
    out: list[bytes] = []
    for p in pkts:
        r = rng.random
        if r() < rate:
            continue  # dropped
        if r() < rate:
            f = bytearray(p)
            f[rng.randrange(len(f))] ^= rng.randrange(1, 256)  # corrupted anywhere
            p = bytes(f)
        if r() < rate / 2:
            f = bytearray(p)
            f[rng.randrange(min(len(f), 60))] = rng.randrange(256)  # a header byte
            p = bytes(f)
        if r() < rate / 2:
            p = p[: rng.randrange(1, len(p))]  # truncated
        if r() < rate / 2:
            p = _repid(p, rng)
        if r() < rate:
            out.append(_foreign(cfg, rng, p))
        out.append(p)
        if r() < rate / 2:
            out.append(p)  # duplicated
        if len(out) >= 2 and r() < rate:
            out[-1], out[-2] = out[-2], out[-1]  # reordered
    return out


def fuzz_groups(cfg: PipelineConfig, seed: int, n_frames: int) -> list[Group]:
    """Groups of a few mangled blocks until ``n_frames`` Ethernet frames are made."""
    rng = random.Random(seed)
    images = rx_dv.mosaics(cfg, len(rx_dv.IMAGES))
    names = list(FAULTS)
    groups: list[Group] = []
    made = 0
    bid = rng.randrange(1, 60000)
    while made < n_frames:
        gcfg = cfg.replace(rx_max_payload=rng.choice(MAX_PAYLOADS))
        events: list[rx_dv.Event] = []
        for _ in range(rng.randrange(2, 5)):
            payload = rng.choice(PAYLOADS)
            cam = GvspCamera(
                gcfg,
                payload_size=payload,
                udp_checksum=rng.random() < 0.8,
                first_block_id=bid,
                first_identification=rng.randrange(1 << 16),
            )
            bid = bid % 0xFFFF + 1
            pkts = cam.block(images[rng.randrange(len(images))])
            chosen = rng.sample(names, rng.choice([0, 0, 1, 1, 2, 3]))
            # A fault that needs more payload packets than this block has is left out.
            with contextlib.suppress(SiftqualError):
                pkts = apply_faults(chosen, pkts, np.random.default_rng(rng.randrange(1 << 30)))
            pkts = mangle(gcfg, pkts, rng, rng.choice([0.0, 0.003, 0.01, 0.03]))
            for p in pkts:
                gap = 0 if rng.random() < 0.95 else rng.randrange(1, 40)
                events.append(Frame(p, user=rng.random() < 0.004, gap=gap))
                if rng.random() < 0.004:
                    events.append(Eos(rng.randrange(0, 30)))
            made += len(pkts)
        if rng.random() < 0.3:
            events.append(Eos(rng.randrange(0, 5)))
        groups.append(Group(f"fuzz group {len(groups)} (seed {seed})", events, gcfg))
    return groups


@watchdog.test()
async def fuzz(dut) -> None:  # noqa: ANN001
    """REQ-RX-1..18 all at once: every counter and every frame equal the model's."""
    knobs = json.loads(os.environ.get(KNOBS_ENV) or "{}")
    seed, n_frames = int(knobs.get("seed", 1)), int(knobs.get("frames", 3000))
    cfg = rx_dv.config()
    bench = Bench(dut, cfg)
    await clock.start(dut, clock.PULSE, rx_dv.INPUTS)
    groups = fuzz_groups(cfg, seed, n_frames)
    await rx_dv.check_groups(bench, [*groups, Group("end of stream", [Eos()])])
    n = sum(len(g.events) for g in groups)
    dut._log.info(
        "fuzz seed %d: %d events, %d frames out, %d cycles, counters %s",
        seed,
        n,
        len(bench.frames),
        bench.cycle,
        bench.counters(),
    )


def test_gvsp_rx_fuzz() -> None:
    """REQ-RX-1..18: a few thousand Ethernet frames of mixed faults."""
    env = {KNOBS_ENV: json.dumps({"seed": 1, "frames": 3000})}
    build.run(rx_dv.TOP, rx_dv.SRCS, "test_gvsp_rx_fuzz", DV, rx_dv.PARAMS, extra_env=env)


@pytest.mark.slow
@pytest.mark.parametrize(("seed", "bufs"), [(2, 2), (3, 4)])
def test_gvsp_rx_fuzz_long(seed: int, bufs: int) -> None:
    """REQ-RX-1..18: more than ten thousand Ethernet frames per seed; the second
    with NumBufs = 4 (a 64 KiB ring)."""
    env = {KNOBS_ENV: json.dumps({"seed": seed, "frames": 12000})}
    params = {**rx_dv.PARAMS, "NumBufs": bufs} if bufs != 2 else rx_dv.PARAMS
    build.run(rx_dv.TOP, rx_dv.SRCS, "test_gvsp_rx_fuzz", DV, params, extra_env=env)
