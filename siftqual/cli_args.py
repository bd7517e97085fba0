"""Option helpers shared by the commands: sizes, the registers as options, the
configuration they make and a capture's sensor size (siftqual/cli.py and the
blocks' ``sim`` plugins)."""

from __future__ import annotations

import argparse
import sys

from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig


def size(text: str) -> tuple[int, int]:
    from siftqual.model.config import parse_size

    try:
        return parse_size(text)
    except SiftqualError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from exc


def add_registers(p: argparse.ArgumentParser) -> None:
    """Run-time registers of REQ-SYS-3 as options (defaults are the reset values)."""
    g = p.add_argument_group("configuration registers (dut/SPEC.md REQ-SYS-3)")
    g.add_argument("--port", dest="rx_udp_port", type=int, help="GVSP UDP port (20202)")
    g.add_argument("--contrast-threshold", type=int, help="DoG threshold, U8.4 units")
    g.add_argument("--feature-limit", type=int, help="keypoints stored per frame (490)")
    g.add_argument("--suppress-radius", type=int, help="suppression radius in pixels (3)")
    g.add_argument("--match-threshold", type=int, help="largest accepted L1 distance")
    g.add_argument(
        "--ratio",
        dest="ratio_enable",
        action=argparse.BooleanOptionalAction,
        help="Lowe ratio test on or off (on)",
    )
    g.add_argument("--ratio-q8", type=int, help="ratio in 1/256 (192 = 0.75)")


def config(args: argparse.Namespace, width: int, height: int) -> PipelineConfig:
    """The configuration the register options set over the reset values."""

    regs = {
        k: getattr(args, k)
        for k in (
            "rx_udp_port",
            "contrast_threshold",
            "feature_limit",
            "suppress_radius",
            "match_threshold",
            "ratio_enable",
            "ratio_q8",
        )
        if getattr(args, k, None) is not None
    }
    return PipelineConfig(width=width, height=height, **regs)


def capture_size(args: argparse.Namespace, packets: list[bytes]) -> tuple[int, int]:
    """The sensor size of a capture: --size, or 'auto' from its first image leader."""
    from siftqual.model.run import sniff_size

    if args.size != "auto":
        return size(args.size)
    port = args.rx_udp_port if args.rx_udp_port is not None else 20202
    found = sniff_size(packets, port)
    if found is None:
        raise SiftqualError(
            f"{args.pcap}: no BayerRG8 image leader on UDP port {port}; give --size WxH"
        )
    return found


def sim_verdict(difference: str | None, what: str) -> int:
    """The end of ``siftqual sim``: the first difference from the model on stderr and
    exit status 1, or that the RTL's ``what`` equals the model's and 0."""
    if difference:
        print(f"siftqual: sim: RTL differs from the model: {difference}", file=sys.stderr)
        return 1
    print(f"RTL output identical to the model ({what})")
    return 0
