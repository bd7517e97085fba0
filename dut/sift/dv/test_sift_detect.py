"""sift_detect: the keypoints of every octave, every field, bit-exact with the model.

REQ-KP-1..5 and the order of REQ-KP-6 within an octave: dog_pyramid feeds one
sift_detect per octave (sift_detect_tb.sv), so the layers arrive with the
pyramid's own timing; every keypoint of every octave is compared with
``siftqual.model.keypoints.detect`` restricted to the octave, sorted by
(r, c, i).  Photographs back to back; synthetic blobs on the margins, several
on one row, minima and maxima, a ridge the edge test rejects; the contrast
threshold at a keypoint's own |v| and one above; octave 2 and 3 positions
(256x256); idle input, an early sof and resets in mid-frame; a burst against
a stalled output that overflows the FIFO (count exact, no hang).  Every
keypoint leaves before its emission line E = (r + 80) << k (REQ-KP-6), and
never below the scan_row_o shown before it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dog.dv import dog_dv as ddv
from siftqual.dut.dog.dv.dog_dv import Frame
from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.dv.pixel_bench import Idle, LaneDriver, Reset
from siftqual.dut.sift.dv.sift_frames import blobs, burst_frame, margin_frame
from siftqual.ground import sources as manifest
from siftqual.model import constants
from siftqual.model.config import PipelineConfig
from siftqual.model.keypoints import _extrema, _passes_edge_test, detect
from siftqual.model.pyramid import build_pyramid

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "sift_detect_tb"
SRCS = manifest.sources("siftqual:sift:detect_tb")
DETECT_SRCS = manifest.sources("siftqual:sift:detect")
PKG = DV.parent / "rtl" / "sift_kp_pkg.sv"
SMALL = {"W": 128, "H": 64}
#: Octaves 2 and 3 need 25 rows of their own (margins of 12): 256x256.
TALL = {"W": 256, "H": 256}
THR = PipelineConfig().contrast_threshold
N_OCT = 4
#: Periods after the last pixel for the deepest layer (G[3][5]) and the refinement.
DRAIN_ROWS = 30

Kp = tuple[int, int, int, int, int, int, int, int]  # layer, r, c, x, y, value, pol, step


def model_keypoints(grey: np.ndarray, thr: int) -> list[list[Kp]]:
    """The model's keypoints of each octave, (r, c, i) ascending."""
    H, W = grey.shape
    det = detect(build_pyramid(grey), thr, W, H)
    out: list[list[Kp]] = []
    for k in range(N_OCT):
        d = det.take(np.nonzero(det.octave == k)[0])
        order = np.lexsort((d.layer, d.c, d.r))
        d = d.take(order)
        out.append(
            [
                tuple(int(v) for v in t)  # type: ignore[misc]
                for t in zip(d.layer, d.r, d.c, d.x, d.y, d.value, d.polarity, d.step, strict=True)
            ]
        )
    return out


def edge_rejected(grey: np.ndarray, thr: int) -> int:
    """Extrema of every octave and layer that the edge test rejects."""
    n = 0
    for octv in build_pyramid(grey):
        for i in constants.DETECT_LAYERS:
            r, c, _ = _extrema(
                octv.dog[i - 1], octv.dog[i], octv.dog[i + 1], thr, constants.MARGIN[i]
            )
            n += int((~_passes_edge_test(octv.dog[i], r, c)).sum())
    return n


# ---- Bench --------------------------------------------------------------------


@dataclass
class Out:
    """Per octave: the keypoints (with the period each left) cut into frames by frame_done_o."""

    frames: list[list[list[Kp]]] = field(default_factory=lambda: [[] for _ in range(N_OCT)])
    periods: list[list[list[int]]] = field(default_factory=lambda: [[] for _ in range(N_OCT)])
    done_periods: list[list[int]] = field(default_factory=lambda: [[] for _ in range(N_OCT)])
    cur: list[list[Kp]] = field(default_factory=lambda: [[] for _ in range(N_OCT)])
    cur_p: list[list[int]] = field(default_factory=lambda: [[] for _ in range(N_OCT)])
    dropped_at_reset: list[int] = field(default_factory=lambda: [0] * N_OCT)
    overflow: list[int] = field(default_factory=lambda: [0] * N_OCT)
    end: int = 0


