"""Writes dut/sift/rtl/sift_pkg.sv, the engine's tables, from the model.

The nine windows' radii and column heights (REQ-DESC-1, REQ-ORI-3), their
weights and rings by rho^2 (REQ-ORI-3, REQ-DESC-1, REQ-DESC-3) and the atan2q
thresholds (REQ-ORI-2) all come from ``siftqual.model`` (``layer_window``,
``ATAN_T``), so the tables live in one place.  ``python -m siftqual.dut.sift.dv.gen_sift_pkg``
rewrites the package; test_sift_engine.py checks the committed file equals
:func:`render`.

The walk: the engine makes its samples' offsets with counters, no offset
ROM.  A pass walks its disc (radius Ro for the orientation, R for the
descriptor) column by column, dx ascending and dy from -h(|dx|) to h(|dx|)
with h the column heights of ``disc_h``, behind two warm-up columns of one
sample each (dx = -r - 2, -r - 1, weight 0: they add nothing to any sum).  The
engine holds three window columns in registers and reads one new column a
clock, so the walk must move one column at a time; the warm-ups load the two
columns left of the first.  The weights come from a table by window and
rho^2 = dy^2 + dx^2, the sector angle phi from a second atan2q of (dy, dx).
:func:`walk` is the order; :func:`check_walk` proves it visits exactly the
model's samples.  The sums are exact integers, so the order does not change
a result.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from siftqual.model.descriptor import LayerWindow

PKG = Path(__file__).resolve().parents[1] / "rtl" / "sift_pkg.sv"

#: Patch side and centre (R = 17 plus the gradient pixel, REQ-KP-1).
PATCH = 37
CENTRE = 18
#: Pipeline depths of the engine (sift_engine.sv, sift_isqrt.sv, sift_atan2q.sv).
ISQRT_LAT = 13
ATAN_LAT = 12
#: Number of parallel dividers of the normalisation and their quotient bits.
N_DIV = 8
DESC_QW = 13
#: Fixed cycles of a job (engine_README.md, "Timing").  The orientation pass:
#: 18 clocks of the sample pipeline after its last issue, 2 of sift_ori's
#: accumulation, 1 start, 37 of Hs, 32 + 32 scans, 1 division start, 8 of
#: sift_div_round (QW 8), 1 theta_k, 1 hand-over, and the 1 idle clock between
#: jobs: 132.
#: A descriptor pass: 18 of the pipeline, 4 of sift_desc's stages: 22.
ORI_FIXED = 132
DESC_FIXED = 22
#: Normalisation, from the hand-over to res_valid_o: load and clip, 136 / N_DIV
#: clocks of S', one start, 136 / N_DIV rounds of one division (DESC_QW + 1
#: clocks); a job posted to an idle engine starts 2 clocks after its post,
#: and its hand-over is 2 clocks before the next job could start, so the
#: latency from the post is engine_cycles + NORM_CYCLES.
NORM_CYCLES = 1 + 136 // N_DIV + (136 // N_DIV) * (DESC_QW + 1) + 1


def windows() -> list[tuple[int, int]]:
    """(layer, t) in window-index order: index = 3 * (layer - 1) + t + 1."""
    from siftqual.model.constants import SCALE_STEPS

    return [(layer, t) for layer in (1, 2, 3) for t in SCALE_STEPS]


#: Warm-up columns ahead of each pass (sift_engine.sv, "Window columns").
WARMUP = 2
#: Stride of the weight table per window: rho^2 <= 17^2 + 19^2 (a warm-up's) < 320.
WTS_STRIDE = 320


def disc_h(radius: int, adx: int) -> int:
    """Height of the disc's column |dx| = adx: the largest dy with dy^2 + dx^2 <= r^2."""
    if adx > radius:
        return 0
    h = 0
    while (h + 1) ** 2 + adx * adx <= radius * radius:
        h += 1
    return h


def walk(radius: int) -> list[tuple[int, int]]:
    """(dy, dx) of one pass in the engine's order, the two warm-ups first."""
    out = []
    for dx in range(-radius - WARMUP, radius + 1):
        h = disc_h(radius, abs(dx))
        out += [(dy, dx) for dy in range(-h, h + 1)]
    return out


def check_walk(w: LayerWindow, radius: int, keep: np.ndarray) -> None:
    """The walk of ``radius`` visits the kept samples of ``w`` once each, column-major."""
    got = walk(radius)[WARMUP:]
    idx = np.nonzero(keep)[0]
    pairs = zip(w.dy[idx].tolist(), w.dx[idx].tolist(), strict=True)
    want = sorted(pairs, key=lambda p: (p[1], p[0]))
    assert got == want, f"the walk of radius {radius} is not the model's disc"


