"""The pyramid's build and golden run, shared by the test_dog_* modules.

One build pair (the read-only one and the one that makes the hidden output
registers writable) and one golden run of the campaign default, 3 real-image
frames of 160x96 back to back, about 51,000 cycles, so the CLI tests and the
fixture share the cached builds.  A test module wraps :func:`dog_built` in a
session fixture of its own; every wrapper returns the one object cached here.
"""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from siftqual.fault_injection.blocks.dog import DogWorkload
from siftqual.fault_injection.blocks.dog_judge import GoldenLayers
from siftqual.fault_injection.blocks.dog_results import DogGolden
from siftqual.fault_injection.plugin import plugin

from .ring_fixtures import RingBuilt, ring_built

#: The pyramid's campaign plugin.
DOG = plugin("dog")

#: The campaign default: 3 frames of 160x96 of ``astronaut``, panning.
DOG_WORKLOAD = DogWorkload()


@dataclass
class DogBuilt(RingBuilt):
    layers: GoldenLayers | None = None


_DOG: list[DogBuilt] = []


def dog_built(factory: pytest.TempPathFactory) -> DogBuilt:
    """The cached build pair and golden run (one per test process)."""
    if not _DOG:
        built = ring_built(DOG, DOG_WORKLOAD, factory.mktemp("fi-dog") / "golden.bin", DogGolden)
        assert built.golden.frames_file is not None
        layers = GoldenLayers.from_frames(built.golden.frames_file)
        _DOG.append(DogBuilt(**vars(built), layers=layers))
    return _DOG[0]