def _sgn(v: int, bits: int) -> int:
    return v - (1 << bits) if v >> (bits - 1) else v


async def run(
    dut: Any, items: list[Any], ready: Any = None, thr_at: dict[int, int] | None = None
) -> tuple[ddv.Schedule, Out]:
    """Drive ``items``; ``ready(p)`` gives kp_ready_i of period p; ``thr_at`` contrast changes."""
    W, H = build.params()["W"], build.params()["H"]
    rw, cw = (H - 1).bit_length(), (W - 1).bit_length()
    sch = ddv.schedule(items, W, H)
    n = len(sch.valid)
    drain = DRAIN_ROWS * W + 3000
    watchdog.expect(watchdog.bound(n + drain), f"{len(sch.sent)} frames")
    dut.contrast_i.value = THR
    dut.kp_ready_i.value = 0xF
    await clock.start(dut, clock.PULSE, ddv.INPUTS)
    edge = FallingEdge(dut.clk_i)
    kv, fd = dut.kp_valid_o._handle, dut.frame_done_o._handle
    fields = {
        name: getattr(dut, name)._handle
        for name in ("kp_layer_o", "kp_r_o", "kp_c_o", "kp_x_o", "kp_y_o", "kp_value_o",
                     "kp_polarity_o", "kp_step_o", "scan_row_o")
    }  # fmt: skip
    rdy_h = dut.kp_ready_i._handle
    driver = LaneDriver(dut, sch)
    out = Out()
    bound = [0] * N_OCT  # the scan_row_o lower bound seen in the open frame
    resets = {r + 1 for r in sch.resets}
    last_rdy = 0xF
    p = 0
    while p < n + drain:
        await edge
        if p in resets:  # the frame open at a reset leaves no frame_done_o
            for k in range(N_OCT):
                out.dropped_at_reset[k] += len(out.cur[k])
                out.cur[k], out.cur_p[k], bound[k] = [], [], 0
        rdy = 0xF if ready is None else ready(p)
        v = kv.get_signal_val_long()
        if v & rdy:
            vals = {k: int(h.get_signal_val_binstr(), 2) for k, h in fields.items()}  # > 32 bits
            for k in range(N_OCT):
                if (v & rdy) >> k & 1:
                    kp: Kp = (
                        vals["kp_layer_o"] >> (2 * k) & 3,
                        vals["kp_r_o"] >> (rw * k) & ((1 << rw) - 1),
                        vals["kp_c_o"] >> (cw * k) & ((1 << cw) - 1),
                        vals["kp_x_o"] >> (11 * k) & 0x7FF,
                        vals["kp_y_o"] >> (11 * k) & 0x7FF,
                        _sgn(vals["kp_value_o"] >> (13 * k) & 0x1FFF, 13),
                        vals["kp_polarity_o"] >> k & 1,
                        _sgn(vals["kp_step_o"] >> (2 * k) & 3, 2),
                    )
                    assert kp[1] >= bound[k], f"octave {k}: {kp} below scan_row_o {bound[k]}"
                    out.cur[k].append(kp)
                    out.cur_p[k].append(p)
        d = fd.get_signal_val_long()
        if d:
            for k in range(N_OCT):
                if d >> k & 1:
                    out.frames[k].append(out.cur[k])
                    out.periods[k].append(out.cur_p[k])
                    out.done_periods[k].append(p)
                    out.cur[k], out.cur_p[k], bound[k] = [], [], 0
        if p % 8 == 0:
            sr = int(fields["scan_row_o"].get_signal_val_binstr(), 2)
            for k in range(N_OCT):
                if not d >> k & 1:
                    bound[k] = max(bound[k], sr >> (rw * k) & ((1 << rw) - 1))
        if thr_at and p in thr_at:
            dut.contrast_i.value = thr_at[p]
        if rdy != last_rdy:
            rdy_h.set_signal_val_int(0, rdy)
            last_rdy = rdy
        driver.drive(p)
        p += 1
    out.end = p
    ov = dut.overflow_o.value.to_unsigned()
    out.overflow = [ov >> (16 * k) & 0xFFFF for k in range(N_OCT)]
    for k in range(N_OCT):
        assert not out.cur[k], f"octave {k}: keypoints after the last frame_done_o: {out.cur[k]}"
    return sch, out


