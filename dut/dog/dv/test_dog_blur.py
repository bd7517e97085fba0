"""dog_blur alone: one blur of REQ-DOG-4 with each kernel of REQ-DOG-3, against scipy.

The oracle is independent of the model's cv2 path: ``scipy.ndimage.correlate1d``
in int64 with ``mode="nearest"`` (border replicated), vertical then
horizontal, then ``(S + 2^(shift-1)) >> shift``, with the taps of
``siftqual/model/constants.py``.  dog_blur_tb.sv puts the six blurs side by
side on one input stream: K_init on the low 8 bits with shift 16, K_1..K_5
on all 12 bits (0..4095, beyond the U8.4 range the pyramid feeds) with
shift 20.  Every output of every blur is checked with its row and column,
and the centre output (the input at the output's position, from which the
octave forms the DoG) too; frames come back to back, with random idle
cycles and after a gap, at 16x8 (the smallest octave: octave 3 of 128x64,
lower than K_5's 13 taps) and at an odd 21x11.

The stimulus and the oracle's values are made on the pytest side and reach
the simulator as a JSON file: numpy and scipy take seconds to import in its
embedded interpreter, which then only drives, reads and compares.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.ground import sources as manifest
from siftqual.ground.paths import REPO_ROOT

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "dog_blur_tb"
SRCS = [*manifest.sources("siftqual:dog:pyramid"), DV / "dog_blur_tb.sv"]
#: What dog_blur needs: linted alone, dog_pkg's constants would all be unused.
OWN = [p for p in SRCS if p.stem in ("dog_ring", "dog_mac", "dog_vpass", "dog_hpass", "dog_blur")]
SIZES = [(16, 8), (21, 11)]
NAMES = ("K_init", "K_1", "K_2", "K_3", "K_4", "K_5")
INPUTS = ("s_valid_i", "s_data_i", "s_sof_i")
CASE_ENV = "DOG_BLUR_CASE"


def _kernels() -> list[tuple[tuple[int, ...], int, int]]:
    """(taps, input bits, shift) of blur b = 0..5 of dog_blur_tb."""
    from siftqual.model.constants import K_INIT, K_LAYER

    return [(K_INIT, 8, 16), *((K_LAYER[i], 12, 20) for i in range(1, 6))]


def make_case(W: int, H: int) -> Path:
    """The stimulus and each blur's expected (value, centre, row, col), as a JSON file."""
    import numpy as np
    from scipy.ndimage import correlate1d

    rng = np.random.default_rng(W * H)
    top = 4095
    y, x = np.mgrid[0:H, 0:W]
    imgs = [np.full((H, W), top), np.zeros((H, W), np.int64), ((x + y) % 2) * top, (x % 2) * top]
    for d in range(min(7, H)):  # every distance from each border a kernel clamps at
        imp = np.zeros((H, W), np.int64)
        imp[d, (3 * d + 1) % W] = imp[H - 1 - d, (5 * d + 2) % W] = top
        imp[(2 * d + 1) % H, d] = imp[(3 * d + 2) % H, W - 1 - d] = top
        imgs.append(imp)
    imgs += [rng.integers(0, top + 1, (H, W)) for _ in range(6)]
    valid: list[int] = []
    data: list[int] = []
    sof: list[int] = []
    for f, img in enumerate(imgs):
        if f == len(imgs) - 1:
            valid += [0] * (3 * W)  # a gap: the last frame after the tails ran alone
            data += [0] * (3 * W)
            sof += [0] * (3 * W)
        for j, v in enumerate(img.ravel().tolist()):
            # The last four frames with random idle cycles before their pixels.
            idle = int(rng.geometric(0.6) - 1) if f >= len(imgs) - 4 and j else 0
            valid += [0] * idle + [1]
            data += [0] * idle + [int(v)]
            sof += [0] * idle + [int(j == 0)]
    expect = []
    for taps, in_w, shift in _kernels():
        k = np.asarray(taps, np.int64)
        rows = []
        for img in imgs:
            xin = img.astype(np.int64) & ((1 << in_w) - 1)
            s = correlate1d(correlate1d(xin, k, axis=0, mode="nearest"), k, 1, mode="nearest")
            g = (s + (1 << (shift - 1))) >> shift
            rows.append(np.stack([g, xin, y, x], axis=2).reshape(-1, 4))
        expect.append(np.concatenate(rows).tolist())
    path = REPO_ROOT / "build" / "dog_dv" / f"blur-{W}x{H}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    case = {"W": W, "H": H, "valid": valid, "data": data, "sof": sof, "expect": expect}
    path.write_text(json.dumps(case))
    return path


