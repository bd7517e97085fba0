"""The keypoint core's DV library: stimulus frames, the model's keypoint stream, the
run through ``sift_core_tb`` (dog_pyramid into sift_core) and the beat-by-beat check.

The pytest side computes every frame's expected beats with the model (numpy is
slow to start in the simulator's interpreter, but these are loaded there from
one ``.npz``); the cocotb side drives grey pixels through the pyramid at one
pixel per clock (idle cycles as scheduled), takes the keypoint stream with
the back-pressure asked for, and compares each beat with the model's:
kind, and for a record its position, octave, orientation, polarity, flags
and the first differing descriptor value.
"""

from __future__ import annotations

import functools
import json
import os
import random
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from cocotb.triggers import FallingEdge

from siftqual.dut.dv.pixel_bench import LaneDriver, Lanes
from siftqual.ground.paths import REPO_ROOT

#: Beat kinds (REQ-KPS-1).
KP, SOF, EOF = 0, 1, 2
#: Environment variable naming the case file of a run.
CASE_ENV = "SIFT_CORE_CASE"
#: Environment variable naming a file the stream test writes the RTL's beats to.
OUT_ENV = "SIFT_CORE_OUT"
#: REQ-RX-14 bit the core sets when the credit rule dropped keypoints.
KP_OVERFLOW = 1 << 5


@dataclass
class Beat:
    kind: int
    data: int
    score: int = 0
    cycle: int = -1  #: the period it was taken in (RTL beats only)


def model_beats(
    grey: np.ndarray,
    frame_count: int,
    block_id: int,
    flags: int,
    contrast: int,
    engines: tuple[int, ...],
) -> tuple[list[Beat], list[int]]:
    """The model's keypoint stream of one frame and its drops per octave."""
    from siftqual.model.keypoint_stream import keypoint_stream
    from siftqual.model.match_core import sof_data

    h, w = grey.shape
    ks = keypoint_stream(grey, contrast, w, h, engines)
    beats = [Beat(SOF, sof_data(frame_count, block_id, 0, h))]
    for rec, score in zip(ks.records, ks.det.score.tolist(), strict=True):
        beats.append(Beat(KP, int.from_bytes(bytes(rec), "big"), int(score)))
    over = KP_OVERFLOW if sum(ks.dropped) else 0
    beats.append(Beat(EOF, (flags | over) & 0xFFFF))
    return beats, ks.dropped


def case_file(name: str) -> Path:
    return REPO_ROOT / "build" / "sift_dv" / f"{name}.npz"


def write_case(
    name: str,
    frames: list[np.ndarray],
    flags: int,
    contrast: int,
    engines: tuple[int, ...],
    gaps: list[int] | None = None,
) -> Path:
    """Every frame's grey and expected beats in one file for the simulator."""
    path = case_file(name)
    path.parent.mkdir(parents=True, exist_ok=True)
    beats: list[list[list[int]]] = []
    drops: list[list[int]] = []
    for n, g in enumerate(frames):
        b, d = model_beats(g, n, n + 1, flags, contrast, engines)
        beats.append([[x.kind, x.data, x.score] for x in b])
        drops.append(d)
    meta = {"flags": flags, "contrast": contrast, "beats": beats, "drops": drops,
            "gaps": gaps or [0] * len(frames)}  # fmt: skip
    tmp = path.with_suffix(f".{os.getpid()}.npz")
    np.savez(
        tmp,
        greys=np.stack(frames),
        meta=np.frombuffer(json.dumps(meta, default=str).encode(), np.uint8),
    )
    tmp.replace(path)
    return path


#: The photographs of a run without a case file (a regression entry).
DEFAULT_PHOTOS = ("astronaut", "coffee")


@functools.cache
def default_case() -> Path:
    """The case of a run started without one: :data:`DEFAULT_PHOTOS` at the build's
    size and engines (``siftqual.dut.dv.build.params``), flags 0x11."""
    from siftqual.dut.dog.dv.dog_dv import grey_photo
    from siftqual.dut.dv import build
    from siftqual.ground.regmap import RESETS
    from siftqual.model.constants import DEFAULT_ENGINES

    p = build.params()
    w, h = p["W"], p["H"]
    engines = tuple(p.get(f"NE{k}", n) for k, n in enumerate(DEFAULT_ENGINES))
    frames = [grey_photo(name, w, h) for name in DEFAULT_PHOTOS]
    name = f"default-{w}x{h}-" + "-".join(map(str, engines))
    return write_case(name, frames, 0x11, RESETS["contrast_threshold"], engines)


def load_case() -> tuple[np.ndarray, dict[str, Any]]:
    """The greys and expected beats of this run: its case file, else :func:`default_case`."""
    path = os.environ.get(CASE_ENV) or str(default_case())
    with np.load(path) as z:
        return z["greys"], json.loads(bytes(z["meta"]).decode())


