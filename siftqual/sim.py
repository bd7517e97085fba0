"""`siftqual sim`: the RTL matching core on a keypoint stream the model wrote.

The keypoints of ``keypoints.jsonl`` (every detection in stream order) and
the frames of ``frames.jsonl`` (also those without keypoints) become the
keypoint-stream beats of REQ-KPS-1; the registers come from the model's
``status.json`` so that both ran with the same configuration.  The RTL runs
in the plain Verilator C++ harness; its output packets are written as
``tx.pcap``, decoded into ``matches.jsonl`` and its status registers into
``status.json``, all in the model's formats.  They are compared with the
model: the model's own files beside KEYPOINTS.jsonl when present, and the
stream-level model (MatchCore) on the same beats always.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from pathlib import Path

from siftqual.dut.match.dv import match_harness as harness
from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Beat, MatchCore
from siftqual.model.record import from_hex
from siftqual.model.tx import parse_output
from siftqual.model.tx_fields import first_difference
from siftqual.model.types import MATCH_COLUMNS
from siftqual.net.pcap import read_frames, write_frames

_CONFIG_KEYS = (
    "feature_limit",
    "suppress_radius",
    "match_threshold",
    "ratio_enable",
    "ratio_q8",
    "tx_src_port",
    "tx_dst_port",
    "tx_max_payload",
)


def _jsonl(path: Path) -> list[dict]:
    try:
        text = path.read_text()
    except UnicodeDecodeError:
        raise SiftqualError(f"{path}: not a keypoint file (not UTF-8 text)") from None
    rows = []
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError as exc:
            raise SiftqualError(f"{path}:{n}: not JSON ({exc.msg})") from exc
    return rows


def load_beats(keypoints: Path, frames: Path | None, rows: int) -> list[Beat]:
    """The keypoint stream of a model run (REQ-KPS-1) for a sensor of ``rows`` rows."""
    kps = _jsonl(keypoints)
    by_frame: dict[int, list[dict]] = {}
    try:
        for kp in kps:
            by_frame.setdefault(int(kp["frame"]), []).append(kp)
        if frames is not None and frames.is_file():
            meta = [(int(f["frame"]), int(f["block_id"]), int(f["flags"])) for f in _jsonl(frames)]
        else:  # frames without keypoints cannot be recovered from keypoints.jsonl alone
            meta = [(f, int(v[0].get("block_id", 0)), 0) for f, v in sorted(by_frame.items())]
        beats: list[Beat] = []
        for frame, block_id, flags in meta:
            # As the pipeline's detector sends it: the flags on EOF only (REQ-KPS-4).
            beats.append(Beat.sof(frame, block_id, 0, rows))
            for kp in sorted(by_frame.get(frame, []), key=lambda k: int(k["index"])):
                beats.append(Beat.kp(bytes(from_hex(kp["record"])), int(kp["score"])))
            beats.append(Beat.eof(flags))
    except (KeyError, TypeError, ValueError) as exc:
        raise SiftqualError(f"{keypoints}: malformed keypoint or frame line ({exc})") from exc
    if not beats:
        raise SiftqualError(f"{keypoints}: no frame to simulate (no keypoints and no frames.jsonl)")
    return beats


def load_config(status: Path | None, overrides: dict[str, object]) -> PipelineConfig:
    """The model run's registers (its status.json), with command-line overrides."""
    regs: dict[str, object] = {}
    if status is not None and status.is_file():
        try:
            cfg = json.loads(status.read_text())["config"]
        except (json.JSONDecodeError, KeyError) as exc:
            raise SiftqualError(f"{status}: not a model status.json") from exc
        regs = {k: cfg[k] for k in _CONFIG_KEYS if k in cfg}
        regs.update(width=cfg.get("width", 2048), height=cfg.get("height", 1088))
    regs.update({k: v for k, v in overrides.items() if v is not None})
    return PipelineConfig(**regs)  # type: ignore[arg-type]


@dataclass
class SimOutcome:
    """Result of one `siftqual sim` run."""

    packets: int
    frames: int
    matches: int
    cycles_per_frame: list[int]
    total_cycles: int
    difference: str | None


def match_rows(packets: list[bytes]) -> list[dict]:
    """matches.jsonl rows decoded from output packets (the model's format)."""
    rows = []
    for fr in parse_output(packets):
        for m in fr.matches.tolist():
            row = {"frame": fr.frame_count, "block_id": fr.block_id}
            row.update(dict(zip(MATCH_COLUMNS, m, strict=True)))
            rows.append(row)
    return rows


