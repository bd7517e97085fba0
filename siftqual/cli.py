"""`siftqual` command line.

A user's mistake (bad file, option or value) prints one line,
``siftqual: error: ...``, and exits with status 2; never a traceback.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from siftqual.cli_args import add_registers, capture_size, config, size
from siftqual.ground.errors import SiftqualError


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error instead of usage plus message."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"siftqual: error: {message} (see 'siftqual {self._sub_name()}--help')\n")

    def _sub_name(self) -> str:
        parts = self.prog.split()
        return (" ".join(parts[1:]) + " ") if len(parts) > 1 else ""


def cmd_camera(args: argparse.Namespace) -> int:
    """Images to a BayerRG8 GVSP capture."""
    from siftqual.camera.capture import images_to_pcap, load_image
    from siftqual.camera.faults import FAULTS

    w, h = args.size
    cfg = config(args, w, h)
    faults: dict[int, list[str]] = {}
    for spec in args.fault or []:
        name, _, frame = spec.partition("@")
        if name not in FAULTS:
            raise SiftqualError(f"unknown fault {name!r}; known: {', '.join(sorted(FAULTS))}")
        try:
            idx = int(frame) if frame else 0
        except ValueError as exc:
            raise SiftqualError(f"bad fault frame in {spec!r}: expected NAME[@FRAME]") from exc
        if not 0 <= idx < len(args.images):
            raise SiftqualError(f"fault {spec!r}: frame {idx} out of range")
        faults.setdefault(idx, []).append(name)
    images = [load_image(p) for p in args.images]
    args.output.parent.mkdir(parents=True, exist_ok=True)
    info = images_to_pcap(
        images, args.output, cfg, payload_size=args.payload, faults=faults, seed=args.seed
    )
    print(f"{args.output}: {len(images)} frame(s) of {w}x{h} BayerRG8, {info.packets} packets")
    return 0


def cmd_model(args: argparse.Namespace) -> int:
    """The reference model on a capture."""
    from siftqual.model.run import run_packets
    from siftqual.net.pcap import read_frames

    packets = [d for _, d in read_frames(args.pcap)]
    w, h = capture_size(args, packets)
    cfg = config(args, w, h)
    t0 = time.perf_counter()
    run = run_packets(packets, args.output, cfg, dump=args.dump_stages)
    dt = time.perf_counter() - t0
    c = run.status
    flagged = sum(1 for f in run.frames if f["flags"])
    print(
        f"{args.output}: {len(run.frames)} frame(s) {w}x{h} ({flagged} flagged), "
        f"{c['kp_in']} keypoints, {c['kp_stored']} stored, {c['matches_out']} matches, "
        f"{run.tx_packets} output packets, {dt:.2f} s"
    )
    errors = {
        k: v
        for k, v in c.items()
        if k.startswith("rx_")
        and v
        and k not in ("rx_packets", "rx_accepted", "rx_frames", "rx_frames_flagged")
    }
    if errors:
        print("receiver errors: " + ", ".join(f"{k}={v}" for k, v in sorted(errors.items())))
    return 0


def cmd_sim(args: argparse.Namespace) -> int:
    """The RTL of the block whose ``sim`` plugin takes the input (a capture: the front
    end; a keypoint stream the model wrote: the matching core), or of ``--block``."""
    from siftqual.ground import blocks

    if not args.keypoints.is_file():
        raise SiftqualError(f"{args.keypoints}: no such file")
    plugins = {n: b.plugin("sim") for n, b in blocks.with_plugin("sim").items()}
    if args.block is not None:
        chosen = plugins[args.block]
        if not chosen.accepts(args.keypoints):
            raise SiftqualError(f"{args.keypoints}: --block {args.block} takes {chosen.INPUT}")
        return chosen.run(args)
    # Of the plugins that take the input, the one of the widest scope (its
    # PRECEDENCE: the whole pipeline's over the front end's) runs.
    takers = [p for p in plugins.values() if p.accepts(args.keypoints)]
    if takers:
        return max(takers, key=lambda p: getattr(p, "PRECEDENCE", 0)).run(args)
    takes = "; ".join(f"{n}: {p.INPUT}" for n, p in plugins.items())
    raise SiftqualError(f"{args.keypoints}: no block simulates this input ({takes})")


def cmd_synth(args: argparse.Namespace) -> int:
    """Synthesis resources of the matching core with Yosys, per target and variant."""
    import json

    from siftqual.ground import blocks
    from siftqual.ground.variants import VARIANTS
    from siftqual.synth import (
        QUICK_LIMIT_MAX,
        TARGETS,
        check_shape,
        format_table,
        report,
        synthesize_many,
    )

    shape = dict(blocks.by_top(args.top).parameters)  # the block's build, then the options
    if args.limit_max is None:
        args.limit_max = QUICK_LIMIT_MAX if args.quick else shape.get("LimitMax", 512)
    if "LimitMax" in shape:
        check_shape(args.limit_max, args.ways)
        shape.update(LimitMax=args.limit_max, P=args.ways)
    if args.size is not None and "W" in shape:  # the sensor shapes the image blocks
        shape.update(W=args.size[0], H=args.size[1])
    if args.jobs is not None and args.jobs < 1:
        raise SiftqualError(f"--jobs {args.jobs}: at least 1")
    if args.run:
        if args.target or args.variant:
            raise SiftqualError("--run names target and variant: not with --target/--variant")
        runs = []
        for pair in args.run:
            t, _, v = pair.partition(":")
            if t not in TARGETS or v not in VARIANTS:
                raise SiftqualError(
                    f"--run {pair}: expected TARGET:VARIANT, a target of "
                    f"{', '.join(TARGETS)} and a variant of {', '.join(VARIANTS)}"
                )
            if (t, v) not in runs:
                runs.append((t, v))
        variants = [v for _, v in runs]
    else:
        targets = _all_or(args.target or ["xc7k410t"], TARGETS)
        variants = _all_or(args.variant or ["base"], tuple(VARIANTS))
        runs = [(t, v) for t in targets for v in variants]
    what = " ".join(f"{k}={v}" for k, v in shape.items())
    print(f"siftqual synth: {len(runs)} run(s) of {args.top}, {what}", file=sys.stderr)
    mapper = args.lut_mapper or ("abc" if args.quick else "abc9")
    results = synthesize_many(
        runs, shape, jobs=args.jobs, cache=not args.no_cache, lut_mapper=mapper, top=args.top
    )
    print(format_table(results))
    for r in results:  # a block synthesized in parts (siftqual/synth_parts.py)
        for part in r.parts:
            what = ", ".join(f"{k} {part[k]:,}" for k in ("lut", "ff", "bram", "dsp"))
            print(f"  {r.target}: {part['instances']} x {part['top']} ({what} each)")
    if "base" not in variants:
        print("(add --variant base for the overhead ratios)")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report(results), indent=2) + "\n")
    return 0


def _all_or(chosen: list[str], every: tuple[str, ...]) -> list[str]:
    """The chosen names in order without repeats; 'all' stands for every one."""
    out: list[str] = []
    for c in chosen:
        for name in every if c == "all" else (c,):
            if name not in out:
                out.append(name)
    return out


def cmd_qualify(args: argparse.Namespace) -> int:
    """The main job: camera, model and figures on bundled real images."""
    from siftqual.qualify import qualify

    return qualify(args.out, quick=args.quick)


def cmd_bench(args: argparse.Namespace) -> int:
    """Quality and speed benchmarks, side by side."""
    from siftqual.bench.run import main as bench_main

    bench_main(args.out, full=not args.quick, sections=args.only)
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    p = _Parser(prog="siftqual", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    c = sub.add_parser("camera", help="images to a BayerRG8 GVSP pcap (camera simulator)")
    c.add_argument("images", nargs="+", help="image files, or skimage:NAME for bundled data")
    c.add_argument("-o", "--output", type=Path, required=True, help="output .pcap")
    c.add_argument("--size", type=size, default=(2048, 1088), help="sensor WxH (2048x1088)")
    c.add_argument("--payload", type=int, default=1464, help="image bytes per GVSP packet")
    c.add_argument(
        "--fault",
        action="append",
        metavar="NAME[@FRAME]",
        help="inject a malformed-packet class into a frame (repeatable)",
    )
    c.add_argument("--seed", type=int, default=1, help="seed for fault placement")
    add_registers(c)
    c.set_defaults(func=cmd_camera)

    m = sub.add_parser("model", help="run the reference model on a GVSP capture")
    m.add_argument("pcap", type=Path)
    m.add_argument("-o", "--output", type=Path, required=True, help="output directory")
    m.add_argument(
        "--size",
        default="auto",
        help="sensor WxH the model is built for; 'auto' takes it from the first leader",
    )
    m.add_argument(
        "--dump-stages", action="store_true", help="also write RGB/grey PNGs and pyramid .npy"
    )
    add_registers(m)
    m.set_defaults(func=cmd_model)

    s = sub.add_parser(
        "sim", help="run the RTL: the whole pipeline on a capture, the matcher on keypoints.jsonl"
    )
    s.add_argument(
        "keypoints",
        type=Path,
        metavar="CAPTURE|KEYPOINTS",
        help="a GVSP capture (.pcap: the whole pipeline; --block frontend: receiver, "
        "demosaic, grey) or the keypoints.jsonl of `siftqual model` (matching core)",
    )
    s.add_argument(
        "--size", default="auto", help="capture only: sensor WxH; 'auto' from the first leader"
    )
    s.add_argument("-o", "--output", type=Path, required=True, help="output directory")
    from siftqual.ground.blocks import with_plugin  # light: the block descriptions

    s.add_argument(
        "--block",
        choices=list(with_plugin("sim")),
        help="the block to simulate (default: the one whose sim takes the input)",
    )
    s.add_argument(
        "--dump-stages",
        action="store_true",
        help="capture only: also write each frame's RGB and grey (--block frontend: the "
        "RTL pyramid's layers as .npy) in the layout of `siftqual model --dump-stages`",
    )
    s.add_argument("--frames", type=Path, help="frames.jsonl (default: beside KEYPOINTS)")
    s.add_argument(
        "--status", type=Path, help="model status.json for the registers (default: beside)"
    )
    s.add_argument("--limit-max", type=int, default=4096, help="LimitMax parameter (4096)")
    s.add_argument("-P", "--ways", type=int, default=1, help="descriptors compared per clock (1)")
    s.add_argument("--stall", type=int, default=0, help="output backpressure, percent of cycles")
    s.add_argument("--seed", type=int, default=1, help="seed of the backpressure pattern")
    s.add_argument(
        "--line-rate",
        action="store_true",
        help="capture only: frames back to back at one byte per clock, not at the "
        "capture's packet times",
    )
    add_registers(s)
    s.set_defaults(func=cmd_sim)

    from siftqual.ground.variants import VARIANTS  # light; siftqual.synth is not imported here

    synth_targets = ("xc7k410t", "ng-ultra")  # siftqual.synth.TARGETS
    y = sub.add_parser("synth", help="synthesis resources of an RTL block (Yosys)")
    from siftqual.ground.blocks import synth_tops  # light: the block descriptions

    tops = list(synth_tops())
    y.add_argument(
        "--top",
        default="match_top",
        choices=tops,
        help=f"the block's top: {', '.join(tops)} (match_top)",
    )
    y.add_argument("--size", type=size, help="W x H of a front-end block (2048x1088)")
    y.add_argument(
        "--target",
        action="append",
        choices=[*synth_targets, "all"],
        help="xc7k410t (default) or ng-ultra; repeatable, or 'all'",
    )
    y.add_argument(
        "--variant",
        action="append",
        choices=[*VARIANTS, "all"],
        help="base (default), tmr, ecc, hardened; repeatable, or 'all'",
    )
    y.add_argument(
        "--run",
        action="append",
        metavar="TARGET:VARIANT",
        help="one run (e.g. ng-ultra:hardened), repeatable, instead of every --target x --variant",
    )
    y.add_argument("--limit-max", type=int, help="slots per bank (512: the paper's 490 features)")
    y.add_argument("-P", "--ways", type=int, default=1, help="descriptors compared per clock (1)")
    y.add_argument(
        "--quick",
        action="store_true",
        help="LimitMax 64 unless --limit-max is given, ABC's area LUT mapper on NG-Ultra (fast)",
    )
    y.add_argument(
        "--lut-mapper",
        choices=("abc9", "abc"),
        help="abc9 (the flows' own) or abc (area, NG-Ultra only); --quick takes abc",
    )
    y.add_argument("-j", "--jobs", type=int, help="Yosys runs at once (default: CPU count)")
    y.add_argument(
        "--no-cache", action="store_true", help="run Yosys even if build/synth has the result"
    )
    y.add_argument("--json", type=Path, help="also write results and overheads as JSON")
    y.set_defaults(func=cmd_synth)

    from siftqual.fault_injection.cli import add_parser as add_campaign

    add_campaign(sub)

    from siftqual.reports.cli import add_parser as add_report

    add_report(sub)

    from siftqual.coverage.cli import add_parser as add_coverage

    add_coverage(sub)

    from siftqual.uvm_env.regress.cli import add_parser as add_regress

    add_regress(sub)

    q = sub.add_parser("qualify", help="the main job on bundled real images")
    q.add_argument("--out", type=Path, default=Path("build/qualify"))
    q.add_argument("--quick", action="store_true", help="fewer images")
    q.set_defaults(func=cmd_qualify)

    b = sub.add_parser("bench", help="quality and speed figures, measured side by side")
    b.add_argument("--out", type=Path, default=Path("build/bench"))
    b.add_argument("--quick", action="store_true")
    from siftqual.bench.section import names as bench_sections  # light: no plugin imported

    b.add_argument(
        "--only", nargs="+", choices=bench_sections(), help="sections to run (every one)"
    )
    b.set_defaults(func=cmd_bench)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the `siftqual` console script."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except SiftqualError as exc:
        print(f"siftqual: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # an unreadable input or unwritable output path
        where = f": {exc.filename}" if exc.filename else ""
        print(f"siftqual: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("siftqual: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
