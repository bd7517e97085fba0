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
from .constants import DESC_LEN, N_OCTAVES
from .demosaic import demosaic_rggb, rgb_to_grey
from .descriptor import describe
from .keypoints import Detections, detect
from .match_core import Beat
from .matcher import OVER_LIMIT, SUPPRESSED, FrameMatch, Matcher
from .pyramid import Octave, build_pyramid
from .record import mark_flagged, pack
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
    octaves: list[Octave] | None = field(default=None, repr=False)

    def beats(self) -> list[Beat]:
        """The frame as the detector streams it to the matcher (REQ-KPS-1, REQ-KPS-4):
        SOF with the sensor's rows and flags 0 (the front end's flags are final only
        with the frame's last pixel), one KP per detection with its score, EOF with
        the frame's flags."""
        rx = self.rx
        kps = (Beat.kp(r, int(s)) for r, s in zip(self.records, self.det.score, strict=True))
        rows = int(self.grey.shape[0])
        return [Beat.sof(rx.frame_count, rx.block_id, 0, rows), *kps, Beat.eof(rx.flags)]

    @property
    def kp_detected(self) -> list[int]:
        """Keypoints sent per octave, second orientations included (REQ-STAT-1)."""
        return np.bincount(self.det.octave, minlength=N_OCTAVES).tolist()


def describe_all(
    octaves: list[Octave], det: Detections
) -> tuple[Detections, np.ndarray, np.ndarray]:
    """The keypoint stream: every detection with its orientation and descriptor,
    each followed by its second orientation where it has one (REQ-ORI-5, REQ-KP-6).

    Returns the stream's detections (``second`` set on the added entries),
    theta_k and the descriptors, one row per keypoint of the stream.
    """
    n = len(det)
    theta = np.zeros(n, np.int64)
    desc = np.zeros((n, DESC_LEN), np.uint16)
    has2 = np.zeros(n, bool)
    theta2 = np.zeros(n, np.int64)
    desc2 = np.zeros((n, DESC_LEN), np.uint16)
    for k in range(len(octaves)):
        for i in (1, 2, 3):
            sel = np.nonzero((det.octave == k) & (det.layer == i))[0]
            if sel.size:
                d = describe(octaves[k].gauss[i], i, det.r[sel], det.c[sel], det.step[sel])
                theta[sel], desc[sel] = d.theta_k, d.desc
                has2[sel], theta2[sel], desc2[sel] = d.has2, d.theta2, d.desc2
    idx = np.repeat(np.arange(n), 1 + has2.astype(np.int64))
    second = np.zeros(idx.shape[0], bool)
    second[1:] = idx[1:] == idx[:-1]
    stream = det.take(idx)
    stream.second = second.astype(np.int64)
    theta_s = np.where(second, theta2[idx], theta[idx])
    desc_s = np.where(second[:, None], desc2[idx], desc[idx]).astype(np.uint16)
    return stream, theta_s, desc_s


class FramePipeline:
    """Demosaic to transmitter hand-off for a stream of frames."""

    def __init__(self, cfg: PipelineConfig, keep_pyramid: bool = False) -> None:
        self.cfg = cfg
        self.keep_pyramid = keep_pyramid
        self.matcher = Matcher(cfg)

    def detect_frame(
        self, bayer: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, list[Octave], Detections, np.ndarray, np.ndarray]:
        """Front end only: rgb, grey, pyramid, the keypoint stream, theta_k, descriptors."""
        rgb = demosaic_rggb(bayer)
        grey = rgb_to_grey(rgb)
        octaves = build_pyramid(grey)
        found = detect(octaves, self.cfg.contrast_threshold, self.cfg.width, self.cfg.height)
        det, theta, desc = describe_all(octaves, found)
        return rgb, grey, octaves, det, theta, desc

    def process(self, rx: RxFrame) -> FrameResult:
        """One frame through every stage."""
        h, w = rx.bayer.shape
        if (w, h) != (self.cfg.width, self.cfg.height):
            raise ValueError(
                f"frame is {w}x{h}, pipeline built for {self.cfg.width}x{self.cfg.height}"
            )
        rgb, grey, octaves, det, theta, desc = self.detect_frame(rx.bayer)
        # The detector's records leave before the frame's flags are final: bit 1798
        # is the matcher's to set (REQ-KPS-4).
        flagged = np.zeros(len(det), np.int64)
        records = pack(desc, det.x, det.y, det.octave, theta, det.polarity, flagged, det.second)
        fm = self.matcher.frame(det.x, det.y, det.score, self.cfg.height, desc, det.second)
        tx = TxFrame(
            frame_count=rx.frame_count,
            block_id=rx.block_id,
            flags=rx.flags,  # SOF (0) | EOF (rx.flags)
            records=mark_flagged(records[fm.stored_idx], rx.flags),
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
            octaves=octaves if self.keep_pyramid else None,
        )
