"""One run of ``dog_pyramid`` on grey frames, judged against the model.

The frames go into the C++ harness back to back (no gap: the demosaic's
output rate) or with idle cycles, the model's pyramid (REQ-DOG-1..5) is
built from the same frames, and the first difference is named
(:func:`dog_compare.first_mismatch`).  `siftqual sim CAPTURE.pcap
--dump-stages`, the block tests and the bench run the pyramid through
:func:`run_grey`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from siftqual.dut.dog.dv import dog_harness as harness
from siftqual.dut.dog.dv.dog_compare import first_mismatch, rtl_layer
from siftqual.model.pyramid import Octave, build_pyramid


@dataclass
class PyramidOutcome:
    """Result of one pyramid simulation."""

    frames: int
    total_cycles: int
    #: per frame, G[0][5]'s first to last value (the deepest layer of octave 0)
    cycles_per_frame: list[int]
    #: first input pixel to the first value of each stream, frame 0: {(k, i): cycles}
    latency: dict[tuple[int, int], int]
    difference: str | None  #: the first difference from the model, None when equal
    model: list[list[Octave]]
    result: harness.Result


def run_grey(
    greys: list[np.ndarray],
    work: Path,
    idle_percent: int = 0,
    seed: int = 1,
    model_greys: list[np.ndarray] | None = None,
) -> PyramidOutcome:
    """The RTL pyramid on ``greys`` (all one size), in ``work``; compared with the model's
    pyramid of ``model_greys`` (default: the same frames)."""
    h, w = greys[0].shape
    exe = harness.build(w, h)
    stim = harness.Stimulus(seed=seed)
    for g in greys:
        stim.frame(g, idle_percent)
    res = harness.run(exe, stim, work, harness.max_cycles_for(w, h, len(greys), idle_percent))
    model = [build_pyramid(g) for g in (greys if model_greys is None else model_greys)]
    deepest = res.streams[(0, harness.N_GAUSS - 1)]
    t0 = res.inputs[0][0] if res.inputs else 0
    return PyramidOutcome(
        frames=len(deepest),
        total_cycles=res.total_cycles,
        cycles_per_frame=[f.last - f.first + 1 for f in deepest],
        latency={key: fr[0].first - t0 for key, fr in res.streams.items() if fr},
        difference=first_mismatch(model, res),
        model=model,
        result=res,
    )


def dump_layers(res: harness.Result, frame: int, d: Path) -> int:
    """Write the RTL's layers of ``frame`` as the model's --dump-stages does; files written."""
    d.mkdir(parents=True, exist_ok=True)
    n = 0
    for k in range(harness.N_OCTAVES):
        for kind, count in (("gauss", harness.N_GAUSS), ("dog", harness.N_GAUSS - 1)):
            for i in range(count):
                layer = rtl_layer(res, frame, kind, k, i)
                if layer is not None:
                    np.save(d / f"{kind}_o{k}_l{i}.npy", layer)
                    n += 1
    return n
