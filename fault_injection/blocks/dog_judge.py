"""The pyramid's judgement of one injection, at layer and at keypoint level (REQ-FI-9).

The pyramid's outputs are its 24 layer streams, G[k][0..5] with D[k][i-1]
beside G[k][i] (REQ-DOG-1..5), and the err_sof_o pulse that abandons a
frame.  The harness (harness/fi_dog_tb.cpp) pairs every stream's frames
with the golden run's and reports each (frame, stream) that differs
(:class:`~siftqual.fault_injection.blocks.dog_results.LayerDiff`).  :func:`effect`
names the layer-level effect and :func:`classify` maps it to the project's
outcome classes (siftqual/ground/outcomes.py), first rule that applies:

===========  =============================================  ======================
effect       what the run delivered                         outcome
===========  =============================================  ======================
``crash``    the child died (a signal)                      crash
``hang``     no end within the bound (REQ-FI-4)             hang
``flagged``  err_sof_o pulsed where the golden run's did     detected_uncorrectable
             not, and every difference lies in a frame it
             marks as abandoned
``stream``   a layer frame lost, extra, cut short or with   sdc
             values out of raster order, or a golden
             err_sof_o pulse missing
``layers``   every layer frame complete and in order, some  sdc
             values differ
``none``     every layer frame and pulse as the golden      masked (final state
             run's                                          equal) or latent
===========  =============================================  ======================

Why: a pulse of err_sof_o tells the consumer that the frame open before the
latest s_sof_i was abandoned (dut/dog/rtl/dog_pyramid.sv's error reaction):
what comes of it is known bad, as a flagged frame of the front end is
(REQ-FI-8).  A cut, lost or disordered frame the design does not flag
reaches the detector as it is, and so does a complete frame of wrong values.

The keypoint level (:func:`keypoint_effect`) runs the model's detector
(siftqual/model/keypoints.py ``detect``, REQ-KP-1..5) on the faulty run's DoG
layers of every (frame, octave) whose DoG differs and compares its keypoints
with the golden run's, a keypoint named by (octave, layer, row, column,
polarity): ``unusable`` (a DoG frame of the octave is not complete and in
order: the detector cannot run on it), ``lost_extra`` (keypoints lost and
others gained: most often one that moved), ``lost``, ``extra``,
``changed`` (the same keypoints, but a refined position, value or scale step
differs) or ``same``; ``unknown`` for a crash or a hang.  It does not change
the outcome: the layers are the pyramid's output, and the orientation and
descriptor stages read the Gaussian layers too.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from siftqual.dut.dog.dv.dog_compare import rtl_layer
from siftqual.dut.dog.dv.dog_harness import parse_result
from siftqual.fault_injection.blocks.dog_results import N_GAUSS, N_OCTAVES, DogRaw, LayerDiff
from siftqual.fault_injection.classify import ending, outcome_of
from siftqual.ground.errors import SiftqualError
from siftqual.ground.outcomes import Outcome
from siftqual.model.config import PipelineConfig
from siftqual.model.keypoints import detect
from siftqual.model.pyramid import Octave

#: Layer-level effects, in the order of the rules above.
EFFECTS = ("crash", "hang", "flagged", "stream", "layers", "none")
#: Keypoint-level effects, in the order they are decided.
KP_EFFECTS = ("unknown", "unusable", "lost_extra", "lost", "extra", "changed", "same")

_OUTCOME = {
    "flagged": Outcome.DETECTED_UNCORRECTABLE,
    "stream": Outcome.SDC,
    "layers": Outcome.SDC,
}


def layer_bit(kind: str, k: int, i: int) -> int:
    """The bit of layer G[k][i] (``kind`` "G") or D[k][i] ("D") in a layer mask."""
    if kind == "G":
        return k * N_GAUSS + i
    return N_OCTAVES * N_GAUSS + k * (N_GAUSS - 1) + i


def layer_names(mask: int) -> list[str]:
    """The layers of a mask, in cascade order (octave, then layer, G[k][i] before D[k][i-1])."""
    out = []
    for k in range(N_OCTAVES):
        for i in range(N_GAUSS):
            if mask >> layer_bit("G", k, i) & 1:
                out.append(f"G[{k}][{i}]")
            if i and mask >> layer_bit("D", k, i - 1) & 1:
                out.append(f"D[{k}][{i - 1}]")
    return out


@dataclass(frozen=True)
class LayerEffect:
    """What one injection did to the layer streams."""

    name: str  #: one of :data:`EFFECTS`
    first_layer: str = ""  #: the first differing layer in cascade order, "G[k][i]" or "D[k][i]"
    layers: int = 0  #: the differing layers, a mask of :func:`layer_bit`
    octaves: int = 0  #: bit k: octave k differs
    frames: int = 0  #: bit j: frame j differs
    layer_frames: int = 0  #: (frame, layer) pairs that differ, G and D layers counted apart
    values: int = 0  #: differing G and D values over every frame


def _mask(diffs: tuple[LayerDiff, ...]) -> tuple[int, int]:
    """(layer mask, layer-frame count) of ``diffs``."""
    mask = count = 0
    for d in diffs:
        k, i = d.octave, d.layer
        if d.gauss or d.structural:
            mask |= 1 << layer_bit("G", k, i)
            count += 1
        if i and (d.dog or d.structural):
            mask |= 1 << layer_bit("D", k, i - 1)
            count += 1
    return mask, count


def effect(raw: DogRaw) -> LayerEffect:
    """The layer-level effect of ``raw`` (the table of the module docstring)."""
    end = ending(raw.status)
    if end:
        return LayerEffect(end)
    mask, count = _mask(raw.diffs)
    names = layer_names(mask)
    detail = {
        "first_layer": names[0] if names else "",
        "layers": mask,
        "octaves": sum(1 << k for k in {d.octave for d in raw.diffs}),
        "frames": sum(1 << j for j in {d.frame for d in raw.diffs}),
        "layer_frames": count,
        "values": sum(d.gauss + d.dog for d in raw.diffs),
    }
    outside = [d for d in raw.diffs if not raw.marks >> d.frame & 1]
    if raw.marks and not outside and not raw.err_missing:
        return LayerEffect("flagged", **detail)
    if raw.err_missing or any(d.structural for d in outside):
        return LayerEffect("stream", **detail)
    if outside:
        return LayerEffect("layers", **detail)
    return LayerEffect("none")


def classify(raw: DogRaw) -> Outcome:
    """The outcome class of ``raw`` (REQ-FI-4 at layer level)."""
    return outcome_of(effect(raw).name, _OUTCOME, raw.state_eq)


# ---- Keypoint level ------------------------------------------------------------------

#: A keypoint's name: (octave, layer, row, column, polarity); its attributes:
#: (refined X, refined Y, DoG value, scale step).
Key = tuple[int, int, int, int, int]
Attrs = tuple[int, int, int, int]


class GoldenLayers:
    """The golden run's pyramid of every frame, and its keypoints per (frame, octave)."""

    def __init__(
        self, pyramids: list[list[Octave]], width: int, height: int, threshold: int | None = None
    ) -> None:
        self.pyramids = pyramids
        self.width, self.height = width, height
        self.threshold = (
            PipelineConfig(width=width, height=height).contrast_threshold
            if threshold is None
            else threshold
        )
        self._kp: dict[tuple[int, int], dict[Key, Attrs]] = {}

    @classmethod
    def from_frames(cls, path: Path) -> GoldenLayers:
        """The layers of a golden run's frames file (the golden run writes it)."""
        res = parse_result(path.read_bytes())
        n = min(len(f) for f in res.streams.values())
        pyramids = []
        for j in range(n):
            octs = []
            for k in range(N_OCTAVES):
                g = [rtl_layer(res, j, "gauss", k, i) for i in range(N_GAUSS)]
                d = [rtl_layer(res, j, "dog", k, i) for i in range(N_GAUSS - 1)]
                if any(x is None for x in g + d):
                    raise SiftqualError(f"{path}: frame {j} of the golden run is not complete")
                octs.append(Octave(k, g, d))  # type: ignore[arg-type]
            pyramids.append(octs)
        return cls(pyramids, res.width, res.height)

    def keypoints(self, frame: int, octave: int) -> dict[Key, Attrs]:
        """The golden keypoints of one octave of one frame."""
        if (frame, octave) not in self._kp:
            self._kp[(frame, octave)] = self.detect(octave, self.pyramids[frame][octave].dog)
        return self._kp[(frame, octave)]

    def detect(self, octave: int, dog: list[np.ndarray]) -> dict[Key, Attrs]:
        """The model's detector (REQ-KP-1..5) on one octave's DoG layers."""
        d = detect([Octave(octave, [], dog)], self.threshold, self.width, self.height)
        return {
            (octave, int(d.layer[n]), int(d.r[n]), int(d.c[n]), int(d.polarity[n])): (
                int(d.x[n]),
                int(d.y[n]),
                int(d.value[n]),
                int(d.step[n]),
            )
            for n in range(len(d))
        }