def _fields(data: int) -> dict[str, int]:
    return {
        "x": (data >> 1768) & 0x7FF,
        "y": (data >> 1779) & 0x7FF,
        "octave": (data >> 1790) & 3,
        "orient": (data >> 1792) & 31,
        "polarity": (data >> 1797) & 1,
        "flagged": (data >> 1798) & 1,
        "second": (data >> 1799) & 1,
    }


def describe_difference(n: int, got: Beat, want: Beat) -> str:
    """One line naming what differs in beat ``n``."""
    if got.kind != want.kind:
        return f"beat {n}: kind {got.kind}, model {want.kind}"
    if got.kind != KP:
        return f"beat {n} (kind {got.kind}): data {got.data:#x}, model {want.data:#x}"
    g, w = _fields(got.data), _fields(want.data)
    diff = [f"{k} {g[k]} != {w[k]}" for k in g if g[k] != w[k]]
    for j in range(136):
        a, b = (got.data >> 13 * j) & 0x1FFF, (want.data >> 13 * j) & 0x1FFF
        if a != b:
            diff.append(f"first descriptor value differing: q[{j}] {a} != {b}")
            break
    if got.score != want.score:
        diff.append(f"score {got.score} != {want.score}")
    return f"beat {n} (KP at model X {w['x']} Y {w['y']} octave {w['octave']}): " + "; ".join(diff)


@dataclass
class Send:
    """Frame ``index`` of the case: its first ``n`` pixels (None: all), with random
    idle periods before a pixel at ``idle`` share."""

    index: int
    n: int | None = None
    idle: float = 0.0
    gap: int = 0  #: idle periods before it


@dataclass
class Reset:
    periods: int = 20


def lanes_of(greys: np.ndarray, script: list[Send | Reset], seed: int = 3) -> Lanes:
    """The per-period inputs of ``script``."""
    rng = np.random.default_rng(seed)
    lanes = Lanes(*Lanes.lead(4))
    for item in script:
        if isinstance(item, Reset):
            lanes.pad(item.periods, rst=0)
            lanes.pad(4)
            continue
        g = greys[item.index].ravel()
        n = g.size if item.n is None else item.n
        gaps = (rng.random(n) < item.idle).astype(np.int64) * rng.integers(1, 4, n)
        lanes.pad(item.gap)
        lanes.frame(lanes.periods_of(gaps), g[:n].tolist())
    return lanes


async def run(
    dut: Any,
    script: list[Send | Reset] | None = None,
    eofs_wanted: int | None = None,
    ready_share: float = 1.0,
    seed: int = 1,
) -> list[Beat]:
    """Drive ``script`` (default: every frame of the case, back to back) and collect
    the stream until ``eofs_wanted`` EOFs are in (the watchdog bounds the run)."""
    greys, meta = load_case()
    if script is None:
        script = [Send(i, gap=int(g)) for i, g in enumerate(meta["gaps"])]
    if eofs_wanted is None:
        eofs_wanted = sum(isinstance(x, Send) and x.n is None for x in script)
    lanes = lanes_of(greys, script)
    dut.flags_i.value = meta["flags"]
    dut.contrast_i.value = meta["contrast"]
    dut.kp_ready_i.value = 1
    driver = LaneDriver(dut, lanes)
    edge = FallingEdge(dut.clk_i)
    kv, kk = dut.kp_valid_o._handle, dut.kp_kind_o._handle
    kd, ks = dut.kp_data_o._handle, dut.kp_score_o._handle
    ready = dut.kp_ready_i._handle
    # Each engine's busy count at every EOF, for the bench's per-frame utilisation,
    # and the occupancy peaks of each frame's input period: sampled before the next
    # frame's first pixel resets them, and at the end.
    eng = dut.eng_busy_o._handle if os.environ.get(OUT_ENV) else None
    occ = dut.occ_peak_o._handle if eng is not None else None
    at_eof: list[str] = []
    peaks: list[str] = []
    started = False  # a frame's first pixel has been driven
    rng = random.Random(seed)
    got: list[Beat] = []
    eofs = p = 0
    rdy = 1
    while eofs < eofs_wanted or p < len(lanes.valid):
        await edge
        # The ready driven now and the valid seen now meet at the next rising edge.
        if ready_share < 1.0:
            rdy = int(rng.random() < ready_share)
            ready.set_signal_val_int(0, rdy)
        if kv.get_signal_val_long() and rdy and lanes_rst(lanes, p):
            kind = kk.get_signal_val_long()
            data = int(kd.get_signal_val_binstr(), 2)
            got.append(Beat(kind, data, ks.get_signal_val_long(), p))
            eofs += kind == EOF
            if kind == EOF and eng is not None:
                at_eof.append(eng.get_signal_val_binstr())
        if occ is not None and p < len(lanes.sof) and lanes.sof[p]:
            if started:
                peaks.append(occ.get_signal_val_binstr())
            started = True
        driver.drive(p)
        p += 1
    if occ is not None:
        peaks.append(occ.get_signal_val_binstr())
    dump(dut, got, lanes, p, at_eof, peaks)
    return got


