"""gvsp_rx on Verilator: every error class of dut/SPEC.md section 2 against the model.

Each group of events is run and then every frame so far and every counter
must equal the model's run of the same events (rx_dv.check_groups), so a
difference names the case that made it.  The camera's fault injectors
(siftqual/camera/faults.py) give one fault per block, alone and mixed, each
followed by a clean block that must come out bit-exact; rx_pkts makes the
cases they do not.
"""

from __future__ import annotations

import dataclasses
import random
from pathlib import Path

import pytest

from siftqual.camera.faults import FAULTS
from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.rx.dv import rx_dv
from siftqual.dut.rx.dv import rx_pkts as pk
from siftqual.dut.rx.dv.rx_dv import Bench, Eos, Frame, Group
from siftqual.net.packets import (
    ETHERTYPE_VLAN,
    IP_FLAG_MF,
    PIXEL_FORMAT_MONO8,
    UdpFrame,
    add_vlan_tag,
)

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
CFG = rx_dv.config()


async def start(dut) -> Bench:  # noqa: ANN001
    """Clock, reset, configuration; the bench."""
    bench = Bench(dut, CFG)
    await clock.start(dut, clock.PULSE, rx_dv.INPUTS)
    return bench


def block(payload: int, bid: int, image: int = 0, **camera: object) -> list[bytes]:
    """One clean block of a real image."""
    cfg = camera.pop("cfg", CFG)
    assert isinstance(cfg, type(CFG))
    img = rx_dv.mosaics(cfg, 1, image)
    return rx_dv.blocks(cfg, payload, img, first_block_id=bid, **camera)[0]


@watchdog.test()
async def each_fault_alone(dut) -> None:  # noqa: ANN001
    """REQ-RX-1..14 via REQ-CAM-4: every fault of faults.py alone in a block of 6
    payload packets, then a clean block that must be bit-exact."""
    bench = await start(dut)
    groups = []
    images = rx_dv.mosaics(CFG, 2)
    for n, name in enumerate(FAULTS):
        bl = rx_dv.blocks(CFG, 1464, images, {0: [name]}, seed=n, first_block_id=2 * n + 1)
        groups.append(Group(name, rx_dv.frames(bl[0]) + rx_dv.frames(bl[1])))
    groups.append(Group("end of stream", [Eos()]))
    await rx_dv.check_groups(bench, groups)


@watchdog.test()
async def mixed_faults(dut) -> None:  # noqa: ANN001
    """REQ-RX-1..14: several faults per block (payload 512, 16 packets per block)."""
    bench = await start(dut)
    mixes = [
        ["packet_id_gap", "oversize"],
        ["bad_udp_checksum", "packet_id_dup", "arp"],
        ["missing_trailer"],
        ["truncated", "not_gvsp", "wrong_port"],
        ["bad_leader_size"],
        ["bad_ip_checksum", "bad_length", "not_udp_ipv4", "missing_trailer"],
        ["no_leader"],
        ["packet_id_dup", "packet_id_dup", "packet_id_gap", "truncated"],
        [],
    ]
    faults = dict(enumerate(mixes))
    bl = rx_dv.blocks(CFG, 512, rx_dv.mosaics(CFG, len(mixes)), faults, seed=7)
    groups = [
        Group("+".join(m) or "clean", rx_dv.frames(b)) for m, b in zip(mixes, bl, strict=True)
    ]
    await rx_dv.check_groups(bench, [*groups, Group("end of stream", [Eos()])])


def block_cases() -> list[Group]:
    """REQ-RX-7..13: the block state machine's cases on whole blocks (4 packets each)."""
    b = [block(2048, 100 + k, k) for k in range(8)]
    g = []
    g.append(Group("packet 1 lost (P from packet 2)", rx_dv.frames([b[0][0], *b[0][2:]])))
    g.append(Group("duplicate leader", rx_dv.frames([b[1][0], b[1][0], *b[1][1:]])))
    # A leader of another block inside an open block closes it (REQ-RX-7.2);
    # the rest of the first block then finds no leader (REQ-RX-8).
    g.append(Group("leader while open", rx_dv.frames([*b[2][:3], *b[3], *b[2][3:]])))
    g.append(Group("payload before a leader", rx_dv.frames([b[4][2], b[4][5], *b[4]])))
    g.append(Group("reordered", rx_dv.frames([*b[5][:2], b[5][3], b[5][2], *b[5][4:]])))
    # A packet_id far beyond the frame: o >= W*H, fill to the end, oversize.
    far = pk.udp(CFG, pk.payload(106, 0xFFFFFF, b"\x55" * 100))
    g.append(Group("packet_id 2^24-1", rx_dv.frames([*b[6][:2], far, *b[6][2:]])))
    # An inner packet shorter than P: the next one's slot leaves a hole that
    # is filled without any packet_id gap (REQ-RX-11's own MISSING_DATA).
    short = pk.udp(CFG, pk.payload(107, 2, pk.data_of(b[7][2])[:1000]))
    g.append(Group("short inner packet", rx_dv.frames([*b[7][:2], short, *b[7][3:]])))
    # A trailer of another block, then a payload packet of it: no leader.
    other = pk.udp(CFG, pk.trailer(CFG, 999, 5))
    g.append(Group("foreign trailer", rx_dv.frames([*b[7][:2], other, *b[7][2:], other])))
    return g


