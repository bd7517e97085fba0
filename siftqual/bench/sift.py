"""Cycles per frame and per record, engine utilisation and simulation cost of the
RTL keypoint core.

Grey frames of the bench's photographs (as the front end makes them) go back to
back at one pixel per clock into ``sift_core_tb`` (the RTL pyramid into the
keypoint core at the block's build: 12, 8, 4, 2 engines) through cocotb on
Verilator, and its keypoint stream is compared beat by beat with the model
(``siftqual.model.keypoint_stream``).  A frame's cycles are the period of its
EOF from the previous frame's; its latency the cycles from its last pixel to
its EOF; an octave's utilisation the engine-cycles busy over its engines times
the run's cycles.  The RTL's largest occupancies of each frame's input
period (detector candidate FIFO, admission queue, reorder store: DV counts of
``sift_core_tb``) show how close the queues come to their depths.  The model's
engine budget gives, per octave, the largest
share of the credit depth ever spent (the burst held) and the keypoints
dropped.  The pyramid's simulation speed (its section, same run) stands beside.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from siftqual.bench.section import Section
from siftqual.ground import blocks
from siftqual.ground import sources as manifest
from siftqual.ground.paths import REPO_ROOT
from siftqual.model.keypoints import Detections, detect

CLOCK_HZ = 125e6
PHOTOS = ("astronaut", "coffee", "rocket")


@dataclass
class SiftFigure:
    """One run's measurement."""

    width: int
    height: int
    engines: list[int]
    frames: int
    records: list[int]  #: per frame
    cycles_per_frame: float  #: mean EOF period (frames back to back)
    ratio_to_pixels: float
    latency: list[int]  #: per frame: last pixel to EOF
    cycles_per_record: float
    utilisation: list[float]  #: per octave
    #: frame -> octave -> engine: busy cycles over the frame's cycles (EOF to EOF)
    engine_utilisation: list[list[list[float]]]
    #: frame -> octave -> [detector FIFO, admission queue, reorder store]: largest
    #: occupancy over the frame's input period (first pixel to the next frame's)
    occupancy: list[list[list[int]]]
    peak_share: list[float]  #: per octave, the model's credit rule
    dropped: list[int]  #: per octave, all frames
    bit_exact: bool
    difference: str | None
    sim_seconds: float
    sim_cycles_per_second: float


def measure(width: int, height: int) -> SiftFigure:
    """The bench photographs through the RTL at ``width`` x ``height``."""
    from siftqual.dut.dog.dv.dog_dv import grey_photo
    from siftqual.dut.dv import build
    from siftqual.dut.sift.dv import sift_dv
    from siftqual.model.engine_budget import peak_use
    from siftqual.model.keypoint_stream import keypoint_stream

    params = {**blocks.block("sift").parameters, "W": width, "H": height}
    engines = tuple(params[f"NE{k}"] for k in range(4))
    greys = [grey_photo(p, width, height) for p in PHOTOS]
    case = sift_dv.write_case(f"bench-{width}x{height}", greys, 0, 8, engines)
    out = REPO_ROOT / "build" / "bench" / f"sift-{width}x{height}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.unlink(missing_ok=True)
    dv = Path(sift_dv.__file__).parent
    env = {sift_dv.CASE_ENV: str(case), sift_dv.OUT_ENV: str(out)}
    srcs = manifest.sources("siftqual:sift:core_tb")
    difference: str | None = None
    t0 = time.perf_counter()
    try:
        build.run("sift_core_tb", srcs, "test_sift_core", dv, params, testcase="stream",
                  extra_env=env)  # fmt: skip
    except AssertionError as e:
        difference = str(e).splitlines()[0] if str(e) else "the stream test failed"
    secs = time.perf_counter() - t0
    doc = json.loads(out.read_text()) if out.is_file() else {"beats": [], "cycles": 0}
    eofs = [c for k, _, _, c in doc["beats"] if k == sift_dv.EOF]
    records = [0]
    for k, *_ in doc["beats"]:
        if k == sift_dv.KP:
            records[-1] += 1
        elif k == sift_dv.EOF:
            records.append(0)
    records = records[: len(eofs)]
    firsts = doc.get("first_pixels", [])
    lat = [e - (f + width * height - 1) for e, f in zip(eofs, firsts, strict=False)]
    period = float(np.diff(eofs).mean()) if len(eofs) > 1 else float(eofs[0] if eofs else 0)
    cycles = max(doc.get("cycles", 0), 1)
    util = [b / (n * cycles) for b, n in zip(doc.get("busy", [0] * 4), engines, strict=True)]
    per_frame = _engine_utilisation(doc.get("eng_busy", []), eofs, firsts, engines)
    shares = np.zeros(4)
    dropped = [0, 0, 0, 0]
    for g in greys:
        ks = keypoint_stream(g, 8, width, height, engines)
        shares = np.maximum(shares, peak_use(_detections(g, width, height), width, engines))
        dropped = [a + b for a, b in zip(dropped, ks.dropped, strict=True)]
    return SiftFigure(
        width=width,
        height=height,
        engines=list(engines),
        frames=len(eofs),
        records=records,
        cycles_per_frame=period,
        ratio_to_pixels=period / (width * height),
        latency=lat,
        cycles_per_record=period * len(records) / max(sum(records), 1),
        utilisation=util,
        engine_utilisation=per_frame,
        occupancy=doc.get("occ_peak", []),
        peak_share=[float(x) for x in shares],
        dropped=dropped,
        bit_exact=difference is None and len(eofs) == len(greys),
        difference=difference,
        sim_seconds=secs,
        sim_cycles_per_second=cycles / secs if secs else 0.0,
    )


