"""The whole pipeline's expected outputs from the model, and the first difference.

:func:`predict` runs the reference model (``siftqual.model.run.ModelRunner``,
what ``siftqual model`` runs) on a capture's Ethernet frames with the
engines and feature-limit bound of the RTL build, and keeps what the
pipeline top shows: each front-end frame (its metadata, and its RGB and
grey with ``pixels``), the keypoint stream (REQ-KPS-1), the output packets
and every register value of the windows the top decodes.  :func:`compare`
names the first place the RTL's run (``top_harness.Result``) differs, in
pipeline order: frames, the keypoint stream, the packets, the registers.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from siftqual.dut.top.dv import top_harness as harness
from siftqual.ground import regmap
from siftqual.model.config import PipelineConfig
from siftqual.model.constants import KP_OVERFLOW, N_OCTAVES
from siftqual.model.match_core import Beat, Kind, MatchCore
from siftqual.model.pipeline import FrameResult, eof_flags
from siftqual.model.run import ModelRunner, frame_row
from siftqual.model.tx_fields import first_difference

_KIND = {Kind.KP: harness.KP, Kind.SOF: harness.SOF, Kind.EOF: harness.EOF}
_KIND_NAME = {harness.KP: "KP", harness.SOF: "SOF", harness.EOF: "EOF"}


@dataclass
class ModelFrame:
    """What the pipeline top shows of one frame the model processed."""

    frame_count: int
    block_id: int
    flags: int
    rgb: np.ndarray | None  #: (H, W, 3), with pixels only
    grey: np.ndarray | None  #: (H, W)


@dataclass
class Expected:
    """The model's run of a capture, as the pipeline top shows it."""

    cfg: PipelineConfig
    frames: list[ModelFrame] = field(default_factory=list)
    beats: list[Beat] = field(default_factory=list)
    packets: list[bytes] = field(default_factory=list)
    registers: dict[str, int] = field(default_factory=dict)  #: model name -> value
    frame_rows: list[dict] = field(default_factory=list)  #: frames.jsonl of the model


def model_config(cfg: PipelineConfig, params: Mapping[str, int]) -> PipelineConfig:
    """``cfg`` as the RTL build ``params`` runs it: its engines (REQ-KP-7)."""
    return cfg.replace(engines=tuple(int(params[f"NE{k}"]) for k in range(N_OCTAVES)))


def predict(
    packets: Sequence[bytes], cfg: PipelineConfig, params: Mapping[str, int], pixels: bool = False
) -> Expected:
    """The model on ``packets`` with the build ``params``' engines and LimitMax."""
    cfg = model_config(cfg, params)
    limit_max = int(params["LimitMax"])
    held, _ = cfg.clamped()  # FEATURE_LIMIT saturates at the build's LimitMax too
    runner = ModelRunner(held.replace(feature_limit=min(held.feature_limit, limit_max)))
    exp = Expected(runner.cfg)
    results: list[FrameResult] = []
    for res, pkts in runner.results(packets):
        rx = res.rx
        keep = (res.rgb, res.grey) if pixels else (None, None)
        exp.frames.append(ModelFrame(rx.frame_count, rx.block_id, rx.flags, *keep))
        exp.beats.extend(res.beats())
        exp.packets.extend(pkts)
        exp.frame_rows.append(frame_row(res))
        results.append(res)
    core = MatchCore(cfg, feature_limit_max=limit_max)
    core.feed_all(exp.beats)
    exp.registers = _registers(runner, core, results)
    return exp


def _registers(runner: ModelRunner, core: MatchCore, results: list[FrameResult]) -> dict[str, int]:
    """Every predicted register value of the top's windows, by model name."""
    u32, u16 = (1 << 32) - 1, (1 << 16) - 1
    c = runner.counters()
    out = {k: int(v) for k, v in core.counters.items()}
    out.update({k: int(v) for k, v in core.hardened.items() if k in regmap.HARDENED_REGS})
    out.update({k: int(c[k]) for k in regmap.FRONTEND_COUNTER_REGS if k in c})
    flags = [eof_flags(r.rx.flags, r.kp_dropped) for r in results]
    for k in range(N_OCTAVES):
        out[f"kp_detected_o{k}"] = min(u32, sum(r.kp_detected[k] for r in results))
        out[f"kp_dropped_o{k}"] = min(u32, sum(r.kp_dropped[k] for r in results))
        out[f"kp_lost_o{k}"] = 0  # the model's engines never fall behind (REQ-KP-7)
        out[f"det_overflow_o{k}"] = 0
    out["kp_frames"] = len(results) & u16
    out.update(
        err_rx_flagged=int(any(r.rx.flags for r in results)),
        err_kp_overflow=int(any(f & KP_OVERFLOW for f in flags)),
        err_kp_lost=0,
        err_det_overflow=0,
        err_abandoned=0,
        last_frame_flags=flags[-1] if flags else 0,
        frames_flagged=sum(1 for f in flags if f),
        frames_in=len(results),
    )
    return out


#: The status fields the top's windows hold: model name -> register name.
STATUS_REGS = {
    **regmap.COUNTER_REGS,
    **regmap.HARDENED_REGS,
    **regmap.FRONTEND_COUNTER_REGS,
    **regmap.SUMMARY_REGS,
}


