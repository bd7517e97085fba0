"""The keypoint core's campaign (``--block sift``, sift_core): keypoint-level effects.

Workload: the pyramid's (blocks/dog.py): the pan's frames through the
model's mosaic, demosaic and grey, back to back at one pixel per clock, here
at 224x224, the smallest square at which every octave has detections over
the pan (octave 3 is 28x28: REQ-KP-1's margin 12 leaves it a few
positions), with 2, 1, 1, 1 engines per octave (:data:`ENGINES`; the other
parameters are the block's).  Few engines keep the harness quick to build
and run and make the credit rule drop keypoints in every frame, so the
golden EOFs already carry ``KP_OVERFLOW``: no upset can flag a frame that
is flagged already, and every record it changes, loses or adds is sdc
(sift_judge.py).

Stimulus: what sift_core sees is dog_pyramid's 24 layer streams, and the
pyramid does not depend on the core, so the stimulus is the pyramid
harness's golden run of those grey frames (the dog plugin's build, stimulus
and cached golden run, shared with ``--block dog`` at the same size), cycle
for cycle (sift_results.layer_stimulus): the core is driven exactly as in
sift_core_tb.sv, every upset lands in the core, and no child simulates the
pyramid.  Harness: harness/fi_sift_tb.cpp; judgement: sift_judge.py.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from siftqual.fault_injection import simulator
from siftqual.fault_injection.blocks import dog_results
from siftqual.fault_injection.blocks.dog import DogWorkload
from siftqual.fault_injection.blocks.sift_judge import EFFECTS, SiftEffect, classify, effect
from siftqual.fault_injection.blocks.sift_results import (
    LayerStimulus,
    SiftGolden,
    SiftRaw,
    layer_stimulus,
)
from siftqual.fault_injection.classify import effect_lines, median_max, spread_line, tally
from siftqual.fault_injection.plugin import CampaignPlugin, plugin
from siftqual.fault_injection.sites import Site, enumerate_sites
from siftqual.fault_injection.workload import PanWorkload
from siftqual.ground import sources as manifest
from siftqual.ground.outcomes import Outcome
from siftqual.ground.paths import REPO_ROOT

#: Engines per octave of the campaign's build (REQ-KP-7; NE0..NE3).
ENGINES = (2, 1, 1, 1)
#: Effects whose records or counters differ (the record totals are counted over them).
CORRUPTING = ("stream", "records", "flagged")
#: The record counts of an effect row (its ``kp_`` columns).
RECORD_COUNTS = ("golden", "lost", "extra", "changed")
_HARNESS = REPO_ROOT / "fault_injection" / "harness"


@dataclass(frozen=True)
class SiftWorkload(PanWorkload):
    """What a keypoint-core campaign replays; part of its identity in the database."""

    width: int = 224
    height: int = 224


@dataclass(frozen=True)
class EffectRow:
    """The keypoint-level effect of one injection, as stored."""

    effect: str
    frames: int
    flagged: int
    kp_golden: int
    kp_lost: int
    kp_extra: int
    kp_changed: int
    octaves: int
    counters: int


def pyramid_run(w: SiftWorkload) -> tuple[Path, dog_results.DogGolden]:
    """The pyramid harness's golden run of the workload's grey frames (built and run
    once, cached as the pyramid's own campaign caches it)."""
    from siftqual.fault_injection.campaign import golden_for

    dog = plugin("dog")
    dw = DogWorkload(photo=w.photo, frames=w.frames, width=w.width, height=w.height)
    table = enumerate_sites(dog.block, dog.parameters("base", dw, {}))
    path, golden = golden_for(dog, simulator.build(dog, table), dog.stimulus_file(dw))
    assert isinstance(golden, dog_results.DogGolden)
    return path, golden


class Plugin(CampaignPlugin):
    """The keypoint core's campaign."""

    Workload = SiftWorkload
    HARNESS_CORE = "siftqual:fi:sift"
    #: The access trace reads which slot a ring writes (dog_ring's wslot_i).
    EXTRA_VLT = 'public_flat_rd -module "dog_ring" -var "wslot_i"\n'
    EffectRow = EffectRow
    EFFECTS_TITLE = "keypoint-level effect"

    def parameters(self, variant: str, workload: Any, options: Mapping[str, Any]) -> dict[str, int]:
        engines = {f"NE{k}": n for k, n in enumerate(ENGINES)}
        return {**super().parameters(variant, workload, options), **engines}

    def stimulus(self, workload: SiftWorkload) -> LayerStimulus:
        """The pyramid's layer streams of the workload, cycle by cycle."""
        path, g = pyramid_run(workload)
        size = (workload.width, workload.height)
        contrast = workload.config().contrast_threshold
        streams = dog_results.read_beats(path)
        return layer_stimulus(streams, g.cycles, g.sofs, g.lasts, g.errs, size, contrast)

    def maker_files(self) -> list[Path]:
        """The pyramid's stimulus code, RTL and harness make this stimulus too."""
        dog = plugin("dog")
        own = [Path(dog_results.__file__).resolve(), Path(__file__).with_name("sift_results.py")]
        harness = [_HARNESS / "fi_dog_tb.cpp", _HARNESS / "fi_core.h"]
        rtl = manifest.sources(dog.block.core)
        return [*super().maker_files(), *dog.maker_files(), *own, *harness, *rtl]

    def cflags(self, parameters: Mapping[str, int]) -> list[str]:
        return [f"-DSQ_W={parameters['W']}", f"-DSQ_H={parameters['H']}"]

    def check_stimulus(self) -> LayerStimulus:
        """No frame: the site check only flips and settles."""
        import numpy as np

        return LayerStimulus(0, 0, 0, 0, np.zeros(0, np.uint32), np.zeros(0, np.uint64))

    def read_golden(self, path: Path) -> SiftGolden:
        return SiftGolden.read(path)

    def inject_args(self, work: Path) -> list[str]:
        """Where the harness leaves the beats of a run whose output differs."""
        return [str(work)]

    def parse(self, line: str, work: Path) -> SiftRaw:
        return SiftRaw.parse(line, work)

    def judge(self, raw: SiftRaw, site: Site, golden: SiftGolden) -> tuple[Outcome, EffectRow]:
        e: SiftEffect = effect(raw, golden.beats, golden.status)
        counts = (e.golden, e.lost, e.extra, e.changed)
        row = EffectRow(e.name, e.frames, e.flagged, *counts, e.octaves, int(e.counters))
        return classify(e, raw.state_eq), row

    def summarise_effects(self, effects: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
        """The summary's ``sift`` key: ``effects``: effect -> injections;
        ``outcome_of``: effect -> the outcome classes it maps to; ``records``:
        golden records of the differing frames and those lost, extra, changed,
        over the corrupting injections; ``octaves``: octave -> injections that
        changed a record of it; ``frames``: median and largest count of differing
        frames; ``by_structure``: structure -> effect -> injections."""
        t = tally(effects, EFFECTS)
        bad = [e for e in effects if e["effect"] in CORRUPTING]
        octaves = Counter(k for e in bad for k in range(4) if e["octaves"] >> k & 1)
        return {
            "injections": len(effects),
            "effects": t["effects"],
            "outcome_of": t["outcome_of"],
            "records": {f: sum(e[f"kp_{f}"] for e in bad) for f in RECORD_COUNTS},
            "octaves": {str(k): octaves.get(k, 0) for k in range(4)},
            "frames": median_max(bin(e["frames"]).count("1") for e in bad if e["frames"]),
            "counters": sum(e["counters"] for e in effects),
            "by_structure": t["by_structure"],
        }

    def format_effects(self, summary: Mapping[str, Any]) -> str:
        d = summary
        lines = effect_lines(self.EFFECTS_TITLE, d)
        r = d["records"]
        if any(r.values()):
            lines.append(
                f"records of the differing frames: {r['golden']} golden, {r['lost']} lost, "
                f"{r['extra']} extra, {r['changed']} changed"
            )
            lines.append(
                "octaves changed: " + ", ".join(f"{k} {n}" for k, n in d["octaves"].items())
            )
        if d["counters"]:
            lines.append(f"status counters moved: {d['counters']} injections")
        lines += spread_line("frames of a corrupting run", d.get("frames"))
        return "\n".join(lines)
