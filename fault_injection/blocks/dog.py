"""The pyramid's campaign (``--block dog``, dog_pyramid): grey frames, layer and keypoint effects.

Workload: what the pyramid sees in flight is the demosaic's grey stream: the
pan's frames (fault_injection/workload.py), each through the model's RGGB
mosaic, demosaic and grey (REQ-BAYER, REQ-GREY) so it gets the grey image the
front end would deliver, driven back to back at one pixel per clock (no idle
cycle: the pyramid's hardest timing, REQ-SYS-2); the stimulus is dog_tb.cpp's
format.  At the default 160x96 a run to the end costs about 51,000 cycles and
octave 1 (80x48) has room for all three detection layers (REQ-KP-1's margins
12, 15, 18; octaves 2 and 3 have no candidate position).

Harness: harness/fi_dog_tb.cpp, no RTL assertion (SIFTQUAL_FI leaves out
dog_vpass's checks: a struck tail counter breaks ReadOverlap_A) and no FSM
checker; the control file adds dog_ring's write-slot port, which the access
trace needs; the golden run writes its layer frames beside the golden file.
Judgement (REQ-FI-9): dog_judge.py, at layer level (the outcome) and, on the
faulty run's DoG values the harness leaves in the work folder, at keypoint
level; the effects table holds both and the summary's ``dog`` key counts them.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from siftqual.camera import mosaic
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.dog.dv import dog_harness
from siftqual.fault_injection.blocks.dog_judge import (
    EFFECTS,
    KP_EFFECTS,
    classify,
    effect,
    golden_layers,
    keypoint_effect,
)
from siftqual.fault_injection.blocks.dog_results import DogGolden, DogRaw, read_dog_file
from siftqual.fault_injection.classify import effect_lines, median_max, spread_line, tally
from siftqual.fault_injection.plugin import CampaignPlugin
from siftqual.fault_injection.sites import Site
from siftqual.fault_injection.workload import PanWorkload
from siftqual.ground.outcomes import Outcome
from siftqual.model import demosaic
from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey

#: Layer-level effects whose layers differ (the keypoint level is counted over them).
CORRUPTING = ("flagged", "stream", "layers")


@dataclass(frozen=True)
class DogWorkload(PanWorkload):
    """What a pyramid campaign replays; part of its identity in the database."""

    width: int = 160
    height: int = 96


def greys(w: DogWorkload) -> list[np.ndarray]:
    """The workload's grey frames, (H, W) uint8, one per frame."""
    w.config()
    return [rgb_to_grey(demosaic_rggb(mosaic_rggb(f))) for f in w.rgb()]


@dataclass(frozen=True)
class EffectRow:
    """The layer- and keypoint-level effect of one injection, as stored."""

    effect: str
    first_layer: str
    layers: int
    octaves: int
    frames: int
    layer_frames: int
    n_values: int
    marks: int
    kp_effect: str
    kp_golden: int
    kp_lost: int
    kp_extra: int
    kp_changed: int
    kp_unusable: int
    kp_judged: int