@watchdog.test()
async def every_kernel(dut) -> None:  # noqa: ANN001
    """REQ-DOG-3, REQ-DOG-4: extremes, border impulses, random frames; every value of each blur."""
    case = json.loads(Path(os.environ[CASE_ENV]).read_text())
    W, H, n_in = case["W"], case["H"], len(case["valid"])
    drain = 8 * W + 64  # K_5's bottom 6 rows come after the last pixel
    watchdog.expect(watchdog.bound(n_in + drain), "the frames of every blur")
    await clock.start(dut, clock.PULSE, INPUTS)
    nb = len(case["expect"])
    recs: list[list[list[int]]] = [[] for _ in range(nb)]
    rw, cw = (H - 1).bit_length(), (W - 1).bit_length()
    fields = [(dut.m_data_o, 12), (dut.m_centre_o, 12), (dut.m_row_o, rw), (dut.m_col_o, cw)]
    for t in range(n_in + drain):
        await FallingEdge(dut.clk_i)
        v = int(dut.m_valid_o.value)
        if v:
            words = [(int(h.value), w) for h, w in fields]
            for b in range(nb):
                if v >> b & 1:
                    recs[b].append([(word >> (w * b)) & ((1 << w) - 1) for word, w in words])
        assert not int(dut.err_sof_o.value), f"err_sof_o at period {t}: no frame was cut"
        if t < n_in:
            dut.s_valid_i.value, dut.s_data_i.value = case["valid"][t], case["data"][t]
            dut.s_sof_i.value = case["sof"][t]
        else:
            dut.s_valid_i.value = 0
    for b, (got, want) in enumerate(zip(recs, case["expect"], strict=True)):
        for j, (g, e) in enumerate(zip(got, want, strict=False)):
            if g != e:
                f, pos = divmod(j, W * H)
                raise AssertionError(
                    f"{NAMES[b]} frame {f} row {pos // W} col {pos % W}: RTL (value, centre, row, "
                    f"col) {g}, oracle {e}"
                )
        assert len(got) == len(want), f"{NAMES[b]}: {len(got)} values, {len(want)} due"


def test_dog_blur() -> None:
    """REQ-DOG-3, REQ-DOG-4: dog_blur with K_init and K_1..K_5 against scipy's integer blur."""
    for W, H in SIZES:
        env = {CASE_ENV: str(make_case(W, H))}
        build.run(TOP, SRCS, "test_dog_blur", DV, {"W": W, "H": H}, extra_env=env, n_tests=1)


def _parameters(b: int) -> dict[str, object]:
    """dog_blur's own parameters for blur ``b`` at 2048x1088: the half kernel, centre first."""
    taps, in_w, shift = _kernels()[b]
    r = len(taps) // 2
    half = sum(t << (10 * u) for u, t in enumerate(taps[r:]))
    return {"W": 2048, "H": 1088, "R": r, "InW": in_w, "TapW": 10,
            "Taps": f"{10 * (r + 1)}'h{half:x}", "Shift": shift, "OutW": 12}  # fmt: skip


def test_lint() -> None:
    """Verilator -Wall clean: dog_blur alone with each kernel (REQ-DOG-3)."""
    for b in range(len(NAMES)):
        build.lint("dog_blur", OWN, _parameters(b))
