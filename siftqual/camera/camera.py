"""A GigE Vision camera that streams Bayer mosaics as GVSP (dut/SPEC.md REQ-CAM-3).

Each image is one block: a leader (packet_id 0), payload packets 1..N of
``payload_size`` bytes (the last shorter) and a trailer (packet_id N+1),
each a well-formed Ethernet II / IPv4 / UDP frame.  Faults (REQ-CAM-4) are
applied to a block's packet list before the packets are put on the wire
time line, so the line-rate schedule always describes the packets actually
sent.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig
from siftqual.net.packets import (
    ETH_MIN_FRAME,
    GvspImageLeader,
    GvspImageTrailer,
    build_udp_frame,
    gvsp_leader,
    gvsp_payload,
    gvsp_trailer,
)

from .faults import apply_faults

CAMERA_MAC = bytes.fromhex("020000000010")
CAMERA_IP = bytes([192, 0, 2, 10])
CAMERA_PORT = 50000
DUT_MAC = bytes.fromhex("020000000001")
DUT_IP = bytes([192, 0, 2, 1])
#: Leader timestamp step and frame start spacing: 24 frames per second, in ns.
FRAME_INTERVAL_NS = 41_666_667
#: Preamble + SFD (8), FCS (4) and inter-frame gap (12) around every frame.
WIRE_OVERHEAD_BYTES = 24
#: Largest payload_size whose datagram fits a 16-bit IPv4 total length.
MAX_PAYLOAD_SIZE = 0xFFFF - 20 - 8 - 8


def wire_time_ns(frame_len: int, bits_per_second: int = 10**9) -> int:
    """Time one Ethernet frame (no FCS in ``frame_len``) occupies the wire.

    Rounded up to whole ns (exact at 1 Gb/s: 8 ns per byte).
    """
    bits = 8 * (max(frame_len, ETH_MIN_FRAME) + WIRE_OVERHEAD_BYTES)
    return -(-bits * 10**9 // bits_per_second)


def line_rate_schedule(
    blocks: Sequence[Sequence[bytes]],
    first_frame_index: int = 0,
    frame_interval_ns: int = FRAME_INTERVAL_NS,
    bits_per_second: int = 10**9,
) -> list[int]:
    """Send times (ns) of every packet of ``blocks``, flattened.

    Block ``k`` starts at ``(first_frame_index + k) * frame_interval_ns``,
    or when the previous packet has left the wire if that is later; each
    further packet follows the previous one back to back at line rate.
    """
    times: list[int] = []
    t_free = 0
    for k, block in enumerate(blocks):
        t = max((first_frame_index + k) * frame_interval_ns, t_free)
        for frame in block:
            times.append(t)
            t += wire_time_ns(len(frame), bits_per_second)
        t_free = t
    return times


class GvspCamera:
    """Turns ``(H, W)`` uint8 BayerRG8 mosaics into GVSP Ethernet frames.

    State carried across images, as in a real camera: the frame index (for
    the leader timestamp), the block id (from 1, skipping 0 on wrap) and the
    IPv4 identification (incremented per packet).
    """

    def __init__(
        self,
        cfg: PipelineConfig,
        payload_size: int = 1464,
        *,
        src_mac: bytes = CAMERA_MAC,
        src_ip: bytes = CAMERA_IP,
        src_port: int = CAMERA_PORT,
        dst_mac: bytes = DUT_MAC,
        dst_ip: bytes = DUT_IP,
        dst_port: int | None = None,
        udp_checksum: bool = True,
        frame_interval_ns: int = FRAME_INTERVAL_NS,
        first_block_id: int = 1,
        first_identification: int = 0,
    ) -> None:
        if not 1 <= payload_size <= MAX_PAYLOAD_SIZE:
            raise SiftqualError(
                f"GVSP payload size {payload_size} out of range 1..{MAX_PAYLOAD_SIZE}"
            )
        if not 1 <= first_block_id <= 0xFFFF:
            raise ValueError("block_id must be 1..65535")
        self.cfg = cfg
        self.payload_size = payload_size
        self.src_mac, self.src_ip, self.src_port = src_mac, src_ip, src_port
        self.dst_mac, self.dst_ip = dst_mac, dst_ip
        self.dst_port = cfg.rx_udp_port if dst_port is None else dst_port
        self.udp_checksum = udp_checksum
        self.frame_interval_ns = frame_interval_ns
        self.frame_index = 0
        self.block_id = first_block_id
        self.identification = first_identification & 0xFFFF

    @property
    def packets_per_block(self) -> int:
        """Payload packets N of one block."""
        return -(-self.cfg.width * self.cfg.height // self.payload_size)

    def _udp(self, payload: bytes) -> bytes:
        frame = build_udp_frame(
            dst_mac=self.dst_mac,
            src_mac=self.src_mac,
            src_ip=self.src_ip,
            dst_ip=self.dst_ip,
            src_port=self.src_port,
            dst_port=self.dst_port,
            payload=payload,
            identification=self.identification,
            udp_checksum_on=self.udp_checksum,
        )
        self.identification = (self.identification + 1) & 0xFFFF
        return frame

    def block(self, mosaic: np.ndarray) -> list[bytes]:
        """The Ethernet frames of one image: leader, payload 1..N, trailer."""
        m = np.asarray(mosaic)
        shape = (self.cfg.height, self.cfg.width)
        if m.shape != shape or m.dtype != np.uint8:
            raise ValueError(f"mosaic must be {shape} uint8, got {m.shape} {m.dtype}")
        data = np.ascontiguousarray(m).tobytes()
        bid = self.block_id
        leader = GvspImageLeader(
            timestamp=self.frame_index * self.frame_interval_ns,
            size_x=self.cfg.width,
            size_y=self.cfg.height,
        )
        frames = [self._udp(gvsp_leader(bid, leader))]
        p = self.payload_size
        n = self.packets_per_block
        for i in range(1, n + 1):
            frames.append(self._udp(gvsp_payload(bid, i, data[(i - 1) * p : i * p])))
        trailer = GvspImageTrailer(size_y=self.cfg.height)
        frames.append(self._udp(gvsp_trailer(bid, n + 1, trailer)))
        self.frame_index += 1
        self.block_id = self.block_id % 0xFFFF + 1
        return frames

    def stream(
        self,
        mosaics: Iterable[np.ndarray],
        faults: Mapping[int, Sequence[str]] | None = None,
        seed: int = 0,
    ) -> tuple[list[bytes], list[float]]:
        """Ethernet frames and their send times (seconds) for a sequence of images.

        ``faults`` maps an image index (0-based, within this call) to the
        names of the REQ-CAM-4 faults applied to its block, in order
        (see :mod:`siftqual.camera.faults`); the choices they make
        are drawn from a generator seeded by ``(seed, image index)``.
        """
        first = self.frame_index
        blocks: list[list[bytes]] = []
        for k, mosaic in enumerate(mosaics):
            pkts = self.block(mosaic)
            names = (faults or {}).get(k, ())
            if names:
                pkts = apply_faults(names, pkts, np.random.default_rng([seed, k]))
            blocks.append(pkts)
        times = line_rate_schedule(blocks, first, self.frame_interval_ns)
        frames = [f for b in blocks for f in b]
        return frames, [t / 1e9 for t in times]