def check_complete(
    dut: Any, sch: ddv.Schedule, out: Out, thr: list[int] | None = None, lag: bool = True
) -> None:
    """Every complete frame's segment of every octave equals the model's keypoints.

    Segments come in frame order; an abandoned frame may leave one segment of
    its own (the keypoints found before it was cut) or none.  Each keypoint
    leaves before input line E = (r + 80) << k of its frame (REQ-KP-6).
    """
    W = build.params()["W"]
    for k in range(N_OCT):
        segs = list(zip(out.frames[k], out.periods[k], strict=True))
        j = 0
        for f, s in enumerate(sch.sent):
            if s.kind != ddv.COMPLETE:
                continue
            want = model_keypoints(s.frame.grey, THR if thr is None else thr[f])[k]
            extra = 0
            while j < len(segs) and segs[j][0] != want:
                extra += 1
                j += 1
            assert j < len(segs), (
                f"octave {k}, frame {f} ({s.frame.label}): no segment equals the model's "
                f"{len(want)} keypoints: {want[:6]} ...; segments "
                f"{[seg[0][:4] for seg in segs]}"
            )
            cuts = sum(1 for t in sch.sent[:f] if t.kind != ddv.COMPLETE)
            assert extra <= cuts, f"octave {k}, frame {f}: {extra} unexpected segments"
            got, per = segs[j]
            j += 1
            if lag:
                for kp, pp in zip(got, per, strict=True):
                    line = (pp - s.first) / W
                    assert line < (kp[1] + constants.EMIT_LAG) << k, (
                        f"octave {k}: {kp} leaves at input line {line:.1f}, "
                        f"after E = {(kp[1] + constants.EMIT_LAG) << k}"
                    )
            dut._log.info(
                "octave %d frame %d (%s): %d keypoints exact", k, f, s.frame.label, len(got)
            )


def lags(sch: ddv.Schedule, out: Out, f: int = 0) -> dict[int, tuple[float, float]]:
    """Per octave, the least and most input lines between a keypoint's row r << k and its exit."""
    W = build.params()["W"]
    res = {}
    for k in range(N_OCT):
        if out.frames[k] and out.frames[k][f]:
            ls = [
                (pp - sch.sent[f].first) / W - (kp[1] << k)
                for kp, pp in zip(out.frames[k][f], out.periods[k][f], strict=True)
            ]
            res[k] = (round(min(ls), 1), round(max(ls), 1))
    return res


# ---- Tests -------------------------------------------------------------------


@watchdog.test()
async def photos_back_to_back(dut) -> None:  # noqa: ANN001
    """REQ-KP-1..6: photographs and the margin frame back to back; every field exact.

    Also the timing: the lag of each keypoint's exit behind its row, in input lines.
    """
    W, H = build.params()["W"], build.params()["H"]
    rng = np.random.default_rng(5)
    mf = margin_frame(W, H, rng)
    frames = [Frame(ddv.photo(n, W, H), n) for n in ddv.PHOTOS[:3]]
    frames.append(Frame(mf, "margins, one row of spots, a ridge"))
    sch, out = await run(dut, frames)
    check_complete(dut, sch, out)
    dut._log.info("exit lag behind r << k, input lines, per octave: %s", lags(sch, out))
    for f in range(len(frames)):
        starts = [out.done_periods[k][f] - sch.sent[f].last for k in range(N_OCT)]
        dut._log.info("frame %d: frame_done_o %s periods after its last pixel", f, starts)
    assert out.overflow == [0] * N_OCT, out.overflow
    # the corners the synthetic frame is for
    want = model_keypoints(mf, THR)
    pols = {kp[6] for k in range(2) for kp in want[k]}
    assert pols == {0, 1}, pols
    rows = [kp[1] for kp in want[0]]
    assert max(rows.count(r) for r in rows) >= 5, "no row with several keypoints"
    on_margin = [
        (k, kp) for k in range(2) for kp in want[k]
        if constants.MARGIN[kp[0]] in (kp[1], kp[2])
        or kp[1] == (H >> k) - 1 - constants.MARGIN[kp[0]]
        or kp[2] == (W >> k) - 1 - constants.MARGIN[kp[0]]
    ]  # fmt: skip
    dut._log.info("keypoints on a margin: %s", on_margin)
    assert on_margin, "no keypoint on a margin"
    assert edge_rejected(mf, THR) > 0, "the ridge is not rejected by the edge test"


