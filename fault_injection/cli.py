"""`siftqual campaign`: an SEU fault-injection campaign on any block, from the command line.

``--block`` chooses among the blocks with a campaign plugin and their parts
(:func:`siftqual.ground.blocks.campaign_choices`; the default is the
matching core).  Every option applies to every block, except the workload's
own (``--payload``, ``--feature-limit``) and the block's own (``--limit-max``),
which set the fields of a block's workload or options that have them and are
ignored by the others.  ``campaign-report`` puts campaigns side by side.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from siftqual.ground.errors import SiftqualError

if TYPE_CHECKING:  # the campaign's modules are imported when a command runs, not before
    from siftqual.fault_injection.campaign import CampaignSpec
    from siftqual.fault_injection.sites import Site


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
    """Register the ``campaign`` and ``campaign-report`` subcommands."""
    from siftqual.fault_injection.faults import MODELS
    from siftqual.fault_injection.orbits import ORBITS
    from siftqual.fault_injection.plugin import DEFAULT_BLOCK
    from siftqual.fault_injection.sites import CLASSES, PROTECTIONS
    from siftqual.fault_injection.workload import PHOTOS
    from siftqual.ground.blocks import campaign_choices
    from siftqual.ground.variants import VARIANTS

    choices = campaign_choices()
    c = sub.add_parser("campaign", help="SEU fault-injection campaign on a block of the design")
    c.add_argument(
        "--block",
        choices=list(choices),
        default=DEFAULT_BLOCK,
        help="; ".join(
            f"{name}: {b.title}" + (f", sites under {prefix}" if prefix else "")
            for name, (b, prefix) in choices.items()
        )
        + f" ({DEFAULT_BLOCK})",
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
        "--dask",
        metavar="local|ADDRESS|SPEC.yaml",
        help="run on Dask: a LocalCluster, a scheduler's address, or a dask-jobqueue "
        "cluster spec (Slurm, PBS, LSF, ...)",
    )
    c.add_argument("--summary", type=Path, help="summary JSON (default: beside --db)")
    c.add_argument("--photo", choices=PHOTOS, default="astronaut", help="workload photograph")
    c.add_argument("--frames", type=_positive, default=3, help="workload frames (3)")
    c.add_argument("--size", help="workload frame size WxH (the block's default workload's)")
    c.add_argument(
        "--payload", type=_positive, help="GVSP payload bytes per packet (a GVSP workload: 1464)"
    )
    c.add_argument(
        "--feature-limit", type=_positive, help="features stored (a keypoint workload: 490)"
    )
    c.add_argument("--limit-max", type=_positive, help="LimitMax of the build (512)")
    c.add_argument("--hang-factor", type=float, default=1.5, help="hang bound, x golden cycles")
    c.add_argument("--orbit", choices=sorted(ORBITS), default="leo", help="upset rate for FIT")
    c.add_argument(
        "--no-converge",
        action="store_true",
        help="run every injection to the end (no early decision)",
    )
    c.add_argument("--quiet", action="store_true", help="no progress bar")
    c.add_argument(
        "--list-sites", action="store_true", help="print the block's fault sites and stop"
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


def spec_of(args: argparse.Namespace) -> CampaignSpec:
    """The campaign the command line describes (every block's options, checked)."""
    from siftqual.fault_injection.campaign import CampaignSpec
    from siftqual.fault_injection.plugin import choice
    from siftqual.model.config import parse_size

    plugin, _ = choice(args.block)
    w, h = parse_size(args.size) if args.size else (None, None)
    given = {
        "photo": args.photo,
        "frames": args.frames,
        "width": w,
        "height": h,
        "payload": args.payload,
        "feature_limit": args.feature_limit,
    }
    spec = CampaignSpec(
        block=args.block,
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
        workload=plugin.workload(given),
        options={"limit_max": args.limit_max},
        hang_factor=args.hang_factor,
        converge=not args.no_converge,
        orbit=args.orbit,
    )
    spec.check()
    return spec


def cmd_campaign(args: argparse.Namespace) -> int:
    """Run (or resume) a campaign; print its outcome table and its block's effects."""
    from siftqual.fault_injection.campaign import execute, prepare, selected_sites, summarise
    from siftqual.fault_injection.report import format_outcomes

    if args.hang_factor <= 1.0:
        raise SiftqualError(f"--hang-factor {args.hang_factor}: must exceed 1")
    if args.faults is not None and (args.n or args.margin or args.sites or args.protection):
        raise SiftqualError(
            "--faults replays a list: --n, --margin, --sites and --protection do not apply"
        )
    spec = spec_of(args)
    if args.list_sites:
        list_sites(list(selected_sites(spec)))
        return 0
    if args.faults is not None:  # a malformed list fails before the build, not after it
        from siftqual.fault_injection.faults import csv_rows

        csv_rows(args.faults)
    w = spec.workload
    what = f"{args.block} {spec.variant} at {w.width}x{w.height}"
    print(f"siftqual campaign: preparing {what} (build, golden run)", file=sys.stderr)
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
    summary = summarise(p, elapsed, ran)
    out = args.summary or args.db.with_suffix(".json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(summary, indent=1) + "\n")
    p.store.close()
    print(format_outcomes(summary))
    effects = summary.get(p.plugin.block.name)
    if effects is not None:
        print(p.plugin.format_effects(effects))
    if ran:
        print(f"{ran} injections in {elapsed:.1f} s: {3600 * ran / elapsed:,.0f} per hour")
    print(f"summary: {out}")
    return 0


def list_sites(sites: list[Site]) -> None:
    """Every site with its width, depth, class, structure and protection, then the totals."""
    w = max([56, *(len(s.path) for s in sites)])
    print(f"{'site':{w}} {'width':>6} {'depth':>6}  class          structure            protection")
    for s in sites:
        print(
            f"{s.path:{w}} {s.width:6d} {s.depth:6d}  {s.site_class:14} {s.structure:20} "
            f"{s.protection}"
        )
    print(f"{len(sites)} sites, {sum(s.bits for s in sites)} bits")


def progress_bar(total: int, done: int) -> tuple[Callable[[int], None], Callable[[], None]]:
    """A progress bar with ETA on stderr (rich), and its closer."""
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )
    from rich.progress import Progress as RichProgress

    bar = RichProgress(
        TextColumn("injections"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        TimeElapsedColumn(),
        console=Console(file=sys.stderr),
        transient=False,
    )
    task = bar.add_task("inject", total=total, completed=done)
    bar.start()
    return (lambda k: bar.advance(task, k)), bar.stop