def simulate(
    keypoints: Path,
    out: Path,
    frames: Path | None = None,
    status: Path | None = None,
    overrides: dict[str, object] | None = None,
    limit_max: int = 4096,
    ways: int = 1,
    stall_percent: int = 0,
    seed: int = 1,
) -> SimOutcome:
    """Run the RTL on a model's keypoint stream; write OUTDIR; compare."""
    src = keypoints.parent
    frames = frames if frames is not None else src / "frames.jsonl"
    status = status if status is not None else src / "status.json"
    cfg = load_config(status, overrides or {})
    beats = load_beats(keypoints, frames, cfg.height)
    expected = MatchCore(cfg, feature_limit_max=limit_max)
    exp_packets = expected.feed_all(beats)

    exe = harness.build(limit_max=limit_max, ways=ways)
    res = harness.run(exe, harness.stimulus_for(beats, cfg, stall_percent, seed), out / "work")
    out.mkdir(parents=True, exist_ok=True)
    ts, t = [], 0.0
    for p in res.packets:
        ts.append(t)
        t += (len(p) + 24) * 8e-9
    write_frames(out / "tx.pcap", res.packets, ts)
    diff = None if not res.timed_out else "the RTL did not finish (timeout)"
    try:
        rows = match_rows(res.packets)
    except SiftqualError as exc:
        rows, diff = [], diff or f"RTL output does not decode: {exc}"
    with open(out / "matches.jsonl", "w") as f:
        for row in rows:
            f.write(json.dumps(row, separators=(",", ":")) + "\n")
    cycles = [e - s for s, e in zip(res.sof_cycles, res.frame_end_cycles, strict=False)]
    counters = res.counters()
    (out / "status.json").write_text(
        json.dumps(
            {
                "config": {k: getattr(cfg, k) for k in ("width", "height", *_CONFIG_KEYS)},
                "counters": counters,
                "rtl": {
                    "limit_max": limit_max,
                    "ways": ways,
                    "stall_percent": stall_percent,
                    "cycles_per_frame": cycles,
                    "total_cycles": res.total_cycles,
                },
            },
            indent=2,
        )
        + "\n"
    )
    diff = diff or first_difference(exp_packets, res.packets)
    if diff is None:
        model_pcap = src / "tx.pcap"
        if model_pcap.is_file() and model_pcap.resolve() != (out / "tx.pcap").resolve():
            d = first_difference([p for _, p in read_frames(model_pcap)], res.packets)
            diff = f"against the model's {model_pcap}: {d}" if d else None
    if diff is None:
        bad = {k: (v, counters[k]) for k, v in expected.counters.items() if counters[k] != v}
        if bad:
            k, (e, a) = next(iter(bad.items()))
            diff = f"status register {k}: expected {e}, got {a}"
    return SimOutcome(
        len(res.packets), len(res.sof_cycles), len(rows), cycles, res.total_cycles, diff
    )


#: What this block's ``siftqual sim`` takes (the block's sim plugin, block.yaml).
INPUT = "the keypoints.jsonl of `siftqual model`"


def accepts(path: Path) -> bool:
    """The sim plugin's test: a JSON-lines file, not a capture (its first byte opens an
    object, or the file is empty)."""
    with path.open("rb") as f:
        head = f.read(64).lstrip()
    return not head or head[:1] == b"{"


def run(args: argparse.Namespace) -> int:
    """``siftqual sim KEYPOINTS.jsonl``: the RTL matching core on a keypoint stream the
    model wrote, compared with the model (packets and status registers)."""
    if args.dump_stages:
        raise SiftqualError("--dump-stages: only with a capture (the pyramid runs on its frames)")
    overrides = {
        k: getattr(args, k)
        for k in ("feature_limit", "suppress_radius", "match_threshold", "ratio_enable", "ratio_q8")
        if getattr(args, k, None) is not None
    }
    if not 0 <= args.stall < 100:
        raise SiftqualError(f"--stall {args.stall}: a percentage from 0 to 99")
    o = simulate(
        args.keypoints,
        args.output,
        frames=args.frames,
        status=args.status,
        overrides=overrides,
        limit_max=args.limit_max,
        ways=args.ways,
        stall_percent=args.stall,
        seed=args.seed,
    )
    mean = sum(o.cycles_per_frame) / len(o.cycles_per_frame) if o.cycles_per_frame else 0
    print(
        f"{args.output}: RTL match_top (LimitMax={args.limit_max}, P={args.ways}): "
        f"{o.frames} frame(s), {o.matches} matches, {o.packets} packets, "
        f"{mean:.0f} cycles/frame mean, {o.total_cycles} cycles"
    )
    from siftqual.cli_args import sim_verdict

    return sim_verdict(o.difference, "packets and status registers")
