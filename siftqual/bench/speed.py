"""Speed: the reference model next to OpenCV SIFT on one full-size frame.

The machine running the benchmark is shared and noisy, so the model and
OpenCV are timed in the same run, interleaved repetition by repetition (the
order alternating), after one warm-up call each, and the report uses medians.
Every timed model call is a steady-state frame: the pipeline has seen a frame
before, so the matcher searches a full previous bank.
"""

from __future__ import annotations

import gc
import os
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import cv2
import numpy as np

from siftqual.model.config import PipelineConfig
from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey
from siftqual.model.descriptor import describe_all
from siftqual.model.keypoints import detect
from siftqual.model.pipeline import FramePipeline
from siftqual.model.pyramid import build_pyramid
from siftqual.model.record import pack
from siftqual.model.types import RxFrame

from . import datasets

#: Full sensor of REQ-SYS-1.
SPEED_W, SPEED_H = 2048, 1088

#: Photograph fitted to the sensor for the speed frame.
SPEED_PHOTO = "astronaut"

#: Target: model time over OpenCV time (medians).
TARGET_RATIO = 3.0

#: Model stages of ``FramePipeline.process``, in order.
STAGES = ("demosaic+grey", "pyramid", "detect", "describe", "record", "match")

#: Timed contenders, in report order, with their labels.
CONTENDERS: dict[str, str] = {
    "model": "model FramePipeline.process",
    "opencv": "OpenCV SIFT detectAndCompute",
    "opencv_490": "OpenCV SIFT nfeatures=490",
}


@dataclass
class Timing:
    """Repeated wall-clock measurements of one contender, seconds."""

    samples: list[float] = field(default_factory=list)

    @property
    def median(self) -> float:
        """Median of the samples."""
        return statistics.median(self.samples)

    @property
    def min(self) -> float:
        """Fastest sample."""
        return min(self.samples)

    def to_dict(self) -> dict[str, object]:
        """JSON form."""
        return {"median_s": self.median, "min_s": self.min, "samples_s": self.samples}


def timed(fn: Callable[[], object]) -> float:
    """Seconds one call of ``fn`` takes (collector run beforehand, outside the timing)."""
    gc.collect()
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def stage_times(pipe: FramePipeline, bayer: np.ndarray) -> dict[str, float]:
    """One frame through the stages of ``FramePipeline.process``, each timed.

    The sequence is that of ``FramePipeline.detect_frame`` and ``process``
    (record packing and the matcher included); the pipeline's matcher state
    advances as with ``process``.
    """
    cfg = pipe.cfg
    out: dict[str, float] = {}
    t0 = time.perf_counter()
    grey = rgb_to_grey(demosaic_rggb(bayer))
    t1 = time.perf_counter()
    octaves = build_pyramid(grey)
    t2 = time.perf_counter()
    det = detect(octaves, cfg.contrast_threshold, cfg.width, cfg.height)
    t3 = time.perf_counter()
    det, theta, desc = describe_all(octaves, det)
    t4 = time.perf_counter()
    flagged = np.zeros(len(det), np.int64)
    pack(desc, det.x, det.y, det.octave, theta, det.polarity, flagged, det.second)
    t5 = time.perf_counter()
    pipe.matcher.frame(det.x, det.y, det.score, cfg.height, desc, det.second)
    t6 = time.perf_counter()
    ts = (t0, t1, t2, t3, t4, t5, t6)
    for name, a, b in zip(STAGES, ts[:-1], ts[1:], strict=True):
        out[name] = b - a
    return out


@dataclass
class SpeedResult:
    """Side-by-side timings on one frame."""

    width: int
    height: int
    photo: str
    repetitions: int
    timings: dict[str, Timing]  #: per contender
    stages: dict[str, Timing]  #: per model stage
    counts: dict[str, int]  #: keypoints and matches of one steady-state frame

    def ratio(self, other: str = "opencv") -> float:
        """Median model time over the median time of ``other``."""
        return self.timings["model"].median / self.timings[other].median

    @property
    def passed(self) -> bool:
        """Whether the model is within TARGET_RATIO of default OpenCV SIFT."""
        return self.ratio("opencv") <= TARGET_RATIO

    def to_dict(self) -> dict[str, object]:
        """JSON form, with the environment the figures depend on."""
        return {
            "frame": {"width": self.width, "height": self.height, "photo": self.photo},
            "repetitions": self.repetitions,
            "cv2_threads": cv2.getNumThreads(),
            "cpu_count": os.cpu_count(),
            "contenders": CONTENDERS,
            "timings": {k: t.to_dict() for k, t in self.timings.items()},
            "stages": {k: t.to_dict() for k, t in self.stages.items()},
            "counts": self.counts,
            "ratio_model_over_opencv": self.ratio("opencv"),
            "ratio_model_over_opencv_490": self.ratio("opencv_490"),
            "target": {
                "name": f"model / OpenCV (median) <= {TARGET_RATIO:g}",
                "value": self.ratio("opencv"),
                "target": TARGET_RATIO,
                "pass": self.passed,
            },
        }


