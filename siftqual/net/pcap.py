"""Capture files: read classic pcap or pcapng, write classic pcap.

dpkt does the file I/O.  Its readers silently return a short last packet
when a file is cut off, skip pcapng blocks they do not know, and look only
at the first interface's link type; a qualification run must not
lose or mangle packets without saying so, so every read goes through a
guard that turns those cases into a :class:`SiftqualError`.
"""

from __future__ import annotations

import os
import struct
from collections.abc import Sequence
from decimal import Decimal
from typing import BinaryIO

import dpkt

from siftqual.ground.errors import SiftqualError

LINKTYPE_ETHERNET = 1
#: Large enough for any jumbo frame the receiver accepts.
SNAPLEN = 65535

_PCAP_MAGICS = {
    b"\xa1\xb2\xc3\xd4",
    b"\xd4\xc3\xb2\xa1",
    b"\xa1\xb2\x3c\x4d",
    b"\x4d\x3c\xb2\xa1",
}
_PCAPNG_MAGIC = b"\x0a\x0d\x0d\x0a"
_NG_LE_BOM = b"\x4d\x3c\x2b\x1a"
_NG_IDB, _NG_SPB, _NG_EPB, _NG_SHB = 1, 3, 6, 0x0A0D0D0A


class _CaptureError(Exception):
    """Raised inside the guard; converted to SiftqualError with the path."""


class _ReadGuard:
    """A file wrapper for dpkt's readers that refuses short and negative reads.

    Both readers alternate a fixed-size record (block) header read and a
    body read after ``first_header`` initial reads; only a header read may
    come back empty, at the clean end of the file.
    """

    def __init__(self, f: BinaryIO, first_header: int) -> None:
        self._f = f
        self._first = first_header
        self._reads = 0
        self.records = 0

    def _is_header(self, index: int) -> bool:
        return index >= self._first and (index - self._first) % 2 == 0

    def read(self, size: int = -1) -> bytes:
        index = self._reads
        self._reads += 1
        if size is None or size < 0:
            raise _CaptureError(f"corrupt record length near record {self.records}")
        data = self._f.read(size)
        header = self._is_header(index)
        if len(data) < size and not (header and not data):
            raise _CaptureError(f"truncated (file ends inside record {self.records})")
        if header and data:
            self.records += 1
        self.inspect(index, header, data)
        return data

    def inspect(self, index: int, header: bool, data: bytes) -> None:
        """Hook for format-specific checks; called after every read."""


class _PcapngGuard(_ReadGuard):
    """Also rejects what dpkt's pcapng reader would silently drop."""

    def __init__(self, f: BinaryIO) -> None:
        super().__init__(f, first_header=2)
        self._end = "<"
        self._block: tuple[int, int] = (0, 0)
        self.linktypes: list[int] = []

    def inspect(self, index: int, header: bool, data: bytes) -> None:
        if index == 0 and len(data) >= 12:
            self._end = "<" if data[8:12] == _NG_LE_BOM else ">"
            return
        if index < self._first or not data:
            return
        if header:
            self._block = struct.unpack(self._end + "II", data)
            return
        btype, blen = self._block
        if btype == _NG_SHB:
            raise _CaptureError("more than one pcapng section is not supported")
        if btype == _NG_SPB:
            raise _CaptureError("pcapng simple packet blocks are not supported")
        if btype == _NG_IDB and len(data) >= 2:
            self.linktypes.append(struct.unpack(self._end + "H", data[:2])[0])
        elif btype == _NG_EPB and len(data) >= 20:
            iface, _, _, caplen = struct.unpack(self._end + "IIII", data[:16])
            if iface >= len(self.linktypes):
                raise _CaptureError(f"packet on undeclared interface {iface}")
            if self.linktypes[iface] != LINKTYPE_ETHERNET:
                raise _CaptureError(
                    f"interface {iface} has link type {self.linktypes[iface]}, "
                    f"only LINKTYPE_ETHERNET ({LINKTYPE_ETHERNET}) is supported"
                )
            if caplen > blen - 32:
                raise _CaptureError(f"corrupt enhanced packet block {self.records}")


def read_frames(path: str | os.PathLike[str]) -> list[tuple[float, bytes]]:
    """All Ethernet frames of a capture as ``(timestamp_seconds, frame)``.

    Accepts classic pcap (either byte order, micro- or nanosecond
    timestamps) and pcapng, with LINKTYPE_ETHERNET only.  A missing,
    unreadable, truncated or corrupt file, or any other link type, raises
    :class:`SiftqualError` with a one-line message.
    """
    name = os.fspath(path)
    try:
        with open(name, "rb") as f:
            magic = f.read(4)
            f.seek(0)
            if magic == _PCAPNG_MAGIC:
                guard: _ReadGuard = _PcapngGuard(f)
                reader = dpkt.pcapng.Reader(guard)
            elif magic in _PCAP_MAGICS:
                guard = _ReadGuard(f, first_header=1)
                reader = dpkt.pcap.Reader(guard)
            else:
                raise _CaptureError("not a pcap or pcapng file")
            if reader.datalink() != LINKTYPE_ETHERNET:
                raise _CaptureError(
                    f"link type {reader.datalink()} is not supported, only "
                    f"LINKTYPE_ETHERNET ({LINKTYPE_ETHERNET})"
                )
            return [(float(ts), bytes(buf)) for ts, buf in reader]
    except FileNotFoundError:
        raise SiftqualError(f"{name}: no such capture file") from None
    except IsADirectoryError:
        raise SiftqualError(f"{name}: is a directory, not a capture file") from None
    except OSError as exc:
        raise SiftqualError(f"{name}: cannot read: {exc.strerror or exc}") from None
    except _CaptureError as exc:
        raise SiftqualError(f"{name}: {exc}") from None
    except (dpkt.Error, ValueError, struct.error, MemoryError, OverflowError) as exc:
        raise SiftqualError(f"{name}: corrupt capture file ({type(exc).__name__})") from None


def write_frames(
    path: str | os.PathLike[str], frames: Sequence[bytes], timestamps: Sequence[float]
) -> None:
    """Write a classic pcap: LINKTYPE_ETHERNET, microsecond timestamps.

    Timestamps are seconds, rounded to the nearest microsecond.
    """
    if len(frames) != len(timestamps):
        raise ValueError(f"{len(frames)} frames but {len(timestamps)} timestamps")
    name = os.fspath(path)
    try:
        with open(name, "wb") as f:
            writer = dpkt.pcap.Writer(f, snaplen=SNAPLEN, linktype=LINKTYPE_ETHERNET)
            for frame, ts in zip(frames, timestamps, strict=True):
                # An exact decimal keeps dpkt's "ts % 1 * 1e6" from rounding
                # up to a microsecond field of 1000000.
                us = round(float(ts) * 1_000_000)
                writer.writepkt_time(bytes(frame), Decimal(us) / 1_000_000)
    except OSError as exc:
        raise SiftqualError(f"{name}: cannot write: {exc.strerror or exc}") from None
