"""sift_engine: orientations and descriptors bit for bit (REQ-ORI-1..5, REQ-DESC-1..4).

The windows are cut from real photographs' Gaussian layers (the bench's
photographs as the front end delivers them, through the model's pyramid and
detector) at real keypoints of every layer and scale step, with and without
a second orientation, and from synthetic patches: flat (zero gradient), a
mirror-symmetric ramp (two equal histogram maxima: a tie), a cone (a nearly
flat histogram), a single bright pixel (four samples: the quantiser
saturates at 8191) and uniform 12-bit noise.  Layer 1 and 2 windows carry
random garbage outside the rows and columns their widest disc uses, and the
banks that hold no patch row carry garbage too; every job has a random bank
base, and the two slots alternate.

The expected values are the model's ``_describe_window`` (for real
keypoints on the photograph's layer itself, so garbage around the used part
must not matter).  Every field of every result is compared: tag, theta,
second, last and the 136 values (the first differing index is named).

Timing: while res_ready_i stays high, a job posted to an idle engine
(busy_o low) presents its last result ``engine_latency`` cycles after the
post, and a job queued behind another presents its last result
``engine_cycles(layer, step, has2)`` after the one before it
(sift_pkg.sv, gen_sift_pkg.engine_cycles).  Then the same jobs again under
random back-pressure on res_ready_i, values only.

The windows are prepared on the pytest side and reach the simulator as a
JSON file (importing numpy there costs seconds).
"""

from __future__ import annotations

import json
import os
import random
from pathlib import Path
from typing import Any

import pytest
from cocotb.simtime import get_sim_time
from cocotb.triggers import FallingEdge

from siftqual.dut.dv import build, clock, watchdog
from siftqual.dut.sift.dv import gen_sift_pkg
from siftqual.ground import sources as manifest
from siftqual.ground.paths import REPO_ROOT

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DV = Path(__file__).resolve().parent
TOP = "sift_engine"
SRCS = manifest.sources("siftqual:sift:engine")
JOBS_ENV = "SIFT_ENGINE_JOBS"
NR = 44
PATCH = gen_sift_pkg.PATCH
C = gen_sift_pkg.CENTRE
#: The bench photographs, at a size that keeps the pyramid quick.
WIDTH, HEIGHT = 320, 240
#: The bench's photographs (siftqual/bench/dog.py PHOTOS), as the front end makes them grey.
PHOTOS = ("astronaut", "coffee", "rocket")
#: Real keypoints per window and per has2 value.
PER_KIND = 2


def _garbage_outside(patch: Any, half: int, rng: Any) -> Any:
    """``patch`` with random 12-bit values outside the centre square of half side ``half``."""
    import numpy as np

    out = rng.integers(0, 4096, patch.shape, dtype=np.int64)
    out[C - half : C + half + 1, C - half : C + half + 1] = patch[
        C - half : C + half + 1, C - half : C + half + 1
    ]
    return out


def _synthetic() -> list[tuple[str, Any]]:
    """(name, 37 x 37 patch) of the corner cases."""
    import numpy as np

    yy, xx = np.mgrid[0:PATCH, 0:PATCH]
    rng = np.random.default_rng(5)
    pixel = np.zeros((PATCH, PATCH), np.int64)
    pixel[C, C] = 4080
    dim = np.full((PATCH, PATCH), 1000, np.int64)
    dim[C, C] = 1003
    return [
        ("flat", np.full((PATCH, PATCH), 2000, np.int64)),
        ("zero", np.zeros((PATCH, PATCH), np.int64)),
        ("tie", 60 * np.abs(xx - C)),
        ("cone", np.rint(4000 - 110 * np.hypot(yy - C, xx - C)).astype(np.int64)),
        ("pixel", pixel),
        ("dim pixel", dim),
        ("noise", rng.integers(0, 4096, (PATCH, PATCH), dtype=np.int64)),
        ("noise max", rng.choice(np.array([0, 4095]), (PATCH, PATCH))),
    ]


def _job(name: str, layer: int, t: int, patch: Any, d: Any, rng: random.Random) -> dict[str, Any]:
    has2 = bool(d.has2[0])
    return {
        "name": name,
        "layer": layer,
        "step": t + 1,
        "base": rng.randrange(NR),
        "patch": [[int(v) for v in row] for row in patch],
        "theta_k": int(d.theta_k[0]),
        "has2": has2,
        "theta2": int(d.theta2[0]),
        "desc": [int(v) for v in d.desc[0]],
        "desc2": [int(v) for v in d.desc2[0]],
        "cycles": gen_sift_pkg.engine_cycles(layer, t + 1, has2),
        "latency": gen_sift_pkg.engine_latency(layer, t + 1, has2),
    }


