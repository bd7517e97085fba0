"""``siftqual regress``: the regression from the command line.

``add_parser(subparsers)`` adds the subcommand to the ``siftqual`` parser;
``run(args)`` runs it.  ``python -m siftqual.uvm_env.regress`` runs the same
command stand-alone.  A user's mistake prints one line
``siftqual: error: ...`` and returns 2.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

from siftqual.ground.errors import SiftqualError


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected a positive integer, not {text!r}") from exc
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, not {text!r}")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text, 0)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected an integer seed, not {text!r}") from exc
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a seed >= 0, not {text!r}")
    return value


def _params(text: str) -> dict[str, int]:
    from siftqual.uvm_env.regress.testlist import parse_params

    try:
        return parse_params(text)
    except SiftqualError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from exc


def configure(p: argparse.ArgumentParser) -> None:
    """The options of ``siftqual regress`` on ``p``."""
    p.add_argument(
        "--profile", choices=["smoke", "nightly"], default="smoke", help="test profile (smoke)"
    )
    p.add_argument("--seeds", type=_positive, help="seeds per job (default: the testlist's)")
    p.add_argument(
        "-j",
        "--jobs",
        type=_positive,
        default=os.cpu_count() or 1,
        help="parallel local jobs (default: the number of cores)",
    )
    p.add_argument(
        "--dask",
        metavar="local|ADDRESS|SPEC.yaml",
        help="run on Dask: a LocalCluster, a scheduler's address, or a dask-jobqueue "
        "cluster spec (Slurm, PBS, LSF, ...; siftqual/ground/dask_cluster.py)",
    )
    p.add_argument(
        "--test",
        metavar="NAME",
        action="append",
        help="only this testlist entry (any profile); repeat for several",
    )
    from siftqual.ground.blocks import blocks  # light: the block descriptions

    p.add_argument(
        "--block",
        action="append",
        choices=[n for n, b in blocks().items() if b.testlist is not None],
        help="only the entries of this block's testlist fragment; repeat for several",
    )
    p.add_argument("--testcase", metavar="NAME", help="only this cocotb testcase")
    p.add_argument("--seed", type=_seed, help="only this seed")
    p.add_argument("--params", type=_params, metavar="K=V,...", help="only this parameter set")
    p.add_argument("--waves", action="store_true", help="record FST waves (waves build)")
    p.add_argument("--out", type=Path, help="output folder (build/regress/<profile>-<time>)")
    p.add_argument(
        "--rtl-root", type=Path, help="the dut/ folder the sources come from (this checkout's)"
    )
    p.add_argument("--testlist", type=Path, help="another testlist YAML (the bundled one)")
    p.add_argument("--no-rerun", action="store_true", help="do not re-run failures with waves")
    p.add_argument(
        "--batch",
        action="store_true",
        help="run the testcases of one entry, shape and seed in one simulator (a result each);"
        " a testcase that ends the simulator leaves the rest of its batch unrun",
    )
    p.add_argument(
        "--coverage",
        action="store_true",
        help="Verilator code coverage builds (line/branch, toggle, SVA covers);"
        " each job's coverage.dat goes to OUT/coverage/<job-id>.dat",
    )
    from siftqual.ground.variants import VARIANTS

    p.add_argument(
        "--variant",
        choices=list(VARIANTS),
        default="base",
        help="build variant: its Tmr/Ecc parameters go to every top that declares them",
    )


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``regress`` to the ``siftqual`` subcommands; its handler is :func:`run`."""
    p = subparsers.add_parser("regress", help="regression from the testlist (local or dask)")
    configure(p)
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run the regression; 0 all passed, 1 a job failed, 2 a user's mistake."""
    from siftqual.uvm_env.regress import runner, testlist

    try:
        entries = testlist.load(args.testlist)
        if args.block:
            entries = [e for e in entries if e.block in args.block]
        opt = runner.Options(
            profile=args.profile,
            seeds=args.seeds,
            jobs=args.jobs,
            dask=args.dask,
            test=tuple(args.test) if args.test else None,
            testcase=args.testcase,
            seed=args.seed,
            params=args.params,
            waves=args.waves,
            out=args.out,
            rtl_root=(args.rtl_root or runner.DEFAULT_RTL_ROOT).resolve(),
            variant=args.variant,
            rerun_failures=not args.no_rerun,
            batch=args.batch,
            coverage=args.coverage,
        )
        status, _, _ = runner.run(entries, opt)
        return status
    except SiftqualError as exc:
        print(f"siftqual: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("siftqual: interrupted", file=sys.stderr)
        return 130


class _Parser(argparse.ArgumentParser):
    """One-line errors, as the ``siftqual`` parser prints them."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"siftqual: error: {message} (see 'siftqual regress --help')\n")


def main(argv: Sequence[str] | None = None) -> int:
    """Stand-alone entry point (``python -m siftqual.uvm_env.regress``)."""
    p = _Parser(prog="siftqual regress", description="regression from the testlist")
    configure(p)
    return run(p.parse_args(argv))
