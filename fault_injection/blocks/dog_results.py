"""What the pyramid's harness (harness/fi_dog_tb.cpp) writes: its golden file and result lines.

The pyramid's outputs are 24 layer streams: stream s = 6k + i carries
G[k][i] and, for i >= 1, D[k][i-1] (REQ-DOG-1..5), and the err_sof_o pulse
that abandons a frame.  The golden file (SQFIDG01) holds the run's cycles,
state hash, RAM access trace, checkpoints, err_sof_o pulses and the cycles of
every input frame's first and last pixel; its layer frames (dog_tb.cpp's
format) lie beside it as ``.frames``.  A result line reports each (frame,
stream) that differs (:class:`LayerDiff`); for the complete frames whose DoG
differs the harness leaves their values in ``dd-<id>.bin`` in the work folder.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from siftqual.fault_injection.plugin import StatuslessRaw
from siftqual.fault_injection.simulator import ACCESS
from siftqual.ground.errors import SiftqualError

#: Layer streams: stream s = 6k + i carries G[k][i] and, for i >= 1, D[k][i-1].
N_OCTAVES, N_GAUSS = 4, 6
N_STREAMS = N_OCTAVES * N_GAUSS
_HEADER = 12
#: u64 fields of a checkpoint: cycle, hash, hash without the RAMs, err_sof_o
#: pulses so far, then the beats of each of the 24 streams so far.
CHECKPOINT_FIELDS = 4 + N_STREAMS


@dataclass
class DogGolden:
    """The fault-free run of a pyramid workload (what Python needs of it)."""

    cycles: int
    final_hash: int
    interval: int
    #: every RAM access: key = posedge << 1 | is_write; site = the slot's site
    #: index for a write, the site index of the ring's first slot for a read
    #: (the slots of a ring share the read port)
    accesses: np.ndarray
    checkpoints: np.ndarray  #: (n, CHECKPOINT_FIELDS) u64
    errs: list[int]  #: cycles err_sof_o was high
    sofs: list[int]  #: cycle of every input frame's first pixel
    lasts: list[int]  #: and of its last
    frames_file: Path | None = None  #: the layer frames, dog_tb.cpp's format

    @classmethod
    def read(cls, path: Path, frames_file: Path | None = None) -> DogGolden:
        data = path.read_bytes()
        if data[:8] != b"SQFIDG01":
            raise SiftqualError(f"{path}: not a pyramid golden file")
        hdr = struct.unpack_from(f"<{_HEADER}Q", data, 8)
        cycles, fhash, interval, _, n_acc, n_cp, n_err, n_sof = hdr[:8]
        i = 8 + 8 * _HEADER
        acc = np.frombuffer(data, ACCESS, n_acc, i)
        i += 16 * n_acc
        cps = np.frombuffer(data, "<u8", CHECKPOINT_FIELDS * n_cp, i).reshape(-1, CHECKPOINT_FIELDS)
        i += 8 * CHECKPOINT_FIELDS * n_cp
        errs = np.frombuffer(data, "<u8", n_err, i).tolist()
        i += 8 * n_err
        sofs = np.frombuffer(data, "<u8", n_sof, i).tolist()
        i += 8 * n_sof
        lasts = np.frombuffer(data, "<u8", n_sof, i).tolist()
        return cls(cycles, fhash, interval, acc, cps, errs, sofs, lasts, frames_file)


@dataclass(frozen=True)
class LayerDiff:
    """One layer stream's frame of a faulty run against the golden run's."""

    frame: int  #: the golden frame's index (its time slot)
    stream: int  #: 6k + i: G[k][i], with D[k][i-1] for i >= 1
    lost: int = 0  #: the golden frame has no partner
    extra: int = 0  #: frames beyond the first in its slot
    cut: int = 0  #: its partner is shorter than W_k*H_k
    order: int = 0  #: values out of raster order in the slot (dropped)
    gauss: int = 0  #: differing G values (a missing one counts)
    dog: int = 0  #: differing D values

    @property
    def octave(self) -> int:
        return self.stream // N_GAUSS

    @property
    def layer(self) -> int:
        return self.stream % N_GAUSS

    @property
    def structural(self) -> bool:
        """The frame is not a complete frame in raster order."""
        return bool(self.lost or self.extra or self.cut or self.order)

    @classmethod
    def parse(cls, text: str) -> LayerDiff:
        return cls(*(int(x) for x in text.split(".")))


@dataclass(frozen=True)
class DogRaw(StatuslessRaw):
    """What fi_dog_tb.cpp reports of one injection (dog_judge.py judges); ``out_eq``:
    every layer frame and err_sof_o pulse equals the golden run's."""

    marks: int = 0  #: input frames err_sof_o marked abandoned (bit j), beyond the golden's
    err_missing: int = 0  #: golden err_sof_o pulses the run lacks
    diffs: tuple[LayerDiff, ...] = ()
    #: DoG values of the complete frames whose D differs: (frame, k, i) -> D[k][i-1]
    dog: dict[tuple[int, int, int], np.ndarray] = field(default_factory=dict, compare=False)

    @classmethod
    def parse(cls, line: str) -> DogRaw:
        fid, status, cycles, f = cls.split(line, "pyramid", 7)
        if not f:
            return cls(fid, status, cycles)
        v = [int(x) for x in f[:6]]
        diffs = () if f[6] == "-" else tuple(LayerDiff.parse(x) for x in f[6].split(","))
        return cls(fid, status, cycles, v[0] == 1, v[1] == 1, v[2] == 1, v[3], v[4], diffs)


def read_dog_file(path: Path) -> dict[tuple[int, int, int], np.ndarray]:
    """The harness's DoG difference file: (frame, k, i) -> D[k][i-1] values."""
    data = path.read_bytes()
    out: dict[tuple[int, int, int], np.ndarray] = {}
    i = 0
    while i < len(data):
        j, k, layer, _, n = struct.unpack_from("<BBBBI", data, i)
        i += 8
        out[(j, k, layer)] = np.frombuffer(data, "<i2", n, i).astype(np.int16)
        i += 2 * n
    return out


def read_beats(path: Path) -> list[tuple[np.ndarray, np.ndarray]]:
    """Every layer stream of a golden file, as fi_dog_tb.cpp delivered it: per stream s
    (6k + i) its beats (u64: G 12 bits, D 13, row 11, column 11 from bit 0) and the
    cycle of each.  The keypoint core's campaign drives them into sift_core."""
    data = path.read_bytes()
    if data[:8] != b"SQFIDG01":
        raise SiftqualError(f"{path}: not a pyramid golden file")
    hdr = struct.unpack_from(f"<{_HEADER}Q", data, 8)
    n_acc, n_cp, n_err, n_sof, streams = hdr[4], hdr[5], hdr[6], hdr[7], hdr[8]
    i = 8 + 8 * _HEADER + 16 * n_acc + 8 * CHECKPOINT_FIELDS * n_cp + 8 * (n_err + 2 * n_sof)
    out = []
    for _ in range(streams):
        (n,) = struct.unpack_from("<Q", data, i)
        beats = np.frombuffer(data, "<u8", n, i + 8)
        when = np.frombuffer(data, "<u4", n, i + 8 + 8 * n)
        out.append((beats, when))
        i += 8 + 12 * n
    return out