def lanes_rst(lanes: Lanes, p: int) -> bool:
    """Out of reset in period ``p`` (a beat shown during reset is not taken)."""
    return p >= len(lanes.rst) or bool(lanes.rst[p])


def frame_beats(n: int, frame_count: int, block_id: int) -> list[Beat]:
    """The model's beats of case frame ``n`` with another frame count and block id."""
    from siftqual.model.match_core import sof_data

    _, meta = load_case()
    beats = [Beat(*b) for b in meta["beats"][n]]
    h = int(beats[0].data >> 48) & 0xFFF
    return [Beat(SOF, sof_data(frame_count, block_id, 0, h)), *beats[1:]]


def check_cut(got: list[Beat], want: list[Beat]) -> int:
    """A frame cut short: SOF, records each equal to one of the model's, in its
    order; returns how many beats of ``got`` it spans (up to its EOF, if any)."""
    if not got or (got[0].kind, got[0].data) != (want[0].kind, want[0].data):
        raise AssertionError(f"a cut frame starts with {got[:1]}, not the model's SOF")
    keys = [(b.data, b.score) for b in want[1:-1]]
    at = 0
    n = 1
    while n < len(got) and got[n].kind == KP:
        k = (got[n].data, got[n].score)
        if k not in keys[at:]:
            raise AssertionError(f"record {n} of a cut frame is not the model's next ones")
        at = keys.index(k, at) + 1
        n += 1
    if n < len(got) and got[n].kind == EOF:
        if got[n].data & KP_OVERFLOW == 0:
            raise AssertionError("a cut frame's EOF lacks KP_OVERFLOW")
        n += 1
    return n


def first_pixels(script_lanes: Lanes) -> list[int]:
    """The period of each frame's first pixel."""
    return [p for p, s in enumerate(script_lanes.sof) if s]


def dump(
    dut: Any, got: list[Beat], lanes: Lanes, cycles: int, at_eof: list[str], peaks: list[str]
) -> None:
    """The RTL's beats, the frames' first-pixel periods, the run's cycles, each
    octave's engine-busy cycles and counters, each engine's busy cycles at every
    EOF (``eng_busy``: frame -> octave -> engine) and each frame's occupancy peaks
    (``occ_peak``: frame -> octave -> [detector FIFO, admission queue, reorder
    store], over the frame's input period), to the file OUT_ENV names."""
    path = os.environ.get(OUT_ENV)
    if not path:
        return

    def words(sig: Any, n: int, bits: int) -> list[int]:
        v = int(sig.value)
        return [(v >> (bits * k)) & ((1 << bits) - 1) for k in range(n)]

    doc = {
        "first_pixels": first_pixels(lanes),
        "cycles": cycles,
        "busy": words(dut.busy_o, 4, 32),
        "dropped": words(dut.dropped_o, 4, 32),
        "lost": words(dut.lost_o, 4, 32),
        "det_overflow": words(dut.det_overflow_o, 4, 16),
        "beats": [[b.kind, f"{b.data:x}", b.score, b.cycle] for b in got],
        "eng_busy": [engine_counts(v, dut.eng_busy_o) for v in at_eof],
        "occ_peak": [occupancy_peaks(v) for v in peaks],
    }
    Path(path).write_text(json.dumps(doc))


def engine_counts(binstr: str, sig: Any) -> list[list[int]]:
    """``eng_busy_o``'s value as octave -> engine -> busy cycles."""
    v = int(binstr, 2)
    per = len(sig) // (4 * 32)
    return [[(v >> (32 * (k * per + e))) & 0xFFFFFFFF for e in range(per)] for k in range(4)]


def occupancy_peaks(binstr: str) -> list[list[int]]:
    """``occ_peak_o``'s value as octave -> [detector FIFO, admission queue, reorder
    store] (16 bits each, octave 0 and its FIFO lowest)."""
    v = int(binstr, 2)
    return [[(v >> (16 * (3 * k + q))) & 0xFFFF for q in range(3)] for k in range(4)]


def expected() -> list[Beat]:
    _, meta = load_case()
    return [Beat(*b) for frame in meta["beats"] for b in frame]


def check(got: list[Beat], want: list[Beat]) -> None:
    """Beat by beat; the first difference fails the test with its description."""
    for n, (g, w) in enumerate(zip(got, want, strict=False)):
        if (g.kind, g.data, g.score) != (w.kind, w.data, w.score):
            keys = [(b.kind, b.data, b.score) for b in got]
            wk = (w.kind, w.data, w.score)
            where = (f"the model's beat comes at {keys.index(wk, n)}" if wk in keys[n:]
                     else "the model's beat never comes")  # fmt: skip
            raise AssertionError(f"{describe_difference(n, g, w)}; {where}")
    if len(got) != len(want):
        raise AssertionError(f"{len(got)} beats, model {len(want)}")
