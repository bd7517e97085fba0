"""`siftqual campaign`: an SEU fault-injection campaign from the command line.

``--block match`` (the default) injects into the matching core, ``--block
frontend`` into the front end (frontend_top: the GVSP receiver and the
demosaic), ``--block rx`` or ``--block bayer`` into one of its two parts
(the same build and workload, REQ-FI-1), ``--block dog`` into the pyramid
(dog_pyramid; dog_cli.py runs it).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from siftqual.ground.errors import SiftqualError


def _positive(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"{v}: must be at least 1")
    return v


def _unit(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0 < v < 1:
        raise argparse.ArgumentTypeError(f"{v}: must lie strictly between 0 and 1")
    return v


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register the ``campaign`` subcommand."""
    from siftqual.fault_injection.dog_workload import DEFAULT_SIZE as DOG_SIZE
    from siftqual.fault_injection.faults import MODELS
    from siftqual.fault_injection.frontend_workload import DEFAULT_PAYLOAD, DEFAULT_SIZE
    from siftqual.fault_injection.orbits import ORBITS
    from siftqual.fault_injection.sites import BLOCK_CHOICES, CLASSES, PROTECTIONS
    from siftqual.fault_injection.workload import PHOTOS
    from siftqual.ground.variants import VARIANTS

    c = sub.add_parser(
        "campaign",
        help="SEU fault-injection campaign on the matching core, the front end or the pyramid",
    )
    c.add_argument(
        "--block",
        choices=list(BLOCK_CHOICES),
        default="match",
        help="match (the matching core), frontend (receiver and demosaic), or its part rx or "
        "bayer, or dog (the Gaussian and DoG pyramid) (match)",
    )
    c.add_argument("--variant", choices=list(VARIANTS), default="base", help="build variant")
    c.add_argument(
        "--sites", nargs="+", choices=list(CLASSES), metavar="CLASS", help="site classes (all)"
    )
    c.add_argument(
        "--protection",
        nargs="+",
        choices=list(PROTECTIONS),
        metavar="P",
        help="only sites the hardened variant protects this way: tmr, ecc, none (all)",
    )
    size = c.add_mutually_exclusive_group()
    size.add_argument("--n", type=_positive, help="number of injections")
    size.add_argument(
        "--margin", type=_unit, help="error margin for the Leveugle sample size (0.01)"
    )
    c.add_argument("--confidence", type=_unit, default=0.95, help="confidence level (0.95)")
    c.add_argument("--seed", type=int, default=1, help="seed of the fault list (1)")
    c.add_argument("--model", choices=MODELS, default="sbu", help="single- or multi-bit upset")
    c.add_argument("--mbu-width", type=_positive, default=2, help="adjacent bits of an MBU (2)")
    c.add_argument("--faults", type=Path, help="replay a fault list (CSV: site, bits, cycle)")
    c.add_argument("--db", type=Path, default=Path("build/campaign.sqlite"), help="results")
    c.add_argument("--resume", action="store_true", help="continue the campaign in --db")
    c.add_argument("-j", "--jobs", type=_positive, default=2, help="parallel harness processes")
    c.add_argument(
        "--dask", metavar="ADDRESS", help="run on a Dask scheduler ('local': LocalCluster)"
    )
    c.add_argument("--summary", type=Path, help="summary JSON (default: beside --db)")
    c.add_argument("--photo", choices=PHOTOS, default="astronaut", help="workload photograph")
    c.add_argument("--frames", type=_positive, default=3, help="workload frames (3)")
    fw, fh = DEFAULT_SIZE
    dw, dh = DOG_SIZE
    c.add_argument(
        "--size",
        help=f"workload frame size (2048x1088; the front end's {fw}x{fh}, the pyramid's {dw}x{dh})",
    )
    c.add_argument(
        "--payload",
        type=_positive,
        default=DEFAULT_PAYLOAD,
        help=f"the front end's GVSP payload bytes per packet ({DEFAULT_PAYLOAD})",
    )
    c.add_argument("--feature-limit", type=_positive, default=490, help="features stored (490)")
    c.add_argument("--limit-max", type=_positive, default=512, help="LimitMax of the build (512)")
    c.add_argument("--hang-factor", type=float, default=1.5, help="hang bound, x golden cycles")
    c.add_argument("--orbit", choices=sorted(ORBITS), default="leo", help="upset rate for FIT")
    c.add_argument(
        "--no-converge",
        action="store_true",
        help="run every injection to the end (no early decision)",
    )
    c.add_argument("--quiet", action="store_true", help="no progress bar")
    c.add_argument(
        "--list-sites", action="store_true", help="print the variant's fault sites and stop"
    )
    c.set_defaults(func=cmd_campaign)

    r = sub.add_parser("campaign-report", help="SEU campaigns side by side (Markdown and JSON)")
    r.add_argument("databases", nargs="+", type=Path, help="campaign databases, one column each")
    r.add_argument("-o", "--output", type=Path, required=True, help="output directory")
    r.set_defaults(func=cmd_campaign_report)


