"""sift_core: the keypoint stream bit-exact with the model, behind the RTL pyramid.

REQ-KP-1..7, REQ-ORI-1..5, REQ-DESC-1..4, REQ-REC-1, REQ-KPS-1, REQ-KPS-4:
``sift_core_tb`` (dog_pyramid into sift_core) takes grey frames of real
photographs and patterns; every beat (SOF, each record with its score, EOF
with the frame's flags) equals ``siftqual.model.keypoint_stream`` in order.
Dense noise runs the credit rule past its depth (records dropped, counted,
KP_OVERFLOW in the EOF); back-pressure on the output changes nothing but the
timing.  The constants of sift_core_pkg equal the model's.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from siftqual.dut.dv import build, watchdog
from siftqual.dut.sift.dv import sift_dv
from siftqual.ground import sources as manifest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "sift_core_tb"
SRCS = manifest.sources("siftqual:sift:core_tb")
CORE_SRCS = manifest.sources("siftqual:sift:core")
PKG = DV.parent / "rtl" / "sift_core_pkg.sv"


def _clock_bound(frames: int, w: int, h: int) -> int:
    # A frame of pixels, the pyramid's tail, the last octave's windows and engines.
    return frames * (w * h + 64 * w) + 200_000


async def _start(dut) -> None:  # noqa: ANN001
    from siftqual.dut.dv import clock

    await clock.start(dut, clock.PULSE, ("s_valid_i", "s_data_i", "s_sof_i", "kp_ready_i"))


@watchdog.test()
async def stream(dut) -> None:  # noqa: ANN001
    """Every beat of every frame equals the model's, output always ready."""
    greys, _ = sift_dv.load_case()
    n, h, w = greys.shape
    watchdog.expect(_clock_bound(n, w, h), f"{n} frames")
    await _start(dut)
    got = await sift_dv.run(dut)
    sift_dv.check(got, sift_dv.expected())


@watchdog.test()
async def stream_back_pressure(dut) -> None:  # noqa: ANN001
    """The same beats with the output ready a third of the time."""
    greys, _ = sift_dv.load_case()
    n, h, w = greys.shape
    watchdog.expect(3 * _clock_bound(n, w, h), f"{n} frames, back-pressure")
    await _start(dut)
    got = await sift_dv.run(dut, ready_share=0.33, seed=5)
    sift_dv.check(got, sift_dv.expected())


@watchdog.test()
async def idle_input(dut) -> None:  # noqa: ANN001
    """REQ-SYS-2, REQ-KP-6: a quarter of the input periods idle, long gaps between
    frames: the same beats."""
    greys, _ = sift_dv.load_case()
    n, h, w = greys.shape
    watchdog.expect(3 * _clock_bound(n, w, h), f"{n} frames, idle input")
    await _start(dut)
    script = [sift_dv.Send(i, idle=0.25, gap=5 * w * h if i else 0) for i in range(n)]
    got = await sift_dv.run(dut, script)
    sift_dv.check(got, sift_dv.expected())