@functools.lru_cache(maxsize=4)
def golden_layers(frames_file: str, stamp: float) -> GoldenLayers:
    """:meth:`GoldenLayers.from_frames`, once per process and file (``stamp``: its mtime)."""
    del stamp  # part of the cache key only
    return GoldenLayers.from_frames(Path(frames_file))


@dataclass(frozen=True)
class KeypointEffect:
    """What one injection did to the keypoints of the frames it touched."""

    name: str  #: one of :data:`KP_EFFECTS`
    golden: int = 0  #: golden keypoints of the judged (frame, octave)s
    lost: int = 0
    extra: int = 0
    changed: int = 0
    unusable: int = 0  #: (frame, octave)s whose DoG frames are not complete and in order
    judged: int = 0  #: (frame, octave)s the detector ran on


def keypoint_effect(raw: DogRaw, golden: GoldenLayers) -> KeypointEffect:
    """Detect on the faulty DoG layers where they differ, compare with the golden keypoints."""
    if raw.status != "done":
        return KeypointEffect("unknown")
    touched: dict[tuple[int, int], list[LayerDiff]] = {}
    for d in raw.diffs:
        if d.layer and (d.dog or d.structural):
            touched.setdefault((d.frame, d.octave), []).append(d)
    n_golden = lost = extra = changed = unusable = judged = 0
    for (j, k), ds in sorted(touched.items()):
        if any(d.structural for d in ds) or j >= len(golden.pyramids):
            unusable += 1
            continue
        hk, wk = golden.height >> k, golden.width >> k
        dog = list(golden.pyramids[j][k].dog)
        for d in ds:
            got = raw.dog.get((j, k, d.layer))
            if got is None or got.size != hk * wk:
                raise SiftqualError(
                    f"fault {raw.fault_id}: no DoG values of frame {j} D[{k}][{d.layer - 1}]"
                )
            dog[d.layer - 1] = got.reshape(hk, wk)
        want, have = golden.keypoints(j, k), golden.detect(k, dog)
        n_golden += len(want)
        lost += len(want.keys() - have.keys())
        extra += len(have.keys() - want.keys())
        changed += sum(want[key] != have[key] for key in want.keys() & have.keys())
        judged += 1
    if unusable:
        name = "unusable"
    elif lost and extra:
        name = "lost_extra"
    elif lost:
        name = "lost"
    elif extra:
        name = "extra"
    elif changed:
        name = "changed"
    else:
        name = "same"
    return KeypointEffect(name, n_golden, lost, extra, changed, unusable, judged)