def rtl_registers(dump: Mapping[int, int]) -> dict[str, int]:
    """The RTL's register dump (byte address -> word) under the model's names: every
    field of :data:`STATUS_REGS`."""
    out = {}
    for model_name, reg_name in STATUS_REGS.items():
        reg = regmap.REGISTERS[reg_name]
        f = next(f for f in reg.fields if f.model_name == model_name)
        out[model_name] = dump.get(reg.addr, 0) >> f.lsb & ((1 << f.width) - 1)
    return out


def beat_fields(kind: int, data: bytes, score: int) -> dict[str, int | str]:
    """The fields of a keypoint-stream beat that REQ-KPS-1 defines (others are ignored)."""
    v = int.from_bytes(data, "big")
    if kind == harness.SOF:
        return {
            "flags": v & 0xFFFF,
            "block_id": v >> 16 & 0xFFFF,
            "frame_count": v >> 32 & 0xFFFF,
            "rows": v >> 48 & 0xFFF,
        }
    if kind == harness.EOF:
        return {"flags": v & 0xFFFF}
    return {"record": data.hex(), "score": score}


def _model_beat(b: Beat) -> tuple[int, dict[str, int | str]]:
    kind = _KIND[b.kind]
    if kind == harness.SOF:
        return kind, {"flags": b.flags, "block_id": b.block_id, "frame_count": b.frame_count,
                      "rows": b.rows}  # fmt: skip
    if kind == harness.EOF:
        return kind, {"flags": b.flags}
    return kind, {"record": b.record.hex(), "score": b.score}


def beats_difference(expected: Sequence[Beat], got: Sequence[harness.Beat]) -> str | None:
    """The first keypoint-stream beat that differs (its frame, index and field)."""
    frame = -1
    for n, (e, g) in enumerate(zip(expected, got, strict=False)):
        ek, ef = _model_beat(e)
        if ek == harness.SOF:
            frame = int(ef["frame_count"])
        if g.kind != ek:
            got_kind = _KIND_NAME.get(g.kind, g.kind)
            return (
                f"keypoint stream beat {n} (frame {frame}): {got_kind}, expected {_KIND_NAME[ek]}"
            )
        gf = beat_fields(g.kind, g.data, g.score)
        for name, want in ef.items():
            if gf[name] != want:
                where = f"keypoint stream beat {n} ({_KIND_NAME[ek]} of frame {frame})"
                if name == "record":
                    return f"{where}: {_record_difference(str(want), str(gf[name]))}"
                return f"{where}: {name} {gf[name]}, expected {want}"
    if len(expected) != len(got):
        return f"keypoint stream: {len(got)} beats, expected {len(expected)}"
    return None


def _record_difference(want: str, got: str) -> str:
    """The first differing field of two records (REQ-REC-1) as hex text."""
    w, g = int(want, 16), int(got, 16)
    fields = (
        ("second orientation", 1799, 1), ("frame flag", 1798, 1), ("polarity", 1797, 1),
        ("orientation", 1792, 5), ("octave", 1790, 2), ("Y", 1779, 11), ("X", 1768, 11),
    )  # fmt: skip
    for name, lsb, width in fields:
        a, b = w >> lsb & ((1 << width) - 1), g >> lsb & ((1 << width) - 1)
        if a != b:
            return f"record {name} {b}, expected {a}"
    for j in range(136):
        a, b = w >> 13 * j & 0x1FFF, g >> 13 * j & 0x1FFF
        if a != b:
            return f"record descriptor value q_{j} {b}, expected {a}"
    return "record differs"


def frames_difference(exp: Expected, res: harness.Result) -> str | None:
    """The first front-end frame whose metadata, RGB or grey differ."""
    for n, (e, g) in enumerate(zip(exp.frames, res.frames, strict=False)):
        for name in ("frame_count", "block_id", "flags"):
            if getattr(e, name) != getattr(g, name):
                return (
                    f"front-end frame {n}: {name} {getattr(g, name)}, expected {getattr(e, name)}"
                )
        if e.rgb is None or not g.pixels.size:
            continue
        h, w = e.grey.shape  # type: ignore[union-attr]
        if g.pixels.shape[0] != w * h:
            return f"front-end frame {n}: {g.pixels.shape[0]} pixels, expected {w * h}"
        got = g.pixels.reshape(h, w, 4)
        for stage, a, b in (("RGB", e.rgb, got[..., :3]), ("grey", e.grey, got[..., 3])):
            bad = np.argwhere(a != b)
            if bad.size:
                y, x = (int(v) for v in bad[0][:2])
                return (
                    f"front-end frame {n} {stage} pixel (x {x}, y {y}): "
                    f"{b[y, x].tolist()}, expected {a[y, x].tolist()}"
                )
    if len(exp.frames) != len(res.frames):
        return f"front end: {len(res.frames)} frames, expected {len(exp.frames)}"
    return None


def registers_difference(exp: Expected, res: harness.Result) -> str | None:
    """The first register value that differs from the model's."""
    got = rtl_registers(res.registers)
    for name, want in exp.registers.items():
        if name in got and got[name] != want:
            return f"register {STATUS_REGS.get(name, name)} ({name}): {got[name]}, expected {want}"
    return None


def compare(exp: Expected, res: harness.Result) -> str | None:
    """The first difference of the RTL's run from the model's, in pipeline order."""
    if res.timed_out:
        return "the RTL did not finish (the cycle limit)"
    return (
        frames_difference(exp, res)
        or beats_difference(exp.beats, res.beats)
        or first_difference(exp.packets, res.packets)
        or registers_difference(exp, res)
    )
