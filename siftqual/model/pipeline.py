"""The whole reference model, stage by stage, with every intermediate kept.

``FramePipeline`` is the predictor the scoreboard calls: one RxFrame in, one
FrameResult out, holding the RGB and grey images, the pyramid, the detections
in stream order with orientation, descriptor and record, the matcher's
decisions and the TxFrame handed to the transmitter.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .config import PipelineConfig
from .constants import KP_OVERFLOW, N_OCTAVES
from .demosaic import demosaic_rggb, rgb_to_grey
from .keypoint_stream import KeypointStream, keypoint_stream
from .keypoints import Detections
from .match_core import Beat
from .matcher import OVER_LIMIT, SUPPRESSED, FrameMatch, Matcher
from .pyramid import Octave
from .record import mark_flagged
from .types import RxFrame, TxFrame


@dataclass
class FrameResult:
    """Everything the model computed for one frame."""

    rx: RxFrame
    rgb: np.ndarray  #: (H, W, 3) uint8 (REQ-BAYER-4)
    grey: np.ndarray  #: (H, W) uint8
    det: Detections  #: the keypoint stream in order (REQ-KP-6), second orientations included
    theta_k: np.ndarray  #: per keypoint (REQ-ORI-4, REQ-ORI-5)
    desc: np.ndarray  #: (N, 136) uint16 per keypoint (REQ-DESC-4)
    #: (N, 225) uint8 per keypoint as the detector streams them (REQ-REC): bit 1798
    #: is 0, the flags are final only at the frame's end (REQ-KPS-4)
    records: np.ndarray
    match: FrameMatch  #: matcher decisions (REQ-MATCH)
    #: what goes to the transmitter (REQ-TX-1): the flags of SOF | EOF and the
    #: stored records with bit 1798 set when they are non-zero (REQ-KPS-4)
    tx: TxFrame
    #: detections the engine budget dropped, per octave (REQ-KP-7)
    kp_dropped: list[int] = field(default_factory=lambda: [0] * N_OCTAVES)
    octaves: list[Octave] | None = field(default=None, repr=False)

    def beats(self) -> list[Beat]:
        """The frame as the detector streams it to the matcher (REQ-KPS-1, REQ-KPS-4):
        SOF with the sensor's rows and flags 0 (the front end's flags are final only
        with the frame's last pixel), one KP per detection with its score, EOF with
        the frame's flags."""
        rx = self.rx
        kps = (Beat.kp(r, int(s)) for r, s in zip(self.records, self.det.score, strict=True))
        rows = int(self.grey.shape[0])
        eof = Beat.eof(eof_flags(rx.flags, self.kp_dropped))
        return [Beat.sof(rx.frame_count, rx.block_id, 0, rows), *kps, eof]

    @property
    def kp_detected(self) -> list[int]:
        """Keypoints sent per octave, second orientations included (REQ-STAT-1)."""
        return np.bincount(self.det.octave, minlength=N_OCTAVES).tolist()


def eof_flags(rx_flags: int, dropped: list[int]) -> int:
    """The flags the keypoint stream's EOF carries: the receiver's, with KP_OVERFLOW
    when the engine budget dropped keypoints (REQ-KP-7, REQ-KPS-4)."""
    return rx_flags | (KP_OVERFLOW if sum(dropped) else 0)


class FramePipeline:
    """Demosaic to transmitter hand-off for a stream of frames."""

    def __init__(self, cfg: PipelineConfig, keep_pyramid: bool = False) -> None:
        self.cfg = cfg
        self.keep_pyramid = keep_pyramid
        self.matcher = Matcher(cfg)

    def detect_frame(self, bayer: np.ndarray) -> tuple[np.ndarray, np.ndarray, KeypointStream]:
        """Front end and keypoint core: rgb, grey and the keypoint stream (pyramid,
        detections with the engine budget of REQ-KP-7, orientations, descriptors,
        records)."""
        rgb = demosaic_rggb(bayer)
        grey = rgb_to_grey(rgb)
        cfg = self.cfg
        ks = keypoint_stream(grey, cfg.contrast_threshold, cfg.width, cfg.height, cfg.engines)
        return rgb, grey, ks

    def process(self, rx: RxFrame) -> FrameResult:
        """One frame through every stage."""
        h, w = rx.bayer.shape
        if (w, h) != (self.cfg.width, self.cfg.height):
            raise ValueError(
                f"frame is {w}x{h}, pipeline built for {self.cfg.width}x{self.cfg.height}"
            )
        rgb, grey, ks = self.detect_frame(rx.bayer)
        det, theta, desc, records = ks.det, ks.theta, ks.desc, ks.records
        # The detector's records carry bit 1798 = 0 (REQ-KPS-4); the matcher takes
        # the frame's flags at EOF, the receiver's and the core's KP_OVERFLOW.
        flags = eof_flags(rx.flags, ks.dropped)
        fm = self.matcher.frame(det.x, det.y, det.score, self.cfg.height, desc, det.second)
        tx = TxFrame(
            frame_count=rx.frame_count,
            block_id=rx.block_id,
            flags=flags,  # SOF (0) | EOF
            records=mark_flagged(records[fm.stored_idx], flags),
            matches=fm.matches,
            kp_in=len(det),
            kp_suppressed=int((fm.fate == SUPPRESSED).sum()),
            kp_over_limit=int((fm.fate == OVER_LIMIT).sum()),
            prev_stored=fm.prev_stored,
        )
        return FrameResult(
            rx=rx,
            rgb=rgb,
            grey=grey,
            det=det,
            theta_k=theta,
            desc=desc,
            records=records,
            match=fm,
            tx=tx,
            kp_dropped=ks.dropped,
            octaves=ks.octaves if self.keep_pyramid else None,
        )