def _engine_utilisation(
    counts: list[list[list[int]]], eofs: list[int], firsts: list[int], engines: tuple[int, ...]
) -> list[list[list[float]]]:
    """Frame -> octave -> engine utilisation from the busy counts at each EOF: a
    frame's span is from the previous EOF (the first frame's: its first pixel)."""
    out = []
    prev_busy = [[0] * n for n in engines]
    for i, (c, e) in enumerate(zip(counts, eofs, strict=False)):
        start = eofs[i - 1] if i else (firsts[0] if firsts else 0)
        span = max(e - start, 1)
        out.append(
            [[(c[k][j] - prev_busy[k][j]) / span for j in range(n)] for k, n in enumerate(engines)]
        )
        prev_busy = [[c[k][j] for j in range(n)] for k, n in enumerate(engines)]
    return out


def _detections(grey: np.ndarray, width: int, height: int) -> Detections:
    from siftqual.model.pyramid import build_pyramid

    return detect(build_pyramid(grey), 8, width, height)


def format_table(f: SiftFigure, pyramid_cps: float | None) -> str:
    """The figures as printed by ``make bench``."""
    lines = [
        f"{'size':>9s} {'engines':>10s} {'records/frame':>18s} {'cycles/frame':>12s} "
        f"{'x W*H':>6s} {'cyc/record':>10s} {'latency (last pixel to EOF)':>28s} "
        f"{'bit-exact':>9s}",
        "-" * 110,
        f"{f'{f.width}x{f.height}':>9s} {','.join(map(str, f.engines)):>10s} "
        f"{' '.join(map(str, f.records)):>18s} {f.cycles_per_frame:>12.0f} "
        f"{f.ratio_to_pixels:>6.3f} {f.cycles_per_record:>10.0f} "
        f"{' '.join(map(str, f.latency)):>28s} {'yes' if f.bit_exact else 'NO':>9s}",
        "engine utilisation per octave: "
        + ", ".join(f"{u:.1%}" for u in f.utilisation)
        + "; largest share of the credit depth held: "
        + ", ".join(f"{s:.2f}" for s in f.peak_share)
        + f"; dropped: {f.dropped}",
    ]
    for name, frame in zip(PHOTOS, f.engine_utilisation, strict=False):
        lines.append(
            f"  {name:>10s} engines busy per octave: "
            + "; ".join(" ".join(f"{u:.0%}" for u in octave) for octave in frame)
        )
    for name, frame in zip(PHOTOS, f.occupancy, strict=False):
        lines.append(
            f"  {name:>10s} peak occupancy per octave (detector FIFO/admission queue/"
            "reorder store): " + ", ".join("/".join(map(str, octave)) for octave in frame)
        )
    if f.difference:
        lines.append(f"first difference: {f.difference}")
    if pyramid_cps:
        lines.append(
            f"simulation cost: keypoint core behind the pyramid (cocotb) "
            f"{f.sim_cycles_per_second / 1e3:.1f} kcycles/s, the pyramid alone (C++ harness) "
            f"{pyramid_cps / 1e3:.0f} kcycles/s in the same run"
        )
    return "\n".join(lines)


#: Printed above the section's table (siftqual/bench/section.py).
TITLE = (
    "RTL keypoint core (sift_core behind dog_pyramid, cocotb on Verilator; grey frames of"
    " photographs back to back):"
)
#: The pyramid's simulation speed of the same run stands beside.
AFTER = ("dog",)


def section(full: bool, earlier: Mapping[str, Section]) -> Section:
    """The keypoint core's cycles, utilisation and bursts on photographs, at the
    sensor size when ``full``, else 640x480."""
    fig = measure(2048, 1088) if full else measure(640, 480)
    d = earlier.get("dog")
    pcps = d.figures[0].sim_cycles_per_second if d and d.figures else None
    return Section([fig], format_table(fig, pcps), [asdict(fig)])
