"""``siftqual bench``: quality and speed in one run, printed and written to bench.json."""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from types import ModuleType

import cv2
import numpy as np
import scipy
import skimage

from siftqual.ground import blocks

from . import envspeed, fi, quality, quality_table, sets, speed
from .section import MODEL_SECTIONS, TAIL_SECTIONS, Section

#: Repetitions of each timed call.
FULL_REPS, QUICK_REPS = 5, 3


def block_sections() -> dict[str, ModuleType]:
    """Each block's bench plugin (its description's ``plugins: bench``), by block name,
    in run order: a section after those it reads (its ``AFTER``), else by name."""
    plugins = {n: b.plugin("bench") for n, b in blocks.with_plugin("bench").items()}
    order: list[str] = []

    def visit(name: str, seen: tuple[str, ...] = ()) -> None:
        if name in order or name not in plugins:
            return
        if name in seen:
            raise ValueError(f"bench sections read each other: {' -> '.join((*seen, name))}")
        for dep in getattr(plugins[name], "AFTER", ()):
            visit(dep, (*seen, name))
        order.append(name)

    for name in sorted(plugins):
        visit(name)
    return {n: plugins[n] for n in order}


def section_names() -> tuple[str, ...]:
    """Parts of the benchmark, in run order: each block with a bench plugin between the
    model's speed and the environment's (read when asked: the blocks are those of the
    environment at the time, SIFTQUAL_BLOCK_PATH included)."""
    return (*MODEL_SECTIONS, *block_sections(), *TAIL_SECTIONS)


def _git_revision() -> str | None:
    """Commit of the checkout the model was loaded from, None outside git."""
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None


def environment() -> dict[str, object]:
    """Versions and machine facts the figures depend on."""
    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "numpy": np.__version__,
        "opencv": cv2.__version__,
        "scikit_image": skimage.__version__,
        "scipy": scipy.__version__,
        "cpu_count": os.cpu_count(),
        "cv2_threads": cv2.getNumThreads(),
        "git_revision": _git_revision(),
    }


def _print_set(s: quality_table.SetSummary) -> None:
    """One set's table, spread and targets."""
    print(flush=True)
    print(quality_table.format_set(s), flush=True)
    spreads = quality_table.format_spreads(s)
    if spreads:
        print(spreads, flush=True)
    print(quality_table.format_targets(s.targets), flush=True)


def run_quality(full: bool = True) -> quality_table.QualitySummary:
    """Every set (tuning, held-out, stereo), each printed as soon as it is measured."""
    print("\n".join(quality_table.header_lines()), flush=True)
    pairs: list[quality.PairResult] = []
    for name, specs in sets.homography_sets(full).items():
        measured = quality.evaluate(specs, name)
        _print_set(quality_table.summarise_set(name, measured))
        pairs += measured
    stereo = [quality.evaluate_stereo(sets.STEREO)]
    _print_set(quality_table.summarise_set(sets.STEREO, stereo))
    return quality_table.summarise(pairs + stereo)


#: The title each section but the blocks' prints before it runs (none for quality's
#: own table); a block's is its bench plugin's TITLE.
TITLES = {
    "speed": "",
    "env": "\nVerification environment vs plain Verilator C++ harness (same DUT, same stimulus):",
    "fault_injection": (
        "\nFault injection (2048x1088, 490 features, LimitMax 512, SBU over every bit, 2 jobs):"
    ),
}


@contextmanager
def _timed(elapsed: dict[str, float], name: str) -> Iterator[None]:
    """Time one section into ``elapsed[name]``, its title printed first."""
    plugins = block_sections()
    title = f"\n{plugins[name].TITLE}" if name in plugins else TITLES.get(name)
    if title is not None:
        print(title, flush=True)
    t0 = time.perf_counter()
    try:
        yield
    finally:
        elapsed[name] = time.perf_counter() - t0


def main(
    out_dir: Path, full: bool = True, sections: Sequence[str] | None = None
) -> dict[str, object]:
    """Run the benchmark, print the tables, write ``out_dir/bench.json``; return its content.

    ``full=False`` is the quick version: a handful of small pairs per set
    (plus the stereo pair) and three timing repetitions.  ``sections``
    picks what to run (the others are null in the JSON).
    """
    known = section_names()
    sections = known if sections is None else tuple(sections)
    unknown = set(sections) - set(known)
    if unknown:
        raise ValueError(f"unknown bench sections {sorted(unknown)}; known: {known}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    reps = FULL_REPS if full else QUICK_REPS
    t_start = time.perf_counter()
    elapsed: dict[str, float] = {}

    q: quality_table.QualitySummary | None = None
    if "quality" in sections:
        with _timed(elapsed, "quality"):
            q = run_quality(full)
        print(f"\nquality: {elapsed['quality']:.1f} s", flush=True)

    s: speed.SpeedResult | None = None
    if "speed" in sections:
        with _timed(elapsed, "speed"):
            s = speed.measure(reps)
        print(speed.format_table(s), flush=True)

    done: dict[str, Section] = {}
    for name, plugin in block_sections().items():
        if name in sections:
            with _timed(elapsed, name):
                done[name] = plugin.section(full, done)
            print(done[name].text, flush=True)

    env_figs: list[dict] = []
    if "env" in sections:
        with _timed(elapsed, "env"):
            env_figs = [envspeed.measure(features=4096, frames=2)] if full else []
            env_figs.append(envspeed.measure(features=490, frames=3))
            for d in env_figs:
                print(envspeed.format_table(d), flush=True)

    fi_figs: list[dict] = []
    if "fault_injection" in sections:
        with _timed(elapsed, "fault_injection"):
            fi_figs = [
                fi.measure("base", n=400 if full else 150),
                fi.measure("hardened", n=200 if full else 80),
            ]
            print(fi.format_table(fi_figs), flush=True)

    targets: list[dict[str, object]] = []
    if q is not None:
        for name, summary in q.sets.items():
            targets += [{**t.to_dict(), "set": name} for t in summary.targets]
    if s is not None:
        targets.append(s.to_dict()["target"])
    # Every section has run (each block's too): the total is the whole bench's.
    total = time.perf_counter() - t_start
    elapsed["total"] = total
    report: dict[str, object] = {
        "mode": "full" if full else "quick",
        "sections": list(sections),
        "environment": environment(),
        "quality": q.to_dict() if q else None,
        "quality_held_out": q.sets[sets.HELD_OUT].to_dict() if q else None,
        "speed": s.to_dict() if s else None,
        **{f"{n}_cycles": (done[n].json if n in done else None) for n in block_sections()},
        "env_speed": env_figs or None,
        "fault_injection": fi_figs or None,
        "targets": targets,
        "elapsed_s": elapsed,
    }
    path = out_dir / "bench.json"
    path.write_text(json.dumps(report, indent=2) + "\n")
    print(f"\nbench: {total:.1f} s; wrote {path}", flush=True)
    return report


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("build/bench"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", nargs="+", choices=section_names())
    a = ap.parse_args()
    main(a.out, full=not a.quick, sections=a.only)