def radii() -> tuple[list[int], list[int]]:
    """Per window, the orientation pass's and the descriptor pass's radius."""
    from siftqual.model.constants import DESC_GEOMETRY, ORI_RADIUS

    return [ORI_RADIUS[k] for k in windows()], [DESC_GEOMETRY[k][0] for k in windows()]


def counts() -> tuple[list[int], list[int]]:
    """Per window, the clocks of its orientation pass and of a descriptor pass."""
    ro, rd = radii()
    return [len(walk(r)) for r in ro], [len(walk(r)) for r in rd]


def tables() -> tuple[list[int], list[int]]:
    """The weight table ``{wo, wd}`` by ``w * WTS_STRIDE + rho^2``, and ``{r1^2, r0^2}``.

    Checks on the way that the walks are the model's discs and that each
    window's weights and ring depend on rho^2 alone.
    """
    from siftqual.model.constants import DESC_GEOMETRY
    from siftqual.model.descriptor import layer_window

    ro, rd = radii()
    wts = [0] * (len(windows()) * WTS_STRIDE)
    rings = []
    for n, key in enumerate(windows()):
        w = layer_window(*key)
        check_walk(w, ro[n], w.in_ori)
        check_walk(w, rd[n], np.ones_like(w.in_ori))
        _, r0, r1 = DESC_GEOMETRY[key]
        want_ring = np.where(w.rho2 <= r0 * r0, 0, np.where(w.rho2 <= r1 * r1, 1, 2))
        assert (w.ring == want_ring).all(), "ring is not a function of rho^2"
        rings.append(((r1 * r1) << 9) | (r0 * r0))
        for rho2, wo, wd in zip(w.rho2.tolist(), w.wo.tolist(), w.wd.tolist(), strict=True):
            word = (int(wo) << 8) | int(wd)
            a = n * WTS_STRIDE + int(rho2)
            assert wts[a] in (0, word), "a weight is not a function of rho^2"
            wts[a] = word
    return wts, rings


def engine_cycles(layer: int, step: int, has2: bool) -> int:
    """The engine's cycles per job (the formula sift_pkg::engine_cycles states)."""
    n_ori, n_desc = counts()
    w = 3 * (layer - 1) + step
    return ORI_FIXED + n_ori[w] + (1 + int(has2)) * (n_desc[w] + DESC_FIXED)


def engine_latency(layer: int, step: int, has2: bool) -> int:
    """From a job's post to an idle engine to its last result (sift_pkg::engine_latency)."""
    return engine_cycles(layer, step, has2) + NORM_CYCLES


def _case(name: str, ret: str, arg: str, values: list[int], width: int) -> list[str]:
    lines = [
        f"  function automatic {ret} {name}(input logic [3:0] w);",
        "    unique case (w)",
    ]
    lines += [f"      4'd{i}: {name} = {width}'d{v};" for i, v in enumerate(values)]
    lines += [f"      default: {name} = '0;", "    endcase", "  endfunction", ""]
    del arg
    return lines


