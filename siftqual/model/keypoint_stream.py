"""The keypoint core's output for one grey frame: detection, the credit rule,
orientation, descriptor and the records as they stream (REQ-KP, REQ-ORI,
REQ-DESC, REQ-REC, REQ-KPS)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .constants import N_OCTAVES
from .descriptor import describe_all
from .engine_budget import admit
from .keypoints import Detections, detect
from .pyramid import Octave, build_pyramid
from .record import pack


@dataclass
class KeypointStream:
    """The keypoints of one frame in stream order, second orientations included."""

    octaves: list[Octave]
    det: Detections
    theta: np.ndarray  #: theta_k (or theta_2) per keypoint
    desc: np.ndarray  #: (N, 136) uint16
    records: np.ndarray  #: (N, 225) uint8, bit 1798 0 (REQ-KPS-4)
    dropped: list[int]  #: detections the credit rule dropped, per octave (REQ-KP-7)


def keypoint_stream(
    grey: np.ndarray,
    contrast: int,
    width: int,
    height: int,
    engines: tuple[int, ...] | None = None,
) -> KeypointStream:
    """Everything the keypoint core sends for ``grey`` (REQ-KP-1..7, REQ-ORI, REQ-DESC).

    ``engines`` per octave apply the engine budget of REQ-KP-7; None applies
    none (the algorithm alone).
    """
    octaves = build_pyramid(grey)
    found = detect(octaves, contrast, width, height)
    keep = np.ones(len(found), bool) if engines is None else admit(found, width, engines)
    dropped = np.bincount(found.octave[~keep], minlength=N_OCTAVES).tolist()
    det, theta, desc = describe_all(octaves, found.take(np.nonzero(keep)[0]))
    flagged = np.zeros(len(det), np.int64)
    records = pack(desc, det.x, det.y, det.octave, theta, det.polarity, flagged, det.second)
    return KeypointStream(octaves, det, theta, desc, records, dropped)
