"""``siftqual coverage``: merge functional coverage, check the testplan's closure.

    siftqual coverage merge DIR... -o OUT [--campaign DB ...]
    siftqual coverage closure --testplan coverage/testplan.yaml --junit J.xml [J2.xml ...]
        [--functional functional.json] [--code summary.json]
        [--waivers coverage/waivers.yaml] -o closure.json

Code-coverage subcommands live in ``siftqual/coverage/code.py``: when that
module exists and defines ``add_parsers(subparsers)``, it is called with the
``coverage`` subparsers here, so its commands sit beside these two.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import json
import sys
from pathlib import Path

#: The module of the Verilator code-coverage subcommands (another owner's file).
CODE_MODULE = "siftqual.coverage.code"


def cmd_merge(args: argparse.Namespace) -> int:
    """Merge every run database of the folders (and campaigns) into OUT."""
    from siftqual.coverage.functional import merge, run_files
    from siftqual.ground.errors import SiftqualError

    outdir = args.output.resolve()
    files = [f for f in run_files(args.dirs) if outdir not in f.resolve().parents]
    if not files and not args.campaign:
        raise SiftqualError(
            f"no coverage database (*.xml) in {', '.join(map(str, args.dirs))}"
            " (set SIFTQUAL_COVERAGE_DIR for the runs)"
        )
    doc = merge(args.dirs, args.output, args.campaign or [])
    t = doc["total"]
    print(
        f"{args.output / 'functional.json'}: {doc['runs']} run(s), "
        f"{t['covered']}/{t['bins']} bins covered ({t['percent']:.1f} %)"
    )
    for g in doc["covergroups"]:
        holes = ", ".join(g["holes"][:6]) + (" ..." if len(g["holes"]) > 6 else "")
        print(f"  {g['name']:12} {100 * g['coverage']:5.1f} %  {holes}")
    return 0


def cmd_closure(args: argparse.Namespace) -> int:
    """The closure of the testplan; exit 1 when it is not closed."""
    from siftqual.coverage.closure import closure

    doc = closure(
        args.testplan,
        args.junit,
        functional=args.functional,
        code=args.code,
        waivers=args.waivers,
        spec=args.spec,
    )
    unused = doc.pop("unused_waivers")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(doc, indent=1) + "\n")
    counts: dict[str, int] = {}
    for r in doc["requirements"]:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    summary = ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
    print(f"{args.output}: {len(doc['requirements'])} requirements: {summary}")
    for w in unused:
        print(f"siftqual: coverage closure: note: waiver {w!r} matches no hole", file=sys.stderr)
    if doc["closed"]:
        print("closed: every requirement passes or is waived")
        return 0
    for p in doc["problems"][:50]:
        print(f"siftqual: coverage closure: {p}", file=sys.stderr)
    more = len(doc["problems"]) - 50
    if more > 0:
        print(
            f"siftqual: coverage closure: ... and {more} more (see {args.output})", file=sys.stderr
        )
    print(f"not closed: {len(doc['problems'])} problem(s)")
    return 1


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Register ``siftqual coverage`` with its ``merge`` and ``closure`` subcommands."""
    from siftqual.coverage.testplan import SPEC, TESTPLAN, WAIVERS

    c = sub.add_parser("coverage", help="functional coverage merge and testplan closure")
    cs = c.add_subparsers(dest="coverage_command", required=True, parser_class=type(c))

    m = cs.add_parser("merge", help="merge functional coverage databases of runs and campaigns")
    m.add_argument("dirs", nargs="+", type=Path, metavar="DIR", help="folders of run databases")
    m.add_argument("-o", "--output", type=Path, required=True, help="output folder")
    m.add_argument(
        "--campaign",
        action="append",
        type=Path,
        metavar="DB",
        help="SEU campaign SQLite database (site class x outcome); repeatable",
    )
    m.set_defaults(func=cmd_merge)

    k = cs.add_parser("closure", help="status of every SPEC requirement from the testplan")
    k.add_argument("--testplan", type=Path, default=TESTPLAN, help="(coverage/testplan.yaml)")
    k.add_argument("--junit", type=Path, nargs="+", required=True, help="JUnit XML results")
    k.add_argument("--functional", type=Path, help="functional.json of `coverage merge`")
    k.add_argument("--code", type=Path, help="code coverage summary.json")
    k.add_argument("--waivers", type=Path, default=None, help=f"waivers YAML (e.g. {WAIVERS})")
    k.add_argument("--spec", type=Path, default=SPEC, help="the SPEC (dut/SPEC.md)")
    k.add_argument("-o", "--output", type=Path, required=True, help="closure.json to write")
    k.set_defaults(func=cmd_closure)

    if importlib.util.find_spec(CODE_MODULE) is not None:
        code = importlib.import_module(CODE_MODULE)
        hook = getattr(code, "add_parsers", None)
        if hook is not None:
            hook(cs)