def make_jobs() -> list[dict[str, Any]]:
    """Every window at real keypoints (with and without has2) and the corner cases."""
    import numpy as np

    from siftqual.dut.dog.dv.dog_dv import grey_photo
    from siftqual.model.config import PipelineConfig
    from siftqual.model.constants import DESC_GEOMETRY
    from siftqual.model.descriptor import _describe_window, layer_window
    from siftqual.model.keypoints import detect
    from siftqual.model.pyramid import build_pyramid

    rng = random.Random(11)
    nrng = np.random.default_rng(13)
    wins = {key: layer_window(*key) for key in DESC_GEOMETRY}
    found: dict[tuple[int, int, bool], list[dict[str, Any]]] = {}
    for grey in [grey_photo(p, WIDTH, HEIGHT) for p in PHOTOS]:
        octaves = build_pyramid(grey)
        det = detect(octaves, PipelineConfig().contrast_threshold, WIDTH, HEIGHT)
        for n in range(len(det)):
            layer, t = int(det.layer[n]), int(det.step[n])
            k, r, c = int(det.octave[n]), int(det.r[n]), int(det.c[n])
            g = octaves[k].gauss[layer]
            d = _describe_window(g, wins[(layer, t)], np.array([r]), np.array([c]))
            kind = (layer, t, bool(d.has2[0]))
            if len(found.setdefault(kind, [])) >= PER_KIND:
                continue
            padded = np.pad(g.astype(np.int64), C, constant_values=-1)
            patch = padded[r : r + PATCH, c : c + PATCH].copy()
            if layer < 3:  # garbage beyond the layer's widest disc and its gradient pixel
                patch = _garbage_outside(patch, DESC_GEOMETRY[(layer, 1)][0] + 1, nrng)
            patch = np.where(patch < 0, nrng.integers(0, 4096, patch.shape), patch)
            found[kind].append(_job(f"keypoint {kind} at {k},{r},{c}", layer, t, patch, d, rng))
    jobs = [j for kind in sorted(found) for j in found[kind]]
    for key in DESC_GEOMETRY:
        assert (key[0], key[1], False) in found, f"no keypoint without has2 in window {key}"
        assert (key[0], key[1], True) in found, f"no keypoint with has2 in window {key}"
    for i, (name, patch) in enumerate(_synthetic()):
        for key in ((1, -1), (2, 0), (3, 1))[i % 3 :] if name.startswith("noise") else ((3, 1),):
            d = _describe_window(patch, wins[key], np.array([C]), np.array([C]))
            jobs.append(_job(name, key[0], key[1], patch, d, rng))
    rng.shuffle(jobs)
    return jobs