def cmd_campaign_report(args: argparse.Namespace) -> int:
    """Write campaigns.md and campaigns.json for the given databases."""
    from siftqual.fault_injection.report import write

    md, js = write(args.databases, args.output)
    print(md.read_text(), end="")
    print(f"wrote {md} and {js}")
    return 0


def cmd_campaign(args: argparse.Namespace) -> int:
    """Run (or resume) a campaign; print its outcome table."""
    from siftqual.fault_injection.campaign import (
        CampaignSpec,
        execute,
        prepare,
        progress_bar,
        summarise,
    )
    from siftqual.fault_injection.workload import WorkloadSpec
    from siftqual.model.config import parse_size

    if args.hang_factor <= 1.0:
        raise SiftqualError(f"--hang-factor {args.hang_factor}: must exceed 1")
    if args.faults is not None and (args.n or args.margin or args.sites or args.protection):
        raise SiftqualError(
            "--faults replays a list: --n, --margin, --sites and --protection do not apply"
        )
    if args.block == "dog":
        from siftqual.fault_injection.dog_cli import cmd_campaign_dog

        return cmd_campaign_dog(args)
    frontend = args.block != "match"
    if frontend and args.variant != "base":
        raise SiftqualError(f"--block {args.block}: the front end has one variant, base")
    if args.size is None:
        from siftqual.fault_injection.frontend_workload import DEFAULT_SIZE

        args.size = "{}x{}".format(*DEFAULT_SIZE) if frontend else "2048x1088"
    w, h = parse_size(args.size)
    if args.list_sites:
        from siftqual.fault_injection.sites import (
            block_of,
            enumerate_frontend_sites,
            enumerate_sites,
        )

        if frontend:
            table = enumerate_frontend_sites(w, h)
            under = block_of(args.block)[1]
            table.sites = [s for s in table.sites if s.path.startswith(under)]
        else:
            table = enumerate_sites(args.variant, args.limit_max)
        print(
            f"{'site':56} {'width':>6} {'depth':>6}  class          structure            protection"
        )
        for s in table.sites:
            print(
                f"{s.path:56} {s.width:6d} {s.depth:6d}  {s.site_class:14} {s.structure:20} "
                f"{s.protection}"
            )
        print(f"{len(table.sites)} sites, {table.total_bits} bits")
        return 0
    from siftqual.fault_injection.frontend_workload import FrontendWorkload

    spec = CampaignSpec(
        block=args.block,
        frontend=FrontendWorkload(
            photo=args.photo, frames=args.frames, width=w, height=h, payload=args.payload
        ),
        variant=args.variant,
        classes=tuple(args.sites or ()),
        protections=tuple(args.protection or ()),
        n=args.n,
        margin=args.margin or 0.01,
        confidence=args.confidence,
        seed=args.seed,
        model=args.model,
        mbu_width=args.mbu_width,
        faults_csv=args.faults.resolve() if args.faults else None,
        workload=WorkloadSpec(
            photo=args.photo,
            frames=args.frames,
            width=w,
            height=h,
            feature_limit=args.feature_limit,
        ),
        limit_max=args.limit_max,
        hang_factor=args.hang_factor,
        converge=not args.no_converge,
        orbit=args.orbit,
    )
    if not frontend and args.feature_limit > args.limit_max:
        raise SiftqualError(
            f"--feature-limit {args.feature_limit} exceeds --limit-max {args.limit_max}"
        )
    if args.faults is not None:  # a malformed list fails before the build, not after it
        from siftqual.fault_injection.faults import csv_rows

        csv_rows(args.faults)
    what = f"{args.block} at {w}x{h}" if frontend else spec.variant
    print(f"siftqual campaign: preparing {what} (build, golden run)", file=sys.stderr)
    p = prepare(spec, args.db, args.resume)
    done = len(p.store.done_ids())
    total = len(p.faults)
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
    summary = summarise(p, elapsed, ran)
    out = args.summary or args.db.with_suffix(".json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(summary, indent=1) + "\n")
    p.store.close()
    from siftqual.fault_injection.report import format_outcomes

    print(format_outcomes(summary))
    if "frontend" in summary:
        print(format_effects(summary["frontend"]))
    if ran:
        print(f"{ran} injections in {elapsed:.1f} s: {3600 * ran / elapsed:,.0f} per hour")
    print(f"summary: {out}")
    return 0


def format_effects(fe: dict) -> str:
    """A front-end campaign's frame-level effects, as text (frontend_classify.py)."""
    outcome_of = fe.get("outcome_of", {})
    lines = [f"{'frame-level effect':24} {'count':>7}  outcome"]
    for name, k in fe["effects"].items():
        if k:
            lines.append(f"{name:24} {k:7d}  {'/'.join(outcome_of.get(name, ()))}")
    if fe.get("stages"):
        lines.append(
            "first stage differing: " + ", ".join(f"{s} {k}" for s, k in fe["stages"].items())
        )
    if fe.get("pixels"):
        p = fe["pixels"]
        lines.append(f"differing pixels of a corrupted run: median {p['median']}, max {p['max']}")
    return "\n".join(lines)
