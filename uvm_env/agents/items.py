"""Transactions of the agents: keypoint beats and frames, Ethernet frames, register accesses."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from pyuvm import uvm_sequence_item

from siftqual.model.match_core import Beat, Kind
from siftqual.net.packets import GvspHeader, UdpFrame


class KpBeatItem(uvm_sequence_item):
    """One accepted keypoint-stream beat (REQ-KPS-1), as the monitor saw it."""

    def __init__(self, name: str = "kp_beat", beat: Beat | None = None) -> None:
        super().__init__(name)
        self.beat = beat if beat is not None else Beat.eof()

    def __str__(self) -> str:
        b = self.beat
        if b.kind == Kind.SOF:
            return f"SOF fc={b.frame_count} bid={b.block_id} flags={b.flags}"
        return b.kind.name


class KpFrameItem(uvm_sequence_item):
    """A run of beats driven together: normally SOF, KP..., EOF; any list for
    malformed streams (REQ-KPS-2)."""

    def __init__(self, name: str = "kp_frame", beats: list[Beat] | None = None) -> None:
        super().__init__(name)
        self.beats: list[Beat] = list(beats or [])

    def __str__(self) -> str:
        kp = sum(b.kind == Kind.KP for b in self.beats)
        return f"{len(self.beats)} beats ({kp} KP)"


@dataclass(frozen=True)
class EthView:
    """Decoded view of an Ethernet frame: UDP parts and, when it parses, the GVSP header."""

    udp: UdpFrame | None
    gvsp: GvspHeader | None
    error: str = ""


class EthFrameItem(uvm_sequence_item):
    """An Ethernet frame (no preamble, no FCS) with its position in the run.

    ``frame_index``/``packet_index`` name the image frame and the packet within it
    when known (the predictor's expectations); the monitor numbers frames in order.
    """

    def __init__(
        self,
        name: str = "eth_frame",
        data: bytes = b"",
        index: int = 0,
        frame_index: int = -1,
        packet_index: int = -1,
    ) -> None:
        super().__init__(name)
        self.data = bytes(data)
        self.index = index
        self.frame_index = frame_index
        self.packet_index = packet_index

    @cached_property
    def view(self) -> EthView:
        """Ethernet/IPv4/UDP decode with siftqual.net; GVSP when the payload is long enough."""
        try:
            udp = UdpFrame.unpack(self.data)
        except ValueError as e:
            return EthView(None, None, str(e))
        try:
            gvsp = GvspHeader.unpack(udp.payload)
        except ValueError:
            gvsp = None
        return EthView(udp, gvsp)

    def __str__(self) -> str:
        return f"Ethernet frame {self.index} ({len(self.data)} bytes)"


class RegItem(uvm_sequence_item):
    """One register access (REQ-REG-1); a read's ``value`` is filled in by the driver."""

    def __init__(
        self, name: str = "reg", write: bool = False, addr: int = 0, value: int = 0
    ) -> None:
        super().__init__(name)
        self.write = write
        self.addr = addr
        self.value = value

    def __str__(self) -> str:
        op = "W" if self.write else "R"
        return f"{op} 0x{self.addr:02x} = 0x{self.value:08x}"
