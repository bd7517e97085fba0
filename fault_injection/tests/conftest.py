"""Shared fixtures of the fault-injection tests: small builds, a small workload.

The matching core's shape is the smallest that exercises everything:
LimitMax 64, a 512x384 real-image workload of 3 frames with the feature
limit at 60 (every frame hits it), about 54,000 cycles.  The front end's is
its campaign default: 3 real-image frames of 256x128 at payload 1464,
about 106,000 cycles.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from siftqual.fault_injection import simulator
from siftqual.fault_injection.blocks.frontend import FrontendGolden, FrontendWorkload
from siftqual.fault_injection.blocks.frontend_judge import FrontendRaw
from siftqual.fault_injection.blocks.match import Golden, MatchWorkload, RawResult
from siftqual.fault_injection.classify import hang_bound
from siftqual.fault_injection.plugin import plugin
from siftqual.fault_injection.sites import SiteTable, enumerate_sites, fields

#: The plugins of the two blocks these fixtures build.
MATCH, FRONTEND = plugin("match"), plugin("frontend")
LIMIT_MAX = 64
WORKLOAD = MatchWorkload(width=512, height=384, feature_limit=60)
#: CLI options of the same shape.
SHAPE_ARGS = ["--size", "512x384", "--feature-limit", "60", "--limit-max", str(LIMIT_MAX)]


@dataclass
class Built:
    table: SiteTable
    binaries: dict[str, simulator.Binary]
    stimulus: Path
    golden_file: Path
    golden: Golden

    def index(self, path: str) -> int:
        return [s.path for s in self.table.sites].index(path)

    def site(self, pattern: str) -> str:
        """The one site path that ends with ``pattern``."""
        hits = [s.path for s in self.table.sites if s.path.endswith(pattern)]
        assert len(hits) == 1, (pattern, hits)
        return hits[0]

    def run(self, faults: list[simulator.FaultLine], work: Path) -> dict[int, RawResult]:
        binary = self.binaries[self.table.sites[faults[0].site].path]
        return {
            r.fault_id: r
            for r in simulator.inject(
                MATCH,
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


def match_table(variant: str) -> SiteTable:
    """The matching core's site table at LimitMax 64, P 1."""
    params = MATCH.parameters(variant, WORKLOAD, {"limit_max": LIMIT_MAX, "ways": 1})
    return enumerate_sites(MATCH.block, params, variant)


def _build(variant: str, tmp: Path) -> Built:
    table = match_table(variant)
    binaries = simulator.build_for(MATCH, table, {s.path for s in table.sites})
    stim = MATCH.stimulus_file(WORKLOAD)
    first = next(iter(binaries.values()))
    gfile = tmp / f"golden-{variant}.bin"
    golden = simulator.run_golden(MATCH, first, stim, gfile)
    assert isinstance(golden, Golden)
    return Built(table, binaries, stim, gfile, golden)


@pytest.fixture(scope="session")
def base(tmp_path_factory: pytest.TempPathFactory) -> Built:
    return _built("base", tmp_path_factory)


@pytest.fixture(scope="session")
def hardened(tmp_path_factory: pytest.TempPathFactory) -> Built:
    return _built("hardened", tmp_path_factory)


# ---- The front end (frontend_top): one build and golden run of the default shape ----

#: The front end's test workload: the campaign default (3 frames of 256x128,
#: payload 1464), so the CLI tests and the fixture share one build.
FRONTEND_WORKLOAD = FrontendWorkload()


@dataclass
class FrontendBuilt:
    table: SiteTable
    binary: simulator.Binary
    stimulus: Path
    golden_file: Path
    golden: FrontendGolden
    fields: dict[str, dict[str, list[int]]]

    def index(self, path: str) -> int:
        return [s.path for s in self.table.sites].index(path)

    def bit(self, site: str, field: str, offset: int = 0) -> int:
        """Bit ``offset`` of a struct field of a site, from the netlist's layout."""
        lo, width = self.fields[site][field]
        assert offset < width
        return lo + offset

    def trace(self, site: str, word: int) -> list[tuple[int, str]]:
        """The golden run's accesses of a RAM word: (edge, "R" or "W"), in order."""
        a = self.golden.accesses
        keys = a[(a["site"] == self.index(site)) & (a["word"] == word)]["key"]
        return [(int(k) >> 1, "W" if k & 1 else "R") for k in sorted(keys)]

    def run(
        self, faults: list[simulator.FaultLine], work: Path, converge: bool = True
    ) -> dict[int, FrontendRaw]:
        return {
            r.fault_id: r
            for r in simulator.inject(
                FRONTEND,
                self.binary,
                self.stimulus,
                self.golden_file,
                faults,
                work,
                hang_bound(self.golden.cycles),
                converge,
            )
        }


_FRONTEND: list[FrontendBuilt] = []


@pytest.fixture(scope="session")
def frontend(tmp_path_factory: pytest.TempPathFactory) -> FrontendBuilt:
    if not _FRONTEND:
        w = FRONTEND_WORKLOAD
        params = FRONTEND.parameters("base", w, {})
        table = enumerate_sites(FRONTEND.block, params)
        binaries = simulator.build_for(FRONTEND, table, {s.path for s in table.sites})
        (binary,) = {b.exe: b for b in binaries.values()}.values()  # one build reaches all
        stim = FRONTEND.stimulus_file(w)
        gfile = tmp_path_factory.mktemp("fi-frontend") / "golden.bin"
        frames = str(gfile.with_suffix(".frames"))  # frontend_tb.cpp's result format
        golden = simulator.run_golden(FRONTEND, binary, stim, gfile, extra=[frames])
        assert isinstance(golden, FrontendGolden)
        layout = fields(FRONTEND.block, params)
        _FRONTEND.append(FrontendBuilt(table, binary, stim, gfile, golden, layout))
    return _FRONTEND[0]