@watchdog.test()
async def contrast_at_threshold(dut) -> None:  # noqa: ANN001
    """REQ-KP-2: the threshold at a keypoint's |v| keeps it, one above drops it."""
    W, H = build.params()["W"], build.params()["H"]
    grey = ddv.photo("astronaut", W, H)
    kps = model_keypoints(grey, THR)[0]
    t = abs(sorted(kps, key=lambda kp: abs(kp[5]))[len(kps) // 2][5])
    gap = DRAIN_ROWS * W
    items = [Frame(grey, f"threshold {t}"), Idle(gap), Frame(grey, f"threshold {t + 1}")]
    sch0 = ddv.schedule(items, W, H)
    change = sch0.sent[0].last + gap // 2
    assert any(abs(kp[5]) == t for kp in kps)
    # the first frame runs at t: set it before the frame starts
    sch, out = await run(dut, items, thr_at={0: t, change: t + 1})
    check_complete(dut, sch, out, thr=[t, t + 1])
    a, b = out.frames[0][0], out.frames[0][1]
    assert any(abs(kp[5]) == t for kp in a) and not any(abs(kp[5]) == t for kp in b)


@watchdog.test()
async def idle_cuts_resets(dut) -> None:  # noqa: ANN001
    """Robustness: idle input, an early sof (frame abandoned), resets in mid-frame.

    Every complete frame exact after each; an abandoned frame leaves at most
    one segment; a reset drops the open frame; nothing hangs.
    """
    W, H = build.params()["W"], build.params()["H"]
    rng = np.random.default_rng(9)
    n = W * H
    ph = [ddv.photo(name, W, H) for name in ddv.PHOTOS]
    items = [
        Frame(ph[0], "30 % idle", ddv.gaps(n, rng, 0.3)),
        Frame(ph[1], "cut mid-frame", n=W * (H // 2) + 7),
        Frame(ph[2], "complete after the cut"),
        Frame(ph[3], "cut late, in the detection rows", n=W * (H - 20)),
        Frame(ph[4], "complete after the late cut, idle bursts", ddv.gaps(n, rng, 0.05, 800)),
        Idle(DRAIN_ROWS * W),
        Frame(ph[0], "reset mid-frame", n=W * (H // 2)),
        Reset(3),
        Frame(ph[1], "clean after the reset"),
        Idle(DRAIN_ROWS * W),
        Frame(ph[2], "reset in the detection tail"),
        Idle(8 * W),
        Reset(2),
        Frame(ph[3], "clean after the second reset"),
    ]
    sch, out = await run(dut, items)
    check_complete(dut, sch, out)
    dut._log.info("keypoints dropped at the resets per octave: %s", out.dropped_at_reset)


@watchdog.test()
async def overflow_burst(dut) -> None:  # noqa: ANN001
    """FIFO full: kp_ready_i low through a burst frame counts the lost keypoints, no hang.

    With the output stalled the block keeps FifoDepth + 2 keypoints (the FIFO,
    the refinement, the output register): the model's first ones, in order;
    overflow_o counts the rest exactly; the frame still ends with frame_done_o
    and the next frame, output free, is exact.
    """
    W, H = build.params()["W"], build.params()["H"]
    depth = build.params()["FifoDepth"]
    grey = burst_frame(W, H)
    want = model_keypoints(grey, THR)[0]
    assert len(want) > depth + 2, len(want)
    items = [Frame(grey, "burst, output stalled"), Idle(DRAIN_ROWS * W), Frame(grey, "burst")]
    sch0 = ddv.schedule(items, W, H)
    release = sch0.sent[1].first - DRAIN_ROWS * W // 2
    _, out = await run(dut, items, ready=lambda p: 0xE if p < release else 0xF)
    kept = depth + 2
    assert out.frames[0][0] == want[:kept], (out.frames[0][0][:4], want[:4])
    assert out.overflow[0] == len(want) - kept, (out.overflow, len(want))
    assert out.frames[0][1] == want, "the frame after the burst"
    dut._log.info("burst: %d keypoints, %d lost", len(want), out.overflow[0])
    # the rate: the same burst with the output free loses nothing
    rows = [kp[1] for kp in want]
    dut._log.info("burst rows: %s", {r: rows.count(r) for r in set(rows)})


@watchdog.test()
async def deep_octaves(dut) -> None:  # noqa: ANN001
    """REQ-KP-1..5 in octaves 2 and 3 (256x256): spots at their margins, refined X, Y."""
    W, H = build.params()["W"], build.params()["H"]
    rng = np.random.default_rng(21)
    spots: list[tuple[float, float, float, float]] = []
    for k in (2, 3):
        f = 1 << k
        for m in constants.MARGIN.values():
            s = 1.6 * (m / 12.0) * f * 0.8
            for y, x in ((m + 0.3, m + 0.4), ((H >> k) - 1 - m - 0.4, (W >> k) - 1 - m + 0.3)):
                spots.append((y * f, x * f, s, float(rng.choice([-110, 110]))))
    grey = blobs(W, H, spots)
    want = model_keypoints(grey, THR)
    dut._log.info("model keypoints per octave: %s", [len(w) for w in want])
    assert want[2] and want[3], "no keypoint in octaves 2 and 3"
    photo = ddv.photo("astronaut", W, H)
    sch, out = await run(dut, [Frame(grey, "spots of octaves 2, 3"), Frame(photo, "astronaut")])
    check_complete(dut, sch, out)
    dut._log.info("exit lag behind r << k, input lines, per octave: %s", lags(sch, out, 1))


#: The 128x64 testcases.  All run nightly, in make test-slow and in the block's
#: regression entry sift_detect_small (the same build and testcases, dv/testlist.yaml):
#: their build is most of their time, and make test reaches the detector through
#: the keypoint core's photographs (test_sift_core.py).
SMALL_TESTS = ("photos_back_to_back", "idle_cuts_resets", "overflow_burst")
SMALL_NIGHTLY = ("contrast_at_threshold",)


def _small(tests: tuple[str, ...]) -> None:
    ddv.prepare_photos(SMALL["W"], SMALL["H"])
    build.run(
        TOP, SRCS, "test_sift_detect", DV, {**SMALL, "FifoDepth": 16},
        testcase=list(tests), n_tests=len(tests),
    )  # fmt: skip


@pytest.mark.slow
def test_sift_detect_small() -> None:
    """REQ-KP-1..6 at 128x64: photographs, margin spots, idle input, early starts,
    resets, overflow."""
    _small(SMALL_TESTS)


@pytest.mark.slow
def test_sift_detect_small_contrast() -> None:
    """REQ-KP-2 at 128x64: the threshold at a keypoint's |v| keeps it, one above drops it."""
    _small(SMALL_NIGHTLY)


@pytest.mark.slow
def test_sift_detect_deep_octaves() -> None:
    """REQ-KP-1..5 in octaves 2 and 3 at 256x256."""
    ddv.prepare_photos(TALL["W"], TALL["H"])
    build.run(
        TOP, SRCS, "test_sift_detect", DV, {**TALL, "FifoDepth": 16},
        testcase="deep_octaves", n_tests=1,
    )  # fmt: skip


@pytest.mark.parametrize("k", range(N_OCT))
@pytest.mark.parametrize(("w", "h"), [(2048, 1088), (128, 64)])
def test_lint(w: int, h: int, k: int) -> None:
    """Verilator -Wall clean for every octave at the largest and the smallest size."""
    build.lint("sift_detect", DETECT_SRCS, {"W": w, "H": h, "K": k})


def test_lint_tb() -> None:
    """The wrapper (pyramid and four detectors) lints clean too."""
    build.lint(TOP, SRCS, SMALL)


def test_pkg_matches_model() -> None:
    """sift_kp_pkg.sv: margins, EDGE_R and the layer leads equal the model's constants."""
    text = re.sub(r"//[^\n]*", "", PKG.read_text())
    ints = {
        m[1]: m[2] for m in re.finditer(r"localparam\s+int\s+unsigned\s+(\w+)\s*=\s*([^;]+);", text)
    }
    for i, m in constants.MARGIN.items():
        assert int(ints[f"Margin{i}"]) == m, (i, ints[f"Margin{i}"], m)
    assert int(ints["EdgeR"]) == constants.EDGE_R
    radii = {i: (len(constants.K_LAYER[i]) - 1) // 2 for i in constants.K_LAYER}
    for j in range(4):
        lead = sum(int(t) for t in ints[f"Lead{j}"].split("+"))
        assert lead == sum(radii[i] for i in range(j + 2, 6)), (j, lead)
