"""Shared fixtures of the fault-injection tests: small builds, a small workload.

The shape is the smallest that exercises everything: LimitMax 64, a
512x384 real-image workload of 3 frames with the feature limit at 60 (every
frame hits it), about 54,000 cycles.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from siftqual.fault_injection import simulator
from siftqual.fault_injection.sites import SiteTable, enumerate_sites
from siftqual.fault_injection.workload import WorkloadSpec, stimulus_file

LIMIT_MAX = 64
WORKLOAD = WorkloadSpec(width=512, height=384, feature_limit=60)
#: CLI options of the same shape.
SHAPE_ARGS = ["--size", "512x384", "--feature-limit", "60", "--limit-max", str(LIMIT_MAX)]


@dataclass
class Built:
    table: SiteTable
    binaries: dict[str, simulator.Binary]
    stimulus: Path
    golden_file: Path
    golden: simulator.Golden

    def index(self, path: str) -> int:
        return [s.path for s in self.table.sites].index(path)

    def site(self, pattern: str) -> str:
        """The one site path that ends with ``pattern``."""
        hits = [s.path for s in self.table.sites if s.path.endswith(pattern)]
        assert len(hits) == 1, (pattern, hits)
        return hits[0]

    def run(self, faults: list[simulator.FaultLine], work: Path) -> dict[int, simulator.RawResult]:
        from siftqual.fault_injection.classify import hang_bound

        binary = self.binaries[self.table.sites[faults[0].site].path]
        return {
            r.fault_id: r
            for r in simulator.inject(
                binary,
                self.stimulus,
                self.golden_file,
                faults,
                work,
                hang_bound(self.golden.cycles),
            )
        }


# Cached per process: an xdist worker tears module and session fixtures down
# whenever its queue runs dry (nextitem None) and sets them up again for its
# next batch; the cache keeps the expensive run to one per worker.
_BUILT: dict[str, Built] = {}


def _built(variant: str, factory: pytest.TempPathFactory) -> Built:
    if variant not in _BUILT:
        _BUILT[variant] = _build(variant, factory.mktemp(f"fi-{variant}"))
    return _BUILT[variant]


def _build(variant: str, tmp: Path) -> Built:
    table = enumerate_sites(variant, LIMIT_MAX)
    binaries = simulator.build_for(table, {s.path for s in table.sites})
    stim = stimulus_file(WORKLOAD)
    first = next(iter(binaries.values()))
    gfile = tmp / f"golden-{variant}.bin"
    golden = simulator.run_golden(first, stim, gfile)
    return Built(table, binaries, stim, gfile, golden)


@pytest.fixture(scope="session")
def base(tmp_path_factory: pytest.TempPathFactory) -> Built:
    return _built("base", tmp_path_factory)


@pytest.fixture(scope="session")
def hardened(tmp_path_factory: pytest.TempPathFactory) -> Built:
    return _built("hardened", tmp_path_factory)
