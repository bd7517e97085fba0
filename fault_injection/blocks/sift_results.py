"""What the keypoint core's harness (harness/fi_sift_tb.cpp) reads and writes.

Its stimulus (SQFISK01) is the RTL pyramid's 24 layer streams, cycle by
cycle, as the pyramid's own harness delivered them in its golden run of the
workload's grey frames (:func:`layer_stimulus`).  Its golden file (SQFISG01)
holds the run's cycles, state hash, RAM access trace and checkpoints, every
output beat of the keypoint stream (kind, 1800-bit data, score, cycle) with
the status counters at that cycle, and the final counters.  A result line
says whether the run's beats and counters equal the golden run's; where
they do not, the run's own beats lie in ``kp-<id>.bin`` in the work folder.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from siftqual.fault_injection.plugin import StatuslessRaw
from siftqual.fault_injection.simulator import ACCESS
from siftqual.ground.errors import SiftqualError

#: One output beat as the harness stores it: the cycle, kind, score, the 1800-bit
#: data (57 words, bit 0 first) and the counters at that cycle: dropped[0..3],
#: lost[0..3], det_overflow[0..3].
BEAT = np.dtype(
    [
        ("cycle", "<u4"),
        ("kind", "u1"),
        ("pad", "u1"),
        ("score", "<u2"),
        ("data", "<u4", (57,)),
        ("status", "<u4", (12,)),
    ]
)
#: Stimulus marks beside the 24 stream bits: a frame's first and last pixel, and
#: the pyramid's err_sof_o.
SOF, EOF, ERR = 1 << 24, 1 << 25, 1 << 26
_HEADER = 8
#: u64 fields of a checkpoint: cycle, hash, hash without the traced RAMs, beats so far.
CHECKPOINT_FIELDS = 4


def beat_data(beat: np.void) -> int:
    """The 1800-bit data of a beat as an integer (bit 0 of word 0 is bit 0)."""
    return int.from_bytes(beat["data"].astype("<u4").tobytes(), "little")


@dataclass
class LayerStimulus:
    """The core's input: the pyramid's beats in (cycle, stream) order and per cycle
    the marks (stream bits, SOF, EOF, ERR)."""

    width: int
    height: int
    frames: int
    contrast: int
    marks: np.ndarray  #: u32 per cycle
    beats: np.ndarray  #: u64, dog_results's packing

    def write(self, path: Path) -> None:
        with open(path, "wb") as f:
            f.write(b"SQFISK01")
            head = (self.width, self.height, self.frames, self.contrast, len(self.marks))
            f.write(struct.pack("<5I", *head))
            f.write(self.marks.astype("<u4").tobytes())
            f.write(struct.pack("<Q", len(self.beats)))
            f.write(self.beats.astype("<u8").tobytes())


def layer_stimulus(
    streams: list[tuple[np.ndarray, np.ndarray]],
    cycles: int,
    sofs: list[int],
    lasts: list[int],
    errs: list[int],
    size: tuple[int, int],
    contrast: int,
) -> LayerStimulus:
    """The stimulus of a pyramid run: its streams (dog_results.read_beats), cycles,
    every frame's first and last pixel cycle and its err_sof_o pulses."""
    marks = np.zeros(cycles, np.uint32)
    when = np.concatenate([w for _, w in streams]).astype(np.int64)
    stream = np.concatenate([np.full(len(w), s, np.int64) for s, (_, w) in enumerate(streams)])
    beats = np.concatenate([b for b, _ in streams])
    if len(when) and when.max() >= cycles:
        raise SiftqualError("a pyramid beat after the end of its run")
    np.bitwise_or.at(marks, when, (1 << stream).astype(np.uint32))
    for cycs, bit in ((sofs, SOF), (lasts, EOF), (errs, ERR)):
        marks[np.asarray(cycs, np.int64)] |= bit
    order = np.lexsort((stream, when))
    return LayerStimulus(size[0], size[1], len(sofs), contrast, marks, beats[order])


@dataclass
class SiftGolden:
    """The fault-free run of a keypoint-core workload (what Python needs of it)."""

    cycles: int
    final_hash: int
    interval: int
    accesses: np.ndarray
    checkpoints: np.ndarray  #: (n, CHECKPOINT_FIELDS) u64
    beats: np.ndarray  #: BEAT
    status: tuple[int, ...]  #: the counters at the end

    @classmethod
    def read(cls, path: Path) -> SiftGolden:
        data = path.read_bytes()
        if data[:8] != b"SQFISG01":
            raise SiftqualError(f"{path}: not a keypoint-core golden file")
        cycles, fhash, interval, _, n_acc, n_cp, n_beats, _ = struct.unpack_from(
            f"<{_HEADER}Q", data, 8
        )
        i = 8 + 8 * _HEADER
        acc = np.frombuffer(data, ACCESS, n_acc, i)
        i += ACCESS.itemsize * n_acc
        cps = np.frombuffer(data, "<u8", CHECKPOINT_FIELDS * n_cp, i).reshape(-1, 4)
        i += 8 * CHECKPOINT_FIELDS * n_cp
        beats = np.frombuffer(data, BEAT, n_beats, i)
        i += BEAT.itemsize * n_beats
        status = tuple(int(x) for x in np.frombuffer(data, "<u4", 12, i))
        return cls(cycles, fhash, interval, acc, cps, beats, status)


@dataclass(frozen=True)
class SiftRaw(StatuslessRaw):
    """What fi_sift_tb.cpp reports of one injection (sift_judge.py judges); ``out_eq``:
    every beat and the final counters equal the golden run's."""

    #: the run's beats and final counters, where out_eq is false
    beats: np.ndarray | None = field(default=None, compare=False)
    final: tuple[int, ...] = ()

    @classmethod
    def parse(cls, line: str, work: Path | None = None) -> SiftRaw:
        fid, status, cycles, f = cls.split(line, "keypoint-core", 4)
        if not f:
            return cls(fid, status, cycles)
        out_eq, state_eq, early, has_file = (x == "1" for x in f)
        beats, final = None, ()
        if has_file:
            if work is None:
                raise SiftqualError(f"fault {fid}: its beats are in a work folder not given")
            beats, final = read_beats_file(work / f"kp-{fid}.bin", unlink=True)
        return cls(fid, status, cycles, out_eq, state_eq, early, beats, final)


def read_beats_file(path: Path, unlink: bool = False) -> tuple[np.ndarray, tuple[int, ...]]:
    """A faulty run's beats and final counters (fi_sift_tb.cpp's kp-ID.bin)."""
    data = path.read_bytes()
    if unlink:
        path.unlink()
    (n,) = struct.unpack_from("<Q", data, 0)
    beats = np.frombuffer(data, BEAT, n, 8).copy()
    final = tuple(int(x) for x in np.frombuffer(data, "<u4", 12, 8 + BEAT.itemsize * n))
    return beats, final