def jumbo_cases() -> list[Group]:
    """REQ-RX-2, 5, 9, 11: payloads longer than the 16 KiB buffer."""
    rng = random.Random(5)
    g = []
    small = CFG.replace(rx_max_payload=3000)
    bl = block(3000, 200, 1, cfg=small)
    big = pk.udp(small, pk.payload(200, 1, pk.data_of(bl[1]) + rng.randbytes(17000)))
    g.append(Group("20000-byte packet 1, P 3000", rx_dv.frames([bl[0], big, *bl[2:]]), small))
    top = CFG.replace(rx_max_payload=16383)
    bl = block(9000, 201, 2, cfg=top)
    huge = pk.udp(top, pk.payload(201, 1, pk.data_of(bl[1]) + rng.randbytes(65000 - 8192)))
    g.append(Group("65000-byte packet, P 16383", rx_dv.frames([bl[0], huge, *bl[1:]]), top))
    # A flipped byte far beyond the buffer still fails the UDP checksum.
    bad = bytearray(huge)
    bad[50 + 40000] ^= 0x10
    g.append(Group("checksum error at byte 40000", rx_dv.frames([bl[0], bytes(bad), *bl[1:]])))
    return g


def with_options(frame: bytes, options: bytes) -> bytes:
    """The frame rebuilt with IPv4 options (IHL > 5), checksums valid."""
    u = UdpFrame.unpack(frame)
    ip = dataclasses.replace(u.ip, ihl=5 + len(options) // 4, options=options)
    return dataclasses.replace(u, ip=ip, pad=b"").pack(udp_checksum_on=u.udp.checksum != 0)


def ip_cases() -> list[Group]:
    """REQ-RX-1, 2, 4, 5: IPv4 options, UDP checksum 0, padding, bytes after UDP."""
    g = []
    opts = bytes([0x94, 0x04, 0x00, 0x00, 0x01, 0x01, 0x01, 0x00])  # router alert, NOPs, EOL
    bl = [with_options(p, opts) for p in block(2048, 300, 3)]
    bad = bytearray(bl[2])
    bad[14 + 21] ^= 0x01  # inside the options: only the IPv4 header checksum sees it
    g.append(Group("IPv4 options, one corrupted", rx_dv.frames([*bl[:2], bytes(bad), *bl[3:]])))
    bl = [with_options(p, bytes(40)) for p in block(2048, 301, 4)]  # IHL 15
    g.append(Group("IHL 15", rx_dv.frames(bl)))
    bl = block(2048, 302, 5, udp_checksum=False)
    flip = bytearray(bl[2])
    flip[50 + 77] ^= 0xFF  # no UDP checksum: the corruption is delivered (REQ-RX-5)
    g.append(Group("UDP checksum 0", rx_dv.frames([*bl[:2], bytes(flip), *bl[3:]])))
    bl = block(2048, 303, 0)
    padded = [p + bytes(range(1, 24)) for p in bl]  # Ethernet padding after total_length
    # IPv4 payload bytes after the UDP datagram: total_length covers them, UDP length not.
    inner = bytearray(bl[3] + b"\xaa" * 11)
    inner[16:18] = pk.u16(int.from_bytes(inner[16:18], "big") + 11)
    padded[3] = pk.fix_ip_checksum(bytes(inner))
    g.append(Group("padding and bytes after UDP", rx_dv.frames(padded)))
    return g


def foreign_cases() -> list[Group]:
    """REQ-RX-1, 3, 16: foreign traffic, MAC bad frames and runts inside a block."""
    bl = block(2048, 400, 1)
    ref = bl[2]
    foreign = [
        pk.arp(),
        add_vlan_tag(ref, 7),
        pk.ethertype(ref, 0x86DD),
        pk.ethertype(ref, ETHERTYPE_VLAN),
        pk.udp(CFG, b"\x42\x01\x00\x80\x00\x00\x00\x01", dst_port=pk.GVCP_PORT),
        pk.udp(CFG, pk.payload(400, 2, b"x" * 64), protocol=6),
        pk.udp(CFG, pk.payload(400, 2, b"x" * 64), flags_fragment=IP_FLAG_MF),
        pk.udp(CFG, pk.payload(400, 2, b"x" * 64), flags_fragment=0x0001),
        pk.poke(ref, 14, b"\x65"),  # IP version 6
        pk.poke(ref, 14, b"\x44"),  # IHL 4
    ]
    runts = [b"\x01", bytes(13), ref[:14], ref[:33], ref[:34], ref[:41]]
    ev: list[rx_dv.Event] = [Frame(p) for p in bl[:2]]
    ev += [Frame(f) for f in foreign]
    ev += [Frame(r) for r in runts]
    ev += [Frame(b"\x00") for _ in range(20)]  # back to back, one byte each
    ev += [Frame(ref, user=True), Frame(b"\x00", user=True), Frame(bl[2])]
    ev += [Frame(p) for p in bl[3:]]
    g = [Group("foreign traffic, runts, MAC errors", ev)]
    nxt = block(2048, 401, 2)
    g.append(Group("MAC error on a leader", [Frame(nxt[0], user=True), *rx_dv.frames(nxt[1:])]))
    return g


def header_cases() -> list[Group]:
    """REQ-RX-2, 6, 7: every length and GVSP header variant, and each leader field."""
    bl = block(2048, 500, 3)
    ref = bl[2]
    tl = int.from_bytes(ref[16:18], "big")
    ul = int.from_bytes(ref[38:40], "big")
    lengths = [
        pk.poke(ref, 16, pk.u16(27)),  # total_length < 4*IHL + 8
        pk.poke(ref, 16, pk.u16(tl + 1)),  # longer than the frame
        ref[:-1],  # the frame cut by one byte
        pk.poke(ref, 38, pk.u16(7)),  # UDP length < 8
        pk.poke(ref, 38, pk.u16(tl - 20 + 1)),  # UDP length > total - 4*IHL
        pk.poke(ref, 38, pk.u16(ul - 1), fix_ip=False),  # shorter UDP: the checksum fails
    ]
    z = bytes(8)
    gvsp = [
        pk.udp(CFG, b"\x00" * 7),  # shorter than a GVSP header
        pk.udp(CFG, pk.leader(CFG, 500, status=0x8001)),
        pk.udp(CFG, pk.gvsp(0, 500, 0x83, 3, z)),  # EI
        pk.udp(CFG, pk.gvsp(0, 500, 0x00, 3, z)),
        pk.udp(CFG, pk.gvsp(0, 500, 0x04, 3, z)),
        pk.udp(CFG, pk.gvsp(0, 500, 0x7F, 3, z)),
        pk.udp(CFG, pk.gvsp(0, 500, 0x01, 1, pk.leader(CFG, 500)[8:])),  # leader, pid 1
        pk.udp(CFG, pk.leader(CFG, 500)[:43]),  # leader with 35 bytes
        pk.udp(CFG, pk.trailer(CFG, 500, 5)[:15]),  # trailer with 7 bytes
        pk.udp(CFG, pk.gvsp(0, 500, 0x03, 0, b"y" * 50)),  # payload, pid 0
        pk.udp(CFG, pk.gvsp(0, 500, 0x03, 3, b"")),  # payload without data
    ]
    g = [Group("length and GVSP variants", rx_dv.frames([*bl[:2], *lengths, *gvsp, *bl[2:]]))]
    wrong = {
        "payload_type": 2,
        "pixel_format": PIXEL_FORMAT_MONO8,
        "size_x": CFG.width + 1,
        "size_y": CFG.height - 1,
        "offset_x": 1,
        "offset_y": 0x100,
        "padding_x": 0x8000,
        "padding_y": 1,
    }
    ev: list[rx_dv.Event] = []
    for k, (name, v) in enumerate(wrong.items()):
        bid = 510 + k
        ev += rx_dv.frames([pk.udp(CFG, pk.leader(CFG, bid, **{name: v}))])
        ev += rx_dv.frames([pk.udp(CFG, pk.payload(bid, 1, b"z" * 500))])
    # The fields REQ-RX-7 leaves unchecked: the first u16 and the timestamp.
    lax = pk.udp(CFG, pk.leader(CFG, 520, reserved=0xFFFF, timestamp=(1 << 64) - 1))
    ev += rx_dv.frames([lax, pk.udp(CFG, pk.payload(520, 1, b"w" * 500))])
    g.append(Group("each leader field wrong, then the unchecked ones", ev))
    return g


def config_cases() -> list[Group]:
    """REQ-SYS-3: rx_udp_port and rx_max_payload sampled per frame."""
    cfg = CFG.replace(rx_udp_port=0xBEEF, rx_max_payload=1000)
    bl = block(2048, 600, 4, cfg=cfg)
    old = block(2048, 601, 5)  # still to the old port: wrong port now
    ev = rx_dv.frames([*bl[:3], *old[:2], *bl[3:]])
    return [Group("port 0xBEEF, max payload 1000", ev, cfg), Group("back", [Eos()], CFG)]


@watchdog.test()
async def special_cases(dut) -> None:  # noqa: ANN001
    """REQ-RX-1..16 corner cases, each group checked against the model."""
    bench = await start(dut)
    groups = [
        *block_cases(),
        *jumbo_cases(),
        *ip_cases(),
        *foreign_cases(),
        *header_cases(),
        *config_cases(),
        Group("end of stream", [Eos()]),
    ]
    await rx_dv.check_groups(bench, groups)


def test_gvsp_rx_faults() -> None:
    """REQ-RX-1..16 error classes at 128 x 64."""
    build.run(rx_dv.TOP, rx_dv.SRCS, "test_gvsp_rx_faults", DV, rx_dv.PARAMS)
