"""The model run on a capture: pcap in, the output files of `siftqual model` out.

Frames are processed as the receiver completes them, so memory stays at one
frame whatever the length of the capture.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path

import cv2
import numpy as np

from siftqual.net.packets import (
    GVSP_HEADER_LEN,
    PIXEL_FORMAT_BAYER_RG8,
    GvspHeader,
    GvspImageLeader,
    UdpFrame,
)
from siftqual.net.pcap import read_frames, write_frames

from .config import PipelineConfig
from .constants import N_OCTAVES
from .gvsp_rx import GvspReceiver
from .matcher import OVER_LIMIT, STORED, SUPPRESSED
from .pipeline import FramePipeline, FrameResult
from .record import to_hex
from .tx import Transmitter
from .types import MATCH_COLUMNS, RxFrame

FLAG_NAMES = ("MISSING_DATA", "TRUNCATED", "NO_TRAILER", "OVERSIZE", "DUPLICATE")
FATE_NAMES = {STORED: "stored", SUPPRESSED: "suppressed", OVER_LIMIT: "over_limit"}
_U32 = (1 << 32) - 1


def flag_names(flags: int) -> list[str]:
    """Names of the REQ-RX-14 bits set in ``flags``."""
    return [n for b, n in enumerate(FLAG_NAMES) if flags >> b & 1]


@dataclass
class Status:
    """REQ-STAT-1 counters of a whole run."""

    counters: dict[str, int] = field(default_factory=dict)

    def add(self, name: str, value: int) -> None:
        self.counters[name] = min(_U32, self.counters.get(name, 0) + int(value))


def keypoint_rows(res: FrameResult) -> Iterator[dict]:
    """keypoints.jsonl objects of one frame: every detection in stream order."""
    det, fm = res.det, res.match
    for n in range(len(det)):
        slot = int(fm.slot[n])
        yield {
            "frame": res.rx.frame_count,
            "block_id": res.rx.block_id,
            "index": n,
            "octave": int(det.octave[n]),
            "layer": int(det.layer[n]),
            "step": int(det.step[n]),
            "x": int(det.x[n]),
            "y": int(det.y[n]),
            "r": int(det.r[n]),
            "c": int(det.c[n]),
            "orientation": int(res.theta_k[n]),
            "polarity": int(det.polarity[n]),
            "score": int(det.score[n]),
            "fate": FATE_NAMES[int(fm.fate[n])],
            "slot": slot if slot >= 0 else None,
            "descriptor": res.desc[n].tolist(),
            "record": to_hex(res.records[n]),
        }


def match_rows(res: FrameResult) -> Iterator[dict]:
    """matches.jsonl objects of one frame (REQ-MATCH-8 order)."""
    for m in res.tx.matches.tolist():
        row = {"frame": res.rx.frame_count, "block_id": res.rx.block_id}
        row.update(dict(zip(MATCH_COLUMNS, m, strict=True)))
        yield row


def frame_row(res: FrameResult) -> dict:
    """frames.jsonl object: one per frame, also for frames without keypoints."""
    tx = res.tx
    return {
        "frame": res.rx.frame_count,
        "block_id": res.rx.block_id,
        "flags": res.rx.flags,
        "flag_names": flag_names(res.rx.flags),
        "kp_detected": res.kp_detected,
        "kp_in": tx.kp_in,
        "kp_suppressed": tx.kp_suppressed,
        "kp_over_limit": tx.kp_over_limit,
        "kp_stored": tx.kp_stored,
        "matches": int(tx.matches.shape[0]),
        "prev_stored": tx.prev_stored,
    }


def dump_stages(res: FrameResult, root: Path) -> None:
    """RGB and grey PNGs and every Gaussian/DoG layer as .npy for one frame."""
    d = root / f"frame_{res.rx.frame_count:05d}"
    d.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(d / "rgb.png"), cv2.cvtColor(res.rgb, cv2.COLOR_RGB2BGR))
    cv2.imwrite(str(d / "grey.png"), res.grey)
    np.save(d / "bayer.npy", res.rx.bayer)
    for octv in res.octaves or []:
        for i, g in enumerate(octv.gauss):
            np.save(d / f"gauss_o{octv.index}_l{i}.npy", g)
        for i, dog in enumerate(octv.dog):
            np.save(d / f"dog_o{octv.index}_l{i}.npy", dog)


@dataclass
class ModelRun:
    """Summary of one run of the model on a capture."""

    config: PipelineConfig
    frames: list[dict]
    status: dict[str, int]
    tx_packets: int


class ModelRunner:
    """Receiver, frame pipeline, matcher and transmitter chained together."""

    def __init__(self, cfg: PipelineConfig, keep_pyramid: bool = False) -> None:
        self.cfg, clamped = cfg.clamped()
        self.rx = GvspReceiver(self.cfg)
        self.pipe = FramePipeline(self.cfg, keep_pyramid=keep_pyramid)
        self.tx = Transmitter(self.cfg)
        self.status = Status()
        self.status.add("stat_cfg_clamped", clamped)

    def frame(self, rx: RxFrame) -> tuple[FrameResult, list[bytes]]:
        """One received frame through the pipeline and the transmitter."""
        res = self.pipe.process(rx)
        packets = self.tx.send(res.tx)
        s = self.status
        for k, n in enumerate(res.kp_detected):
            s.add(f"kp_detected_o{k}", n)
        s.add("kp_in", res.tx.kp_in)
        s.add("kp_suppressed", res.tx.kp_suppressed)
        s.add("kp_over_limit", res.tx.kp_over_limit)
        s.add("kp_stored", res.tx.kp_stored)
        s.add("matches_out", res.tx.matches.shape[0])
        s.add("frames_out", 1)
        s.add("tx_packets", len(packets))
        s.add("tx_bytes", sum(len(p) for p in packets))
        return res, packets

    def counters(self) -> dict[str, int]:
        """Receiver and pipeline counters, REQ-STAT-1 names."""
        out = {k: int(v) for k, v in asdict(self.rx.counters).items()}
        for k in range(N_OCTAVES):
            out.setdefault(f"kp_detected_o{k}", 0)
        for name in (
            "kp_in",
            "kp_suppressed",
            "kp_over_limit",
            "kp_stored",
            "matches_out",
            "frames_out",
            "tx_packets",
            "tx_bytes",
            "stat_cfg_clamped",
        ):
            out.setdefault(name, 0)
        out.update(self.status.counters)
        return out

    def results(self, eth_frames: Iterable[bytes]) -> Iterator[tuple[FrameResult, list[bytes]]]:
        """Feed a packet stream; yield each frame's result and output packets."""
        for eth in eth_frames:
            for rx in self.rx.feed(eth):
                yield self.frame(rx)
        for rx in self.rx.finish():
            yield self.frame(rx)


