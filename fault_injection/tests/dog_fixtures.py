"""The pyramid's build and golden run, shared by the test_dog_* modules.

One build pair (the read-only one and the one that makes the hidden output
registers writable) and one golden run of the campaign default, 3 real-image
frames of 160x96 back to back, about 51,000 cycles, so the CLI tests and the
fixture share the cached builds.  A test module wraps :func:`dog_built` in a
session fixture of its own; every wrapper returns the one object cached here.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from siftqual.fault_injection import simulator
from siftqual.fault_injection.blocks.dog import DogWorkload
from siftqual.fault_injection.blocks.dog_judge import GoldenLayers
from siftqual.fault_injection.blocks.dog_results import DogGolden, DogRaw
from siftqual.fault_injection.classify import hang_bound
from siftqual.fault_injection.plugin import plugin
from siftqual.fault_injection.simulator import Binary, FaultLine
from siftqual.fault_injection.sites import SiteTable, enumerate_sites

#: The pyramid's campaign plugin.
DOG = plugin("dog")

#: The campaign default: 3 frames of 160x96 of ``astronaut``, panning.
DOG_WORKLOAD = DogWorkload()


@dataclass
class DogBuilt:
    table: SiteTable
    binaries: dict[str, Binary]
    stimulus: Path
    golden_file: Path
    golden: DogGolden
    layers: GoldenLayers

    def index(self, path: str) -> int:
        return [s.path for s in self.table.sites].index(path)

    def trace(self, site: str, word: int) -> list[tuple[int, str]]:
        """The golden run's accesses of a ring slot's word: (edge, "R" or "W"), in order.

        A ring's reads are traced under its first slot's site (one read port)."""
        scope = site[: site.rindex(".g_slot[")]
        rep = min(
            i for i, s in enumerate(self.table.sites) if s.path.startswith(scope + ".g_slot[")
        )
        a = self.golden.accesses
        mine = (a["word"] == word) & (
            ((a["site"] == rep) & (a["key"] & 1 == 0))
            | ((a["site"] == self.index(site)) & (a["key"] & 1 == 1))
        )
        return [(int(k) >> 1, "W" if k & 1 else "R") for k in sorted(a[mine]["key"])]

    def run(
        self,
        faults: list[FaultLine],
        work: Path,
        converge: bool = True,
        max_cycles: int | None = None,
    ) -> dict[int, DogRaw]:
        """Inject ``faults``, each with the binary that reaches its site."""
        out: dict[int, DogRaw] = {}
        groups: dict[Path, list[FaultLine]] = {}
        for f in faults:
            groups.setdefault(self.binaries[self.table.sites[f.site].path].exe, []).append(f)
        bound = max_cycles or hang_bound(self.golden.cycles)
        for group in groups.values():
            binary = self.binaries[self.table.sites[group[0].site].path]
            for r in simulator.inject(
                DOG, binary, self.stimulus, self.golden_file, group, work, bound, converge
            ):
                out[r.fault_id] = r
        return out


_DOG: list[DogBuilt] = []


def dog_built(factory: pytest.TempPathFactory) -> DogBuilt:
    """The cached build pair and golden run (one per test process)."""
    if not _DOG:
        w = DOG_WORKLOAD
        table = enumerate_sites(DOG.block, DOG.parameters("base", w, {}))
        binaries = simulator.build_for(DOG, table, {s.path for s in table.sites})
        stim = DOG.stimulus_file(w)
        gfile = factory.mktemp("fi-dog") / "golden.bin"
        # Both builds replay the same workload; the read-only one is the golden run's.
        first = next(b for b in binaries.values() if not b.writable)
        golden = simulator.run_golden(DOG, first, stim, gfile)
        assert isinstance(golden, DogGolden)
        assert golden.frames_file is not None
        layers = GoldenLayers.from_frames(golden.frames_file)
        _DOG.append(DogBuilt(table, binaries, stim, gfile, golden, layers))
    return _DOG[0]
