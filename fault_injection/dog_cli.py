"""`siftqual campaign --block dog`: the pyramid's campaign from the command line (REQ-FI-9).

cli.py hands a ``--block dog`` campaign here: the options of the other
blocks that apply (``--n``, ``--margin``, ``--confidence``, ``--seed``,
``--model``, ``--mbu-width``, ``--faults``, ``--db``, ``--resume``, ``-j``,
``--dask``, ``--summary``, ``--sites``, ``--protection``, ``--photo``,
``--frames``, ``--size``, ``--hang-factor``, ``--orbit``, ``--no-converge``,
``--list-sites``), the outcome table of the others and the pyramid's layer-
and keypoint-level effects.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from siftqual.ground.errors import SiftqualError


def cmd_campaign_dog(args: argparse.Namespace) -> int:
    """Run (or resume) a pyramid campaign; print its outcome and effect tables."""
    from siftqual.fault_injection.campaign import progress_bar
    from siftqual.fault_injection.dog_campaign import (
        DogCampaignSpec,
        dog_table,
        execute,
        prepare,
        summarise_dog,
    )
    from siftqual.fault_injection.dog_workload import DEFAULT_SIZE, DogWorkload
    from siftqual.fault_injection.report import format_outcomes
    from siftqual.model.config import parse_size

    if args.variant != "base":
        raise SiftqualError("--block dog: the pyramid has one variant, base")
    w, h = parse_size(args.size or "{}x{}".format(*DEFAULT_SIZE))
    workload = DogWorkload(photo=args.photo, frames=args.frames, width=w, height=h)
    if args.list_sites:
        table = dog_table(workload)
        print(f"{'site':72} {'width':>6} {'depth':>6}  class          structure")
        for s in table.sites:
            print(f"{s.path:72} {s.width:6d} {s.depth:6d}  {s.site_class:14} {s.structure}")
        print(f"{len(table.sites)} sites, {table.total_bits} bits")
        return 0
    spec = DogCampaignSpec(
        dog=workload,
        classes=tuple(args.sites or ()),
        protections=tuple(args.protection or ()),
        n=args.n,
        margin=args.margin or 0.01,
        confidence=args.confidence,
        seed=args.seed,
        model=args.model,
        mbu_width=args.mbu_width,
        faults_csv=args.faults.resolve() if args.faults else None,
        hang_factor=args.hang_factor,
        converge=not args.no_converge,
        orbit=args.orbit,
    )
    if args.faults is not None:  # a malformed list fails before the build, not after it
        from siftqual.fault_injection.faults import csv_rows

        csv_rows(args.faults)
    print(f"siftqual campaign: preparing dog at {w}x{h} (build, golden run)", file=sys.stderr)
    p = prepare(spec, args.db, args.resume)
    done, total = len(p.store.done_ids()), len(p.faults)
    print(
        f"siftqual campaign: {total} injections, {done} done, golden run {p.golden.cycles} cycles",
        file=sys.stderr,
    )
    advance, stop = (lambda k: None), (lambda: None)
    if not args.quiet:
        advance, stop = progress_bar(total, done)
    t0 = time.perf_counter()
    try:
        ran = execute(p, jobs=args.jobs, dask=args.dask, on_result=advance)
    finally:
        stop()
    elapsed = time.perf_counter() - t0
    summary = summarise_dog(p, elapsed, ran)
    out: Path = args.summary or args.db.with_suffix(".json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(summary, indent=1) + "\n")
    p.store.close()
    print(format_outcomes(summary))
    print(format_dog(summary["dog"]))
    if ran:
        print(f"{ran} injections in {elapsed:.1f} s: {3600 * ran / elapsed:,.0f} per hour")
    print(f"summary: {out}")
    return 0


def format_dog(d: dict) -> str:
    """A pyramid campaign's layer- and keypoint-level effects, as text (dog_classify.py)."""
    outcome_of = d.get("outcome_of", {})
    lines = [f"{'layer-level effect':24} {'count':>7}  outcome"]
    for name, k in d["effects"].items():
        if k:
            lines.append(f"{name:24} {k:7d}  {'/'.join(outcome_of.get(name, ()))}")
    if any(d["keypoints"].values()):
        lines.append(f"{'keypoints (corrupting)':24} {'count':>7}")
        for name, k in d["keypoints"].items():
            if k:
                lines.append(f"{name:24} {k:7d}")
        t = d["keypoint_totals"]
        lines.append(
            f"over {t['judged']} (frame, octave)s judged: {t['golden']} golden keypoints, "
            f"{t['lost']} lost, {t['extra']} extra, {t['changed']} changed; "
            f"{t['unusable']} unusable"
        )
    if d.get("first_layer"):
        top = list(d["first_layer"].items())[:6]
        lines.append("first layer differing: " + ", ".join(f"{n} {k}" for n, k in top))
        lines.append("octaves changed: " + ", ".join(f"{k} {n}" for k, n in d["octaves"].items()))
    if d.get("values"):
        v = d["values"]
        lines.append(f"differing values of a corrupting run: median {v['median']}, max {v['max']}")
    return "\n".join(lines)