class Bench:
    """Loader, job poster and result checker around one engine."""

    def __init__(self, dut: Any, jobs: list[dict[str, Any]], rng: random.Random) -> None:
        self.dut = dut
        self.jobs = jobs
        self.rng = rng
        self.posted: list[int] = []  #: cycle of each job's post
        self.last_at: list[int] = []  #: cycle of each job's last result
        self.idle_post: list[bool] = []  #: posted to an idle engine
        self.results = 0

    @property
    def cycle(self) -> int:
        return int(get_sim_time(unit="ns")) // clock.PERIOD_NS

    def data(self, job: dict[str, Any], col: int) -> int:
        """Bank b's value of patch column ``col``: patch row (b - base) mod NR, or garbage."""
        word = 0
        for b in range(NR):
            p = (b - job["base"]) % NR
            v = job["patch"][p][col] if p < PATCH else self.rng.getrandbits(12)
            word |= v << (12 * b)
        return word

    async def tick(self) -> None:
        await FallingEdge(self.dut.clk_i)

    async def load(self, idle_every: int, gaps: bool) -> None:
        """Every job; those of every other run of ``idle_every`` wait for an idle engine."""
        dut = self.dut
        for n, job in enumerate(self.jobs):
            wait_idle = (n // idle_every) % 2 == 1
            while not int(dut.load_ready_o.value) or (wait_idle and int(dut.busy_o.value)):
                await self.tick()
            for col in range(PATCH):
                while gaps and self.rng.random() < 0.2:
                    dut.win_we_i.value = 0
                    await self.tick()
                dut.win_we_i.value = 1
                dut.win_col_i.value = col
                dut.win_data_i.value = self.data(job, col)
                await self.tick()
            dut.win_we_i.value = 0
            self.idle_post.append(not int(dut.busy_o.value))
            dut.job_valid_i.value = 1
            dut.job_base_i.value = job["base"]
            dut.job_layer_i.value = job["layer"]
            dut.job_step_i.value = job["step"]
            dut.job_tag_i.value = n
            self.posted.append(self.cycle)
            await self.tick()
            dut.job_valid_i.value = 0

    async def check(self, p_ready: float) -> None:
        dut = self.dut
        for n, job in enumerate(self.jobs):
            want = [(job["theta_k"], 0, int(not job["has2"]), job["desc"])]
            if job["has2"]:
                want.append((job["theta2"], 1, 1, job["desc2"]))
            for theta, second, last, desc in want:
                while True:
                    ready = int(self.rng.random() < p_ready)
                    dut.res_ready_i.value = ready
                    if int(dut.res_valid_o.value) and ready:
                        break
                    await self.tick()
                what = f"job {n} ({job['name']}, layer {job['layer']} step {job['step']}), "
                what += f"result {second}"
                assert int(dut.res_tag_o.value) == n, f"{what}: tag {int(dut.res_tag_o.value)}"
                got = int(dut.res_theta_o.value)
                assert got == theta, f"{what}: theta {got}, expected {theta}"
                assert int(dut.res_second_o.value) == second, f"{what}: second"
                assert int(dut.res_last_o.value) == last, f"{what}: last"
                word = int(dut.res_desc_o.value)
                vals = [(word >> (13 * j)) & 0x1FFF for j in range(136)]
                if vals != desc:
                    j = next(i for i in range(136) if vals[i] != desc[i])
                    raise AssertionError(
                        f"{what}: descriptor differs first at {j}: {vals[j]}, expected {desc[j]}"
                        f" (RTL {vals[max(0, j - 2) : j + 3]}, model {desc[max(0, j - 2) : j + 3]})"
                    )
                if last:
                    self.last_at.append(self.cycle)
                self.results += 1
                await self.tick()
        dut.res_ready_i.value = 0


async def _run(dut: Any, p_ready: float, idle_every: int) -> Bench:
    import cocotb

    # pytest writes the jobs once; a regression job (no such file) makes them here.
    path = os.environ.get(JOBS_ENV)
    jobs = json.loads(Path(path).read_text()) if path else make_jobs()
    await clock.start(
        dut, clock.PULSE, ("win_we_i", "win_col_i", "win_data_i", "job_valid_i", "res_ready_i")
    )
    expected = sum(j["latency"] + 40 for j in jobs) / p_ready
    watchdog.expect(watchdog.bound(expected), f"{len(jobs)} jobs")
    bench = Bench(dut, jobs, random.Random(int(p_ready * 100) + 3))
    checker = cocotb.start_soon(bench.check(p_ready))
    await bench.load(idle_every, gaps=p_ready < 1)
    await checker
    return bench


@watchdog.test()
async def results_and_cycles(dut: Any) -> None:
    """REQ-ORI-1..5, REQ-DESC-1..4: every result bit for bit; engine_cycles and engine_latency."""
    bench = await _run(dut, 1.0, 6)
    jobs = bench.jobs
    assert bench.results == sum(1 + j["has2"] for j in jobs)
    lat = [bench.last_at[n] - bench.posted[n] for n in range(len(jobs))]
    idle_checked = queued_checked = 0
    for n, job in enumerate(jobs):
        if bench.idle_post[n]:
            assert lat[n] == job["latency"], f"job {n}: latency {lat[n]}, expected {job['latency']}"
            idle_checked += 1
        elif n > 0 and bench.posted[n] <= bench.last_at[n - 1] - gen_sift_pkg.NORM_CYCLES:
            gap = bench.last_at[n] - bench.last_at[n - 1]
            assert gap == job["cycles"], f"job {n}: {gap} cycles after job {n - 1}, expected"
            queued_checked += 1
    assert idle_checked >= 3 and queued_checked >= 3, (idle_checked, queued_checked)


@watchdog.test()
async def back_pressure(dut: Any) -> None:
    """REQ-DESC-4: the same results under random res_ready_i, held until taken."""
    bench = await _run(dut, 0.3, 1000)
    assert bench.results == sum(1 + j["has2"] for j in bench.jobs)


def test_package_is_generated() -> None:
    """The committed sift_pkg.sv is the generator's output from the model's tables."""
    assert gen_sift_pkg.PKG.read_text() == gen_sift_pkg.render(), (
        "sift_pkg.sv is stale: python -m siftqual.dut.sift.dv.gen_sift_pkg"
    )


@pytest.mark.slow  # also the block's nightly entry sift_engine; make test reaches the
# engines through the keypoint core's photographs (test_sift_core.py)
def test_sift_engine() -> None:
    """REQ-ORI-1..5, REQ-DESC-1..4: real and corner-case windows against the model."""
    path = REPO_ROOT / "build" / "sift_engine" / "jobs.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(make_jobs()))
    build.run(TOP, SRCS, "test_sift_engine", DV, extra_env={JOBS_ENV: str(path)}, n_tests=2)


@pytest.mark.parametrize("nr", [NR, 37, 64])
def test_lint(nr: int) -> None:
    """Verilator -Wall clean at the default ring and at others."""
    build.lint(TOP, SRCS, {"NR": nr})