def run_capture(pcap: Path, out_dir: Path, cfg: PipelineConfig, dump: bool = False) -> ModelRun:
    """`siftqual model`: run the model on a capture and write OUTDIR."""
    return run_packets([data for _, data in read_frames(pcap)], out_dir, cfg, dump)


def run_packets(
    packets_in: list[bytes], out_dir: Path, cfg: PipelineConfig, dump: bool = False
) -> ModelRun:
    """The model on a list of Ethernet frames; writes the OUTDIR files."""
    out_dir.mkdir(parents=True, exist_ok=True)
    runner = ModelRunner(cfg, keep_pyramid=dump)
    frames: list[dict] = []
    tx_all: list[bytes] = []
    with (
        open(out_dir / "keypoints.jsonl", "w") as fk,
        open(out_dir / "matches.jsonl", "w") as fm,
        open(out_dir / "frames.jsonl", "w") as ff,
    ):
        for res, packets in runner.results(packets_in):
            for row in keypoint_rows(res):
                fk.write(json.dumps(row, separators=(",", ":")) + "\n")
            for row in match_rows(res):
                fm.write(json.dumps(row, separators=(",", ":")) + "\n")
            fr = frame_row(res)
            ff.write(json.dumps(fr) + "\n")
            frames.append(fr)
            tx_all.extend(packets)
            if dump:
                dump_stages(res, out_dir / "stages")
    # Output packets back to back at 1 Gb/s: 8 ns per byte plus 20 bytes of
    # preamble and inter-frame gap (pcap has no FCS: +4).
    ts, t = [], 0.0
    for p in tx_all:
        ts.append(t)
        t += (len(p) + 24) * 8e-9
    write_frames(out_dir / "tx.pcap", tx_all, ts)
    counters = runner.counters()
    status = {
        "config": runner_config_json(runner.cfg),
        "counters": counters,
        "frames": frames,
    }
    (out_dir / "status.json").write_text(json.dumps(status, indent=2) + "\n")
    return ModelRun(runner.cfg, frames, counters, len(tx_all))


def runner_config_json(cfg: PipelineConfig) -> dict:
    """The configuration as JSON-friendly values (addresses as text)."""
    out: dict = {}
    for k, v in asdict(cfg).items():
        if isinstance(v, bytes):
            out[k] = ":".join(f"{b:02x}" for b in v) if len(v) == 6 else ".".join(map(str, v))
        else:
            out[k] = v
    return out


def sniff_size(eth_frames: Iterable[bytes], udp_port: int) -> tuple[int, int] | None:
    """Sensor size named by the first BayerRG8 image leader on ``udp_port``.

    `siftqual model --size auto` builds the model for the camera in the
    capture, as an integrator would synthesise the design for its sensor.
    """
    for eth in eth_frames:
        try:
            f = UdpFrame.unpack(eth)
            if f.udp.dst_port != udp_port:
                continue
            hdr = GvspHeader.unpack(f.payload)
            if hdr.packet_format != 1 or hdr.ei:
                continue
            leader = GvspImageLeader.unpack(f.payload, GVSP_HEADER_LEN)
        except ValueError:
            continue
        if leader.pixel_format == PIXEL_FORMAT_BAYER_RG8:
            return leader.size_x, leader.size_y
    return None
