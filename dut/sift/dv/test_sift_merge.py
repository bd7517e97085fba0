"""sift_merge: four octaves' result FIFOs into one keypoint stream (REQ-KP-6, REQ-KPS-1, REQ-KPS-4).

The bench plays the octaves: per octave a queue of records with non-decreasing
emission lines E = (r + 80) << k and the frame's END, each word reaching the
first-word-fall-through head at its own arrival cycle and leaving on
res_pop_o; while an octave has no head, lb_i is its next word's key (all ones
for its END), sometimes a smaller bound, as sift_octave drives it.  The
reference: per frame SOF, the records sorted by (E, octave, octave order),
EOF with the frame's flags and KP_OVERFLOW when an END says it dropped
keypoints; every beat checked field by field, nothing after the last EOF,
and a beat held under back-pressure must not change.  Directed cases (an
empty octave's bound equal to a head's key, ties between heads, empty
octaves and frames, dropped bits), random frames back to back with and
without back-pressure, and flushes: the frame being sent cut to a prefix and
an EOF with KP_OVERFLOW, a frame waiting forgotten, the early start whole.
"""

from __future__ import annotations

import random
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from cocotb.triggers import FallingEdge, ReadOnly

from siftqual.dut.dv import build, clock, watchdog
from siftqual.ground import sources as manifest
from siftqual.model.constants import EMIT_LAG, KP_OVERFLOW
from siftqual.model.match_core import eof_data, sof_data

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "sift_merge"
NEEDS = ("sift_core_pkg", "sift_fifo", TOP)  # of the core's files, the merger's
SRCS = [p for p in manifest.sources("siftqual:sift:core") if p.stem in NEEDS]
H = 64  # the bench's build: H is only the SOF's rows field
RESW, LB_MAX = 2 + 12 + 12 + 1800, 0xFFF  # {end, dropped, key, score, record}; KeyW = 12
KP, SOF, EOF = 0, 1, 2
ROWS = 1088  # the rows the keys are drawn from: lines up to 1728, all 12-bit
TAIL = 60  # idle cycles after the last EOF in which nothing may come
QUIET = 600  # cycles without a beat: nothing more will come, the check says what is missing
#: A record's data -> its name in messages ("f1 o2#0 E=800"), filled as frames are made.
NAMES: dict[int, str] = {}


@dataclass
class Beat:
    kind: int
    data: int
    score: int
    what: str = ""
    cycle: int = 0


@dataclass
class Item:  # one word of an octave's FIFO: a record or the frame's END
    bits: str  # {end, dropped, key, score, record}, MSB first
    lb: int  # lb_i while it is the octave's next word, not arrived yet
    junk: int  # lb_i while it is the head (meaningless there)
    off: int  # arrival, cycles after its frame's start
    tag: str
    arrival: int = 0


@dataclass
class Frame:
    count: int  # the SOF's frame count, block id and the EOF's flags at the input
    block: int
    flags: int
    octs: list[list[Item]]  # per octave its records, then its END
    eof_off: int  # eof_i, cycles after the frame's start
    gap: int  # the frame starts at least this many cycles after the previous one
    beats: list[Beat]


Spec = list[tuple[list[tuple[int, int]], int, bool]]  # per octave: [(E, off)], END off, dropped


def make_frame(
    rng: random.Random, fi: int, spec: Spec, flags: int = 0, eof_off: int = 1,
    gap: int = 1, slack: float = 0.0,
) -> Frame:  # fmt: skip
    """Frame ``fi`` of ``spec``; ``slack``: share of words whose lb_i is below their key."""

    def bound(key: int) -> int:
        return rng.randint(0, key) if rng.random() < slack else key

    octs: list[list[Item]] = []
    recs: list[tuple[int, int, int, Beat]] = []
    for k, (records, end_off, dropped) in enumerate(spec):
        items = []
        for i, (key, off) in enumerate(records):
            assert key >> k >= EMIT_LAG and key % (1 << k) == 0 and key <= LB_MAX, (k, key)
            data = rng.getrandbits(1800) & ~0xFFFF | fi << 8 | k << 6 | i  # unique low bits
            score = rng.getrandbits(12)
            NAMES[data] = name = f"f{fi} o{k}#{i} E={key}"
            word = key << 1812 | score << 1800 | data
            items.append(Item(f"{word:0{RESW}b}", bound(key), rng.getrandbits(12), off, name))
            recs.append((key, k, i, Beat(KP, data, score, f"KP {name}")))
        # The END's key, score and record are garbage: the merger must not look at them.
        word = 1 << 1825 | int(dropped) << 1824 | rng.getrandbits(1824)
        items.append(Item(f"{word:0{RESW}b}", bound(LB_MAX), rng.getrandbits(12), end_off,
                          f"f{fi} o{k} END"))  # fmt: skip
        octs.append(items)
    recs.sort(key=lambda r: r[:3])
    count, block = rng.getrandbits(16), rng.getrandbits(16)
    final = flags | (KP_OVERFLOW if any(s[2] for s in spec) else 0)
    beats = [
        Beat(SOF, sof_data(count, block, 0, build.params().get("H", 1088)), 0, f"SOF f{fi}"),
        *(r[3] for r in recs),
        Beat(EOF, eof_data(final), 0, f"EOF f{fi} flags {final:#06x}"),
    ]
    return Frame(count, block, flags, octs, eof_off, gap, beats)