@watchdog.test()
async def reset_mid_frame(dut) -> None:  # noqa: ANN001
    """REQ-KPS-1: a reset in the middle of frame 0 cuts it (its beats so far are the
    model's, no EOF); the next frame, counted from 0 again, is exact."""
    greys, _ = sift_dv.load_case()
    _n, h, w = greys.shape
    watchdog.expect(2 * _clock_bound(2, w, h), "reset in mid-frame")
    await _start(dut)
    script = [sift_dv.Send(0), sift_dv.Send(0, n=w * h // 2), sift_dv.Reset(), sift_dv.Send(1)]
    got = await sift_dv.run(dut, script, eofs_wanted=2)
    first = sift_dv.frame_beats(0, 0, 1)
    sift_dv.check(got[: len(first)], first)
    rest = got[len(first) :]
    cut = sift_dv.check_cut(rest, sift_dv.frame_beats(0, 1, 2))
    assert all(b.kind != sift_dv.EOF for b in rest[:cut]), "the cut frame ended with an EOF"
    sift_dv.check(rest[cut:], sift_dv.frame_beats(1, 0, 1))


@watchdog.test()
async def early_sof(dut) -> None:  # noqa: ANN001
    """REQ-DOG-6, REQ-KP-7: a frame cut by the next one's start ends with KP_OVERFLOW
    after some of its own records; the next frame is exact."""
    greys, _ = sift_dv.load_case()
    _n, h, w = greys.shape
    watchdog.expect(2 * _clock_bound(2, w, h), "early start")
    await _start(dut)
    script = [sift_dv.Send(0, n=w * h * 3 // 4), sift_dv.Send(1)]
    got = await sift_dv.run(dut, script, eofs_wanted=2)
    cut = sift_dv.check_cut(got, sift_dv.frame_beats(0, 0, 1))
    assert got[cut - 1].kind == sift_dv.EOF, "the cut frame has no EOF"
    sift_dv.check(got[cut:], sift_dv.frame_beats(1, 1, 2))


@watchdog.test()
async def lost_windows(dut) -> None:  # noqa: ANN001
    """REQ-KP-7: an output held back beyond the reorder store's depth, with rings of
    the least depth, loses windows: each frame is the model's records less some, in
    order, and a frame short of the model's ends flagged KP_OVERFLOW."""
    greys, meta = sift_dv.load_case()
    n, h, w = greys.shape
    watchdog.expect(4 * _clock_bound(n, w, h), f"{n} frames, short rings, output held")
    await _start(dut)
    got = await sift_dv.run(dut, ready_share=0.03, seed=9)
    lost = int(dut.lost_o.value)
    assert lost != 0, "no window was lost: the case does not test the loss"
    eofs = [i for i, b in enumerate(got) if b.kind == sift_dv.EOF]
    assert len(eofs) == n, f"{len(eofs)} EOFs for {n} frames"
    start = short = 0
    for f, end in enumerate(eofs):
        want = [sift_dv.Beat(*b) for b in meta["beats"][f]]
        frame = got[start : end + 1]
        keys = [(b.data, b.score) for b in want[1:-1]]
        at = 0
        for b in frame[1:-1]:
            assert (b.data, b.score) in keys[at:], f"frame {f}: a record not among the model's next"
            at = keys.index((b.data, b.score), at) + 1
        sift_dv.check(frame[:1], want[:1])
        if len(frame) != len(want):
            short += 1
            assert frame[-1].data == want[-1].data | sift_dv.KP_OVERFLOW, (
                f"frame {f} lost records without KP_OVERFLOW in its EOF"
            )
        else:
            sift_dv.check(frame[-1:], want[-1:])
        start = end + 1
    assert short != 0, f"{lost} windows lost and no frame short of the model's"


def _photo(name: str, w: int, h: int) -> np.ndarray:
    from siftqual.dut.dog.dv.dog_dv import grey_photo

    return grey_photo(name, w, h)


#: Engines per octave of the simulated builds: few, so that the build is quick
#: and the credit rule acts on small frames too (the model takes the same).
ENGINES = (2, 1, 1, 1)


def _run_case(
    name: str, frames: list[np.ndarray], testcase: str | list[str], flags: int = 0,
    engines: tuple[int, ...] = ENGINES, extra: dict[str, int] | None = None,
) -> None:  # fmt: skip
    h, w = frames[0].shape
    path = sift_dv.write_case(name, frames, flags, 8, engines)
    params = {"W": w, "H": h, **{f"NE{k}": n for k, n in enumerate(engines)}, **(extra or {})}
    build.run(TOP, SRCS, "test_sift_core", DV, params, testcase=testcase,
              extra_env={sift_dv.CASE_ENV: str(path)})  # fmt: skip


def _photos_256x128() -> list[np.ndarray]:
    return [_photo(p, 256, 128) for p in ("astronaut", "coffee")]


def test_photographs() -> None:
    """REQ-KP-1..7, REQ-ORI-1..5, REQ-DESC-1..4, REQ-REC-1, REQ-KPS-4: photographs at
    256x128 back to back: bit-exact."""
    _run_case("photos-256x128", _photos_256x128(), "stream", flags=0x11)


@pytest.mark.slow
def test_photographs_cut() -> None:
    """REQ-KPS-1, REQ-KP-7: the same build and frames, a reset in mid-frame and an
    early start: the cut frame's records are the model's, the next frame is exact."""
    _run_case("photos-256x128", _photos_256x128(), ["reset_mid_frame", "early_sof"], flags=0x11)


@pytest.mark.slow
def test_dense_noise_and_back_pressure() -> None:
    """REQ-KP-7, REQ-SYS-2: a burst beyond the credit drops the model's keypoints,
    flagged; the output's back-pressure and idle input change nothing."""
    w, h = 128, 64
    rng = np.random.default_rng(11)
    noise = rng.integers(0, 256, (h, w), dtype=np.uint8)
    blocks = np.kron(rng.integers(0, 2, (h // 4, w // 4)) * 255, np.ones((4, 4))).astype(np.uint8)
    frames = [noise, blocks, _photo("chelsea", w, h)]
    cases = ["stream", "stream_back_pressure", "idle_input"]
    _run_case("dense-128x64", frames, cases, engines=(1, 1, 1, 1))


@pytest.mark.slow
def test_lost_windows_flag_the_frame() -> None:
    """REQ-KP-7: with NR = 38 (a keypoint may wait one row), a reorder store of two
    keypoints and the output ready 3 % of the time, noise frames lose windows; the
    frames say so with KP_OVERFLOW."""
    # 256 columns: at 128 one engine's credit (112 cycles a row, 448 deep) holds no
    # keypoint of octave 0 or 1 (1,215 cycles at least), and nothing would be lost.
    w, h = 256, 128
    rng = np.random.default_rng(23)
    frames = [rng.integers(0, 256, (h, w), dtype=np.uint8) for _ in range(2)]
    extra = {"NR": 38, "ResDepth": 4}
    _run_case("lost-256x128", frames, "lost_windows", engines=(4, 2, 1, 1), extra=extra)


@pytest.mark.slow
def test_vga() -> None:
    """REQ-KP-1..7, REQ-ORI-1..5, REQ-DESC-1..4, REQ-KPS-1: photographs at 640x480 with
    4, 2, 1, 1 engines, bit-exact."""
    w, h = 640, 480
    frames = [_photo(p, w, h) for p in ("rocket", "chelsea")]
    _run_case("photos-640x480", frames, "stream", engines=(4, 2, 1, 1))


@pytest.mark.slow
def test_full_size() -> None:
    """REQ-KP-1..7, REQ-DESC-1..4, REQ-KPS-1: a photograph at 2048x1088 with the default
    12, 8, 4, 2 engines, bit-exact and nothing dropped."""
    from siftqual.model.constants import DEFAULT_ENGINES

    w, h = 2048, 1088
    path = sift_dv.write_case("photo-2048x1088", [_photo("coffee", w, h)], 0, 8, DEFAULT_ENGINES)
    with np.load(path) as z:
        assert json.loads(bytes(z["meta"]).decode())["drops"] == [[0, 0, 0, 0]]
    build.run(TOP, SRCS, "test_sift_core", DV, {"W": w, "H": h}, testcase="stream",
              extra_env={sift_dv.CASE_ENV: str(path)})  # fmt: skip


def test_lint() -> None:
    """Verilator -Wall clean at the smallest size and at the default 2048x1088 with 26 engines."""
    build.lint("sift_core", CORE_SRCS, {"W": 128, "H": 64, "NE0": 2, "NE1": 1, "NE2": 1, "NE3": 1})
    build.lint("sift_core", CORE_SRCS, {})


def test_package_matches_the_model() -> None:
    """sift_core_pkg's costs, emission lag, credit shares and flag bit are the model's."""
    from siftqual.model import constants as c
    from siftqual.model.engine_budget import keypoint_cost

    text = PKG.read_text()
    pattern = r"\{2'd(\d), 2'd(\d)\}: return CostW'\((\d+)\)"
    costs = {(int(m[1]), int(m[2]) - 1): int(m[3]) for m in re.finditer(pattern, text)}
    default = int(re.search(r"default:\s+return CostW'\((\d+)\)", text)[1])
    costs[(3, 1)] = default
    assert costs == {k: keypoint_cost(*k) for k in c.WINDOW_GEOMETRY}
    assert f"EmitLag = {c.EMIT_LAG};" in text
    assert f"CopyShareQ3 = {c.COPY_SHARE_Q3};" in text
    assert f"DepthRows = {c.BUDGET_DEPTH_ROWS};" in text
    assert "ENGINE_FIXED_CYCLES" in text and c.ENGINE_FIXED_CYCLES == 512
    core = (DV.parent / "rtl" / "sift_core.sv").read_text()
    for k, ne in enumerate(c.DEFAULT_ENGINES):
        assert f"parameter int unsigned NE{k} = {ne}," in core