def measure(
    repetitions: int = 5,
    width: int = SPEED_W,
    height: int = SPEED_H,
    photo: str = SPEED_PHOTO,
) -> SpeedResult:
    """Time the model and OpenCV SIFT, interleaved, on one fitted photograph."""
    if repetitions < 1:
        raise ValueError(f"repetitions must be >= 1, got {repetitions}")
    cfg = PipelineConfig(width=width, height=height)
    bayer = datasets.mosaic_rggb(datasets.fit(datasets.load_photo(photo), width, height))
    rx = RxFrame(0, 1, 0, bayer)
    pipe = FramePipeline(cfg)
    stage_pipe = FramePipeline(cfg)
    sift = cv2.SIFT_create()
    sift_490 = cv2.SIFT_create(nfeatures=490)

    # Warm-up: one call each; the model's second frame fills the previous bank.
    pipe.process(rx)
    res = pipe.process(rx)
    grey = res.grey
    stage_times(stage_pipe, bayer)
    kp_cv, _ = sift.detectAndCompute(grey, None)
    kp_490, _ = sift_490.detectAndCompute(grey, None)
    counts = {
        "model_detected": res.tx.kp_in,
        "model_stored": res.tx.kp_stored,
        "model_matches": int(res.tx.matches.shape[0]),
        "opencv_keypoints": len(kp_cv),
        "opencv_490_keypoints": len(kp_490),
    }

    calls: list[tuple[str, Callable[[], object]]] = [
        ("model", lambda: pipe.process(rx)),
        ("opencv", lambda: sift.detectAndCompute(grey, None)),
        ("opencv_490", lambda: sift_490.detectAndCompute(grey, None)),
    ]
    timings = {name: Timing() for name in CONTENDERS}
    stages = {name: Timing() for name in STAGES}
    for rep in range(repetitions):
        for name, fn in calls if rep % 2 == 0 else calls[::-1]:
            timings[name].samples.append(timed(fn))
        gc.collect()
        for name, t in stage_times(stage_pipe, bayer).items():
            stages[name].samples.append(t)
    return SpeedResult(width, height, photo, repetitions, timings, stages, counts)


def format_table(result: SpeedResult) -> str:
    """Readable text table of a SpeedResult."""
    r = result
    lines = [
        f"Speed: one {r.width}x{r.height} frame ({r.photo}), {r.repetitions} interleaved "
        f"repetitions after a warm-up; cv2 threads {cv2.getNumThreads()}, "
        f"cpu_count {os.cpu_count()}",
    ]
    head = f"{'contender':<34} {'median s':>9} {'min s':>9} {'model/this':>11}"
    rule = "-" * max(len(head), 64)
    lines += [rule, head, rule]
    for name, label in CONTENDERS.items():
        t = r.timings[name]
        lines.append(f"{label:<34} {t.median:>9.3f} {t.min:>9.3f} {r.ratio(name):>11.2f}")
    lines += [
        rule,
        f"{'model stage (same loop)':<34} {'median s':>9} {'min s':>9} {'share':>11}",
        rule,
    ]
    total = sum(t.median for t in r.stages.values())
    for name, t in r.stages.items():
        share = t.median / total if total else 0.0
        lines.append(f"  {name:<32} {t.median:>9.3f} {t.min:>9.3f} {share:>11.0%}")
    lines.append(f"  {'sum of medians':<32} {total:>9.3f}")
    c = r.counts
    lines += [
        rule,
        f"keypoints: model {c['model_detected']} detected / {c['model_stored']} stored, "
        f"{c['model_matches']} matches (the frame repeated); OpenCV {c['opencv_keypoints']} "
        f"(nfeatures=490: {c['opencv_490_keypoints']})",
        f"  {'PASS' if r.passed else 'FAIL'}  model / OpenCV (median) <= {TARGET_RATIO:g}: "
        f"{r.ratio('opencv'):.2f} (vs nfeatures=490: {r.ratio('opencv_490'):.2f})",
    ]
    return "\n".join(lines)
