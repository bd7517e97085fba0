"""Seeded fuzz of the front end's input: every error class mixed with random damage.

:func:`fuzz_ops` builds blocks of photographs and random mosaics at random payload
sizes (a frame in one packet to a frame in ~80), each with a random error class
of ``frontend_errors`` or the camera's faults now and then, and then damages the
packet list at random: a byte changed (in the headers mostly, anywhere sometimes),
a frame cut short or lengthened, packets dropped, repeated, swapped with the next
or moved further on, foreign traffic and runts inserted, the MAC's bad-frame flag,
and end-of-stream strobes between blocks.  Everything stays a sequence of valid
AXI-Stream frames; the model decides what each frame means (REQ-RX-1..17).
"""

from __future__ import annotations

from siftqual.camera.faults import FAULTS
from siftqual.ground.errors import SiftqualError
from siftqual.uvm_env.agents.frontend_items import EthOp, Ops

from . import frontend_packets as pk
from .frontend_errors import ERROR_CLASSES
from .frontend_stimulus import FrontendStimulus

#: Payload sizes the fuzz draws from (bytes per packet).
FUZZ_PAYLOADS = (100, 250, 500, 777, 1000, 1464, 3000, 8192)


def _damage(st: FrontendStimulus, ops: Ops, rate: float) -> Ops:
    """Random damage to each frame with probability ``rate`` (see the module doc)."""
    rng = st.rng
    out: Ops = []
    held: Ops = []  # frames moved further on
    for op in ops:
        p = op.data
        if op.kind != "frame" or rng.random() >= rate:
            out.append(op)
        else:
            what = int(rng.integers(0, 9))
            if what == 0:  # one byte changed: headers mostly
                f = bytearray(p)
                hi = 64 if rng.random() < 0.8 else len(f)
                f[int(rng.integers(0, min(hi, len(f))))] ^= int(rng.integers(1, 256))
                out.append(EthOp.frame(bytes(f), op.mac_error))
            elif what == 1:  # cut short (truncation of the Ethernet frame)
                out.append(EthOp.frame(p[: int(rng.integers(1, len(p)))], op.mac_error))
            elif what == 2:  # lengthened
                out.append(EthOp.frame(p + bytes(int(rng.integers(1, 80))), op.mac_error))
            elif what == 3:  # dropped
                pass
            elif what == 4:  # repeated
                out += [op, op]
            elif what == 5:  # moved on (reordering)
                held.append(op)
            elif what == 6:  # the MAC's bad-frame flag
                out.append(EthOp.frame(p, True))
            elif what == 7:  # foreign traffic before it
                foreign = [pk.arp(), pk.gvcp(st.cfg), pk.ipv6(p), pk.vlan_tagged(p, rng)]
                out += [EthOp.frame(foreign[int(rng.integers(0, 4))]), op]
            else:  # a runt before it
                out += [EthOp.frame(p[: int(rng.integers(1, 34))]), op]
        if held and rng.random() < 0.5:
            out.append(held.pop(0))
    return out + held


def _block(st: FrontendStimulus) -> Ops:
    """One block: an error class (30 %) or the camera's block with 0..2 faults."""
    rng = st.rng
    if rng.random() < 0.3:
        classes = sorted(ERROR_CLASSES)
        return ERROR_CLASSES[classes[int(rng.integers(0, len(classes)))]](st)
    payload = int(rng.choice(FUZZ_PAYLOADS))
    mosaic = st.noise() if rng.random() < 0.3 else None
    faults = [str(f) for f in rng.choice(sorted(FAULTS), int(rng.integers(0, 3)))]
    try:
        pkts = st.block(payload, mosaic, faults)
    except SiftqualError:  # a fault needs more payload packets than the block has
        pkts = st.block(payload, mosaic)
    return [EthOp.frame(p) for p in pkts]


def fuzz_ops(st: FrontendStimulus, packets: int, rate: float = 0.08) -> Ops:
    """At least ``packets`` frames of fuzzed blocks, then an end of stream."""
    rng = st.rng
    ops: Ops = []
    while sum(op.kind == "frame" for op in ops) < packets:
        ops += _damage(st, _block(st), rate)
        if rng.random() < 0.1:
            ops.append(EthOp.eos(int(rng.integers(0, 4))))
    return [*ops, EthOp.eos()]