def render() -> str:
    """The text of sift_pkg.sv."""
    from siftqual.model.constants import ATAN_T

    n_ori, n_desc = counts()
    ro, rd = radii()
    wts, rings = tables()
    aw = (len(wts) - 1).bit_length()
    out = [
        "// GENERATED by dut/sift/dv/gen_sift_pkg.py from siftqual/model: do not edit.",
        "// Rewrite with: python -m siftqual.dut.sift.dv.gen_sift_pkg",
        "//",
        "// Tables of the orientation and descriptor engine (dut/SPEC.md REQ-ORI-2,",
        "// REQ-ORI-3, REQ-DESC-1..3) and its cycle count per job.",
        "package sift_pkg;",
        "",
        "  localparam int unsigned GW = 12;  // U8.4 Gaussian values (REQ-DOG-2)",
        f"  localparam int unsigned PatchN = {PATCH};  // patch side: 2 * (17 + 1) + 1",
        f"  localparam int unsigned PatchC = {CENTRE};  // the keypoint's row and column",
        f"  localparam int unsigned IsqrtLat = {ISQRT_LAT};  // sift_isqrt, one root bit a stage",
        f"  localparam int unsigned AtanLat = {ATAN_LAT};  // sift_atan2q",
        f"  localparam int unsigned NDiv = {N_DIV};  // parallel dividers of the normalisation",
        f"  localparam int unsigned DescQW = {DESC_QW};  // q_j bits (REQ-DESC-4)",
        "",
        "  // atan2q thresholds T[1..32] (REQ-ORI-2), T[n] in bits [16*(n-1) +: 16].",
        "  localparam logic [31:0][15:0] AtanT = {",
    ]
    t = [int(v) for v in ATAN_T]
    rev = list(reversed(t))
    for i in range(0, 32, 8):
        chunk = ", ".join(f"16'd{v}" for v in rev[i : i + 8])
        out.append(f"    {chunk}{',' if i < 24 else ''}")
    out += [
        "  };",
        "",
        "  // Window index w = 3 * (layer - 1) + step (step 0, 1, 2 for t = -1, 0, +1).",
        "  // The walk (gen_sift_pkg.walk): each pass's radius, its clocks (with",
        "  // its two warm-up columns) and the column heights of every radius.",
        "",
    ]
    out += _case("win_r_ori", "logic [4:0]", "w", ro, 5)
    out += _case("win_r_desc", "logic [4:0]", "w", rd, 5)
    out += _case("win_n_ori", "logic [9:0]", "w", n_ori, 10)
    out += _case("win_n_desc", "logic [9:0]", "w", n_desc, 10)
    out += [
        "  // Largest dy with dy^2 + dx^2 <= r^2 in the column |dx| = a (0 beyond r).",
        "  function automatic logic [4:0] disc_h(input logic [4:0] r, input logic [4:0] a);",
        "    unique case ({r, a})",
    ]
    for r in sorted(set(ro) | set(rd)):
        out += [f"      {{5'd{r}, 5'd{a}}}: disc_h = 5'd{disc_h(r, a)};" for a in range(r + 1)]
    out += [
        "      default: disc_h = '0;",
        "    endcase",
        "  endfunction",
        "",
        "  // The descriptor's rings by rho^2 (REQ-DESC-1): {r1^2 [17:9], r0^2 [8:0]}.",
    ]
    out += _case("win_rings", "logic [17:0]", "w", rings, 18)
    out += [
        "  // The weights by window and rho^2 (REQ-ORI-3, REQ-DESC-3): address",
        f"  // {WTS_STRIDE} w + rho^2, word {{wo [15:8], wd [7:0]}} (wo 0 outside the",
        "  // orientation disc).  Read registered: one block RAM.",
        f"  localparam int unsigned WtsStride = {WTS_STRIDE};",
        f"  localparam int unsigned WtsAW = {aw};",
        "  function automatic logic [15:0] win_wts(input logic [WtsAW-1:0] a);",
        "    unique case (a)",
    ]
    out += [f"      {aw}'d{i}: win_wts = 16'h{v:04x};" for i, v in enumerate(wts) if v]
    out += [
        "      default: win_wts = '0;",
        "    endcase",
        "  endfunction",
        "",
        "  // Fixed cycles of a job: the orientation pass's pipeline and",
        "  // post-processing, and each descriptor pass's pipeline and hand-over.",
        f"  localparam int unsigned OriFixed = {ORI_FIXED};",
        f"  localparam int unsigned DescFixed = {DESC_FIXED};",
        "  // A result's normalisation, from the last pass's end to res_valid_o.",
        f"  localparam int unsigned NormCycles = {NORM_CYCLES};",
        "",
        "  // The engine's cycles per job (REQ-ORI-5: a second descriptor pass when",
        "  // has2): a queued job starts engine_cycles after the one before it, and",
        "  // it depends on the window and has2 only, never on the data.",
        "  function automatic int unsigned engine_cycles(input int unsigned layer,",
        "                                                input int unsigned step,",
        "                                                input logic has2);",
        "    logic [3:0] w;",
        "    w = 4'(3 * (layer - 1) + step);",
        "    engine_cycles = OriFixed + int'(win_n_ori(w))",
        "                  + (has2 ? 2 : 1) * (int'(win_n_desc(w)) + DescFixed);",
        "  endfunction",
        "",
        "  // job_valid_i high in cycle c (engine idle): the job's last result is",
        "  // first on res_valid_o in cycle c + engine_latency.",
        "  function automatic int unsigned engine_latency(input int unsigned layer,",
        "                                                 input int unsigned step,",
        "                                                 input logic has2);",
        "    engine_latency = engine_cycles(layer, step, has2) + NormCycles;",
        "  endfunction",
        "",
        "endpackage",
        "",
    ]
    return "\n".join(out)


def main() -> None:
    PKG.write_text(render())


if __name__ == "__main__":
    main()
