"""A ring block's harness builds and golden run, the part its test fixtures share.

The pyramid and the keypoint core keep their line and window buffers in
dog_ring slots, whose reads the golden run traces under the ring's first
slot (one read port), and have output registers that only the writable
build reaches.  :class:`RingBuilt` is one block's build pair, stimulus and
golden run; :func:`ring_built` makes it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from siftqual.fault_injection import simulator
from siftqual.fault_injection.classify import hang_bound
from siftqual.fault_injection.plugin import CampaignPlugin, Golden, Raw
from siftqual.fault_injection.simulator import Binary, FaultLine
from siftqual.fault_injection.sites import SiteTable, enumerate_sites


@dataclass
class RingBuilt:
    plugin: CampaignPlugin
    table: SiteTable
    binaries: dict[str, Binary]
    stimulus: Path
    golden_file: Path
    golden: Any  # the block's Golden (DogGolden, SiftGolden)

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
    ) -> dict[int, Any]:
        """Inject ``faults``, each with the binary that reaches its site."""
        out: dict[int, Raw] = {}
        groups: dict[Path, list[FaultLine]] = {}
        for f in faults:
            groups.setdefault(self.binaries[self.table.sites[f.site].path].exe, []).append(f)
        bound = max_cycles or hang_bound(self.golden.cycles)
        for group in groups.values():
            binary = self.binaries[self.table.sites[group[0].site].path]
            for r in simulator.inject(
                self.plugin, binary, self.stimulus, self.golden_file, group, work, bound, converge
            ):
                out[r.fault_id] = r
        return out


def ring_built(
    plugin: CampaignPlugin, workload: Any, golden_file: Path, golden_type: type[Golden]
) -> RingBuilt:
    """The base build pair of ``workload`` and its golden run into ``golden_file``."""
    table = enumerate_sites(plugin.block, plugin.parameters("base", workload, {}))
    binaries = simulator.build_for(plugin, table, {s.path for s in table.sites})
    stim = plugin.stimulus_file(workload)
    # Both builds replay the same workload; the read-only one is the golden run's.
    first = next(b for b in binaries.values() if not b.writable)
    golden = simulator.run_golden(plugin, first, stim, golden_file)
    assert isinstance(golden, golden_type)
    return RingBuilt(plugin, table, binaries, stim, golden_file, golden)