class Plugin(CampaignPlugin):
    """The pyramid's campaign."""

    Workload = DogWorkload
    HARNESS_CORE = "siftqual:fi:dog"
    #: The access trace reads which slot a ring writes (dog_ring's wslot_i), a
    #: port the RAM rule of SiteTable.vlt does not name.
    EXTRA_VLT = 'public_flat_rd -module "dog_ring" -var "wslot_i"\n'
    GOLDEN_FILES = (".frames",)
    EffectRow = EffectRow
    EFFECTS_TITLE = "layer-level effect"

    def stimulus(self, workload: DogWorkload) -> dog_harness.Stimulus:
        """Every frame back to back at one pixel per clock."""
        st = dog_harness.Stimulus(seed=1)
        for g in greys(workload):
            st.frame(g, 0)
        return st

    def maker_files(self) -> list[Path]:
        return [
            *super().maker_files(),
            Path(dog_harness.__file__).resolve(),
            Path(mosaic.__file__).resolve(),
            Path(demosaic.__file__).resolve(),
        ]

    def cflags(self, parameters: Mapping[str, int]) -> list[str]:
        return [f"-DSQ_W={parameters['W']}", f"-DSQ_H={parameters['H']}"]

    def check_stimulus(self) -> dog_harness.Stimulus:
        return dog_harness.Stimulus()

    def golden_args(self, out: Path) -> list[str]:
        """The layer frames, beside the golden file (dog_harness.parse_result reads them)."""
        return [str(out.with_suffix(".frames"))]

    def read_golden(self, path: Path) -> DogGolden:
        frames = path.with_suffix(".frames")
        return DogGolden.read(path, frames if frames.is_file() else None)

    def inject_args(self, work: Path) -> list[str]:
        """Where the harness leaves the DoG values of a run whose DoG differs."""
        return [str(work)]

    def parse(self, line: str, work: Path) -> DogRaw:
        raw = DogRaw.parse(line)
        if line.split()[9:10] == ["1"]:
            values = work / f"dd-{raw.fault_id}.bin"
            raw.dog.update(read_dog_file(values))
            values.unlink()
        return raw

    def judge(self, raw: DogRaw, site: Site, golden: DogGolden) -> tuple[Outcome, EffectRow]:
        assert golden.frames_file is not None
        frames = golden.frames_file
        e = effect(raw)
        kp = keypoint_effect(raw, golden_layers(str(frames), frames.stat().st_mtime))
        layer = (e.name, e.first_layer, e.layers, e.octaves, e.frames, e.layer_frames, e.values)
        keypoints = (kp.golden, kp.lost, kp.extra, kp.changed, kp.unusable, kp.judged)
        return classify(raw), EffectRow(*layer, raw.marks, kp.name, *keypoints)

    def summarise_effects(self, effects: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
        """The summary's ``dog`` key (REQ-FI-6, REQ-FI-9): ``effects``: layer-level
        effect -> injections; ``outcome_of``: effect -> the outcome classes it
        maps to; ``first_layer``: the first differing layer in cascade order ->
        injections; ``octaves``: octave -> injections that changed it;
        ``values``: median and largest count of differing values of a
        corrupting run; ``keypoints``: keypoint-level effect -> corrupting
        injections (``flagged``, ``stream``, ``layers``), with
        ``keypoint_totals`` (golden keypoints judged, lost, extra, changed);
        ``by_structure``: structure -> effect -> injections, and
        ``keypoints_by_structure`` likewise."""
        t = tally(effects, EFFECTS)
        bad = [e for e in effects if e["effect"] in CORRUPTING]
        kp = tally(bad, KP_EFFECTS, "kp_effect")
        first = Counter(e["first_layer"] for e in bad if e["first_layer"])
        octaves = Counter(k for e in bad for k in range(4) if e["octaves"] >> k & 1)
        return {
            "injections": len(effects),
            "effects": t["effects"],
            "outcome_of": t["outcome_of"],
            "first_layer": dict(sorted(first.items(), key=lambda kv: (-kv[1], kv[0]))),
            "octaves": {str(k): octaves.get(k, 0) for k in range(4)},
            "values": median_max(e["n_values"] for e in bad),
            "keypoints": kp["effects"],
            "keypoint_totals": {
                f: sum(e[f"kp_{f}"] for e in bad)
                for f in ("golden", "judged", "lost", "extra", "changed", "unusable")
            },
            "by_structure": t["by_structure"],
            "keypoints_by_structure": kp["by_structure"],
        }

    def format_effects(self, summary: Mapping[str, Any]) -> str:
        d = summary
        lines = effect_lines(self.EFFECTS_TITLE, d)
        if any(d["keypoints"].values()):
            lines.append(f"{'keypoints (corrupting)':24} {'count':>7}")
            lines += [f"{name:24} {k:7d}" for name, k in d["keypoints"].items() if k]
            t = d["keypoint_totals"]
            lines.append(
                f"over {t['judged']} (frame, octave)s judged: {t['golden']} golden keypoints, "
                f"{t['lost']} lost, {t['extra']} extra, {t['changed']} changed; "
                f"{t['unusable']} unusable"
            )
        if d.get("first_layer"):
            top = list(d["first_layer"].items())[:6]
            lines.append("first layer differing: " + ", ".join(f"{n} {k}" for n, k in top))
            octaves = ", ".join(f"{k} {n}" for k, n in d["octaves"].items())
            lines.append(f"octaves changed: {octaves}")
        lines += spread_line("values of a corrupting run", d.get("values"))
        return "\n".join(lines)