def random_frame(rng: random.Random, fi: int, min_recs: int = 0) -> Frame:
    """Records on random rows and on a few lines every octave can emit (cross-octave ties),
    per-octave latencies so that a lower octave's equal key often arrives after a higher
    one's head; empty octaves, dropped bits and flags at random."""
    while True:
        pool = rng.sample(range(640, 1161, 8), 6)
        lat, slope = [rng.randint(0, 40) for _ in range(4)], rng.randint(1, 4)
        spec: Spec = []
        for k in range(4):
            keys: list[int] = []
            if rng.random() > 0.15:
                for _ in range(rng.randint(1, 12)):
                    row = rng.randrange(ROWS >> k)
                    keys.append(rng.choice(pool) if rng.random() < 0.5 else (row + EMIT_LAG) << k)
            keys.sort()
            recs = [(e, lat[k] + (e * slope >> 6) + rng.randint(0, 8)) for e in keys]
            end = max((o for _, o in recs), default=rng.randint(0, 60)) + rng.randint(0, 20)
            spec.append((recs, end, rng.random() < 0.15))
        if sum(len(s[0]) for s in spec) >= min_recs:
            break
    span = max(s[1] for s in spec)
    flags = rng.choice([0, rng.getrandbits(16), rng.getrandbits(16) & ~KP_OVERFLOW])
    gap = rng.randint(span // 2, span + span // 2)  # often before the last frame's EOF
    return make_frame(rng, fi, spec, flags, rng.randint(1, span + 30), gap, slack=0.25)


INPUTS = ("res_valid_i", "res_data_i", "lb_i", "flush_i", "sof_i", "sof_frame_count_i",
          "sof_block_id_i", "eof_i", "eof_flags_i", "kp_ready_i")  # fmt: skip


async def drive(
    dut: Any, frames: list[Frame], ready: float = 1.0, seed: int = 1,
    cuts: tuple[tuple[int, int], ...] = (),
) -> tuple[list[Beat], dict[str, int]]:  # fmt: skip
    """Play octaves and front end; the beats until every EOF and TAIL cycles more (or QUIET
    without a beat), and each word's arrival.  ``cuts``: (e, n) once n records of the frame
    after the e-th EOF are out, the next frame starts early and flush_i follows a cycle
    later (as sift_core's flush_q follows err_sof_i)."""
    work = sum(len(it) / ready for f in frames for it in f.octs) + 400 * len(frames)
    watchdog.expect(watchdog.bound(work), f"{len(frames)} frames")
    rng = random.Random(seed)
    await clock.start(dut, clock.PULSE, INPUTS)
    h = {n: getattr(dut, n)._handle for n in (*INPUTS, "res_pop_o", "kp_valid_o", "kp_kind_o")}
    kd, ks = dut.kp_data_o._handle, dut.kp_score_o._handle
    h["kp_ready_i"].set_signal_val_int(0, 1)
    queues: list[deque[Item]] = [deque() for _ in range(4)]
    stale, last_arr = ["0" * RESW] * 4, [0] * 4
    eofs: deque[tuple[int, int, int]] = deque()  # (cycle, flags, frame), cycles increasing
    got: list[Beat] = []
    arrival: dict[str, int] = {}
    started = n_eof = gone = pops = 0  # gone: frames a flush forgot before they were sent
    frame_recs = -1  # records of the frame being sent; -1 from an EOF to the next SOF
    next_start, flush_at, rdy, tail, quiet, t = frames[0].gap, -1, 1, TAIL, 0, 0
    held: tuple[int, int, int] | None = None
    shown: tuple[Any, ...] = ()

    def enqueue(f: int, now: int) -> None:
        for k, items in enumerate(frames[f].octs):
            for it in items:  # a FIFO: a word arrives no earlier than the one before
                it.arrival = last_arr[k] = max(now + 1 + it.off, last_arr[k])
                arrival[it.tag] = it.arrival
                queues[k].append(it)
        at = max(now + frames[f].eof_off, eofs[-1][0] + 1 if eofs else 0)
        eofs.append((at, frames[f].flags, f))

    def pulse_sof(f: int) -> None:
        h["sof_i"].set_signal_val_int(0, 1)
        h["sof_frame_count_i"].set_signal_val_int(0, frames[f].count)
        h["sof_block_id_i"].set_signal_val_int(0, frames[f].block)

    while tail and quiet < QUIET:
        await FallingEdge(dut.clk_i)
        t, quiet = t + 1, quiet + 1
        # The pops seen last cycle took effect at the rising edge just passed.
        for k in range(4):
            if pops >> k & 1:
                assert queues[k] and queues[k][0].arrival < t, f"cycle {t}: octave {k} popped empty"
                stale[k] = queues[k].popleft().bits  # a FIFO's read register keeps the word
        # The output: the valid seen now and the ready driven now meet at the next edge.
        if ready < 1.0:
            rdy = int(rng.random() < ready)
            h["kp_ready_i"].set_signal_val_int(0, rdy)
        if h["kp_valid_o"].get_signal_val_long():
            beat = (h["kp_kind_o"].get_signal_val_long(), int(kd.get_signal_val_binstr(), 2),
                    ks.get_signal_val_long())  # fmt: skip
            assert held in (None, beat), f"cycle {t}: beat changed under back-pressure"
            held = None if rdy else beat
            if rdy:
                got.append(Beat(*beat, cycle=t))
                quiet = 0
                n_eof += beat[0] == EOF
                frame_recs = frame_recs + 1 if beat[0] == KP else -(beat[0] == EOF)
        else:
            assert held is None, f"cycle {t}: valid withdrawn before its handshake"
        tail -= n_eof + gone >= len(frames)
        # The front end: frame starts, EOF flags, the early start and its flush.
        for n in ("sof_i", "eof_i", "flush_i"):
            h[n].set_signal_val_int(0, 0)
        after = t > flush_at + 1  # a SOF just after a flush would take the repush's place
        if t == flush_at:  # the octaves are reset: their words are gone
            h["flush_i"].set_signal_val_int(0, 1)
            for q in queues:
                q.clear()
            last_arr = [0] * 4
            eofs.clear()  # the cut frames' flags never come
            enqueue(started - 1, t)
        elif cuts and n_eof == cuts[0][0] and frame_recs >= cuts[0][1]:
            gone = started - 1 - n_eof  # frame n_eof + gone is being sent, the later ones wait
            pulse_sof(started)
            started, flush_at, cuts = started + 1, t + 1, cuts[1:]
            next_start = t + frames[started].gap if started < len(frames) else 0
        elif started < len(frames) and t >= next_start and started - n_eof - gone < 3 and after:
            pulse_sof(started)  # at most 3 frames open: the metadata FIFOs hold 5
            enqueue(started, t)
            started += 1
            next_start = t + frames[started].gap if started < len(frames) else 0
        if eofs and eofs[0][0] <= t:
            h["eof_i"].set_signal_val_int(0, 1)
            h["eof_flags_i"].set_signal_val_int(0, eofs.popleft()[1])
        # The heads: a word is there from its arrival; a missing head shows its lower bound.
        here = [bool(q) and q[0].arrival <= t for q in queues]
        valid = sum(1 << k for k in range(4) if here[k])
        words = [q[0].bits if on else old for q, on, old in zip(queues, here, stale, strict=True)]
        lbs = [q[0].junk if on else q[0].lb if q else 0 for q, on in zip(queues, here, strict=True)]
        if shown != (valid, *words, *lbs):
            shown = (valid, *words, *lbs)
            h["res_valid_i"].set_signal_val_int(0, valid)
            h["res_data_i"].set_signal_val_binstr(0, "".join(reversed(words)))
            h["lb_i"].set_signal_val_binstr(0, "".join(f"{v:012b}" for v in reversed(lbs)))
        await ReadOnly()
        pops = h["res_pop_o"].get_signal_val_long()
    await FallingEdge(dut.clk_i)
    assert int(dut.frames_o.value) == n_eof, f"frames_o {int(dut.frames_o.value)}, {n_eof} EOFs"
    dut._log.info(f"{len(got)} beats, {n_eof} EOFs in {t} cycles")
    return got, arrival


def describe(b: Beat) -> str:
    if b.kind == KP:
        return f"KP {NAMES.get(b.data, f'data {b.data & 0xFFFF:#x}.. (no record sent)')}"
    return f"kind {b.kind} data {b.data:#x} score {b.score}"


def check(got: list[Beat], want: list[Beat], start: int = 0) -> None:
    """Beat by beat, kind, data and score; the first difference fails with both named."""
    for n, (g, w) in enumerate(zip(got, want, strict=False)):
        diff = [f for f in ("kind", "data", "score") if getattr(g, f) != getattr(w, f)]
        if diff:
            raise AssertionError(
                f"beat {start + n} (cycle {g.cycle}): {describe(g)}, expected {w.what} "
                f"({', '.join(diff)} differ)"
            )
    if len(got) != len(want):
        more = f"first extra {describe(got[len(want)])}" if len(got) > len(want) else (
            f"first missing {want[len(got)].what}")  # fmt: skip
        raise AssertionError(f"{len(got)} beats, expected {len(want)}; {more}")


def check_frames(
    got: list[Beat], frames: list[Frame], cut: tuple[int, ...] = (), gone: tuple[int, ...] = ()
) -> list[int]:
    """Frames in order: one in ``cut`` is its SOF, a prefix of its records and an EOF
    flagged KP_OVERFLOW; one in ``gone`` never appears; the others are whole, beat by beat.
    Returns the records each cut frame kept."""
    at, kept = 0, []
    for i, f in enumerate(frames):
        if i in gone:
            continue
        if i not in cut:
            check(got[at : at + len(f.beats)], f.beats, at)
            at += len(f.beats)
            continue
        end = next((j for j in range(at + 1, len(got)) if got[j].kind != KP), len(got))
        check(got[at:end], f.beats[: end - at], at)
        assert end < len(got) and end - at < len(f.beats) - 1, f"frame {i} was not cut"
        eof = got[end]
        assert (eof.kind, eof.score, eof.data >> 16) == (EOF, 0, 0) and eof.data & KP_OVERFLOW, (
            f"beat {end}: the cut frame {i} ends with {describe(eof)}, not an EOF with KP_OVERFLOW"
        )
        at, kept = end + 1, [*kept, end - at - 1]
    check(got[at:], [], at)
    return kept


@watchdog.test()
async def equal_key_lower_bound(dut: Any) -> None:
    """REQ-KP-6: an empty octave's bound equal to a head's key holds a higher octave's
    record back and lets a lower octave's go at once; a smaller bound holds back any;
    the EOF waits for the last END."""
    rng = random.Random(1)
    # Octave 0's E = 320 and 640 arrive after the other octaves' equal keys: lb_i[0] says so.
    spec0: Spec = [([(320, 40), (640, 70)], 72, False), ([(320, 2)], 5, False),
                   ([(320, 3)], 5, False), ([(640, 48)], 75, False)]  # fmt: skip
    spec1: Spec = [([(700, 50), (801, 55)], 56, False), ([], 60, False),
                   ([(800, 1)], 2, False), ([(800, 2)], 3, False)]  # fmt: skip
    spec2: Spec = [([(320, 1)], 2, False), ([(320, 90)], 91, False),
                   ([], 1, False), ([], 1, False)]  # fmt: skip
    spec3: Spec = [([(100, 1)], 2, False), ([], 2, False), ([], 2, False), ([], 80, False)]
    frames = [make_frame(rng, i, s, gap=3) for i, s in enumerate((spec0, spec1, spec2, spec3))]
    got, arrival = await drive(dut, frames)
    check_frames(got, frames)
    first = next(b for b in got if b.data in NAMES and NAMES[b.data].startswith("f2 o0#0"))
    assert first.cycle < arrival["f2 o1#0 E=320"], "octave 0 waited for octave 1's equal key"
    assert got[-1].cycle > arrival["f3 o3 END"], "EOF before octave 3's END"


@watchdog.test()
async def ties_empty_dropped(dut: Any) -> None:
    """REQ-KP-6, REQ-KPS-1, REQ-KPS-4: equal keys at several heads go lower octave first
    (simultaneous and staggered); empty octaves and empty frames; an END's dropped bit
    adds KP_OVERFLOW to the frame's flags; frames back to back."""
    rng = random.Random(2)
    e640, e648 = (640, 5), (648, 5)  # every head there at once
    spec0: Spec = [([e640, e640, e648], 6, False), ([e640, e648], 6, False),
                   ([e640, e640], 6, False), ([e640], 6, False)]  # fmt: skip
    spec1: Spec = [([(960, 30 - 10 * k)], 31, False) for k in range(4)]
    spec2: Spec = [([(200, 3), (300, 9)], 10, False), ([], 0, False),
                   ([(320, 4)], 5, False), ([], 0, True)]  # fmt: skip
    spec3: Spec = [([], 3, True), ([], 7, False), ([], 1, False), ([], 12, False)]
    spec4: Spec = [([], 2, False)] * 4
    specs = zip((spec0, spec1, spec2, spec3, spec4), (0, 0x8000, 0x11, KP_OVERFLOW, 0), strict=True)
    frames = [make_frame(rng, i, s, flags, gap=2) for i, (s, flags) in enumerate(specs)]
    got, _ = await drive(dut, frames)
    check_frames(got, frames)


@watchdog.test()
async def random_back_to_back(dut: Any) -> None:
    """REQ-KP-6, REQ-KPS-1, REQ-KPS-4: 100 random frames overlapping in the octaves, the
    output always ready: the reference's beats exactly."""
    rng = random.Random(3)
    frames = [random_frame(rng, i) for i in range(100)]
    got, _ = await drive(dut, frames)
    check_frames(got, frames)


@watchdog.test()
async def random_back_pressure(dut: Any) -> None:
    """The same with the output ready 40 % of the time: only the timing changes."""
    rng = random.Random(4)
    frames = [random_frame(rng, i) for i in range(60)]
    got, _ = await drive(dut, frames, ready=0.4, seed=4)
    check_frames(got, frames)


@watchdog.test()
async def flush_mid_frame(dut: Any) -> None:
    """REQ-KPS-1, REQ-KPS-4: flushes after 3 records of frame 1 and right after frame 3's
    SOF, frame 4 waiting: a cut frame is a prefix of its order and an EOF flagged
    KP_OVERFLOW, the waiting frame is forgotten, the early starts (frames 2 and 5, their
    metadata) and the rest are whole."""
    rng = random.Random(5)
    frames = [random_frame(rng, i, min_recs=12 * (i in (1, 3))) for i in range(7)]
    frames[2].gap = frames[5].gap = 10**9  # they start only as the early start of a flush
    frames[4].gap = 1  # open when frame 3 is cut
    got, _ = await drive(dut, frames, ready=0.7, seed=5, cuts=((1, 3), (3, 0)))
    kept = check_frames(got, frames, cut=(1, 3), gone=(4,))
    dut._log.info(f"the cut frames kept {kept} of {[len(frames[i].beats) - 2 for i in (1, 3)]}")
    assert kept[0] >= 3, f"frame 1 kept {kept[0]} records, the flush came after 3"


def test_sift_merge() -> None:
    """REQ-KP-6, REQ-KPS-1, REQ-KPS-4: the merger's order, frames, flags, back-pressure
    and flush against the reference, all cases on one build."""
    build.run(TOP, SRCS, "test_sift_merge", DV, {"H": H}, n_tests=5)


def test_lint() -> None:
    """Verilator -Wall clean at the bench's H and at the default, but for the constants of
    sift_core_pkg the merger does not use (the core's lint, test_sift_core.py, has them)."""
    from siftqual.ground.cocotb_build import lint

    for params in ({"H": H}, {}):
        lines = lint(TOP, SRCS, params).splitlines()
        bad = [m for m in lines if m.startswith("%") and not m.startswith("%Error: Exiting")]
        bad = [m for m in bad if not ("UNUSEDPARAM" in m and "sift_core_pkg.sv" in m)]
        assert not bad, f"lint of {TOP} {params}:\n" + "\n".join(bad)
