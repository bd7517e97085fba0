"""Small seeded campaigns on every block give the rows they gave before the engine was shared.

The expected rows (tests/data/same_rows/<name>.json) are the databases of six
small campaigns made by the per-block code this engine replaced (the matching
core base and hardened, the front end, its parts rx (double-bit upsets) and
bayer, the pyramid), normalised: the identity without its volatile keys,
the fault list, each result without its wall time, each effect.  The
campaigns run again with the same command line and must give the same rows
(REQ-FI-2, REQ-FI-4, REQ-FI-7): a change of the engine, a plugin or a
harness that moves one outcome or effect shows here.

The pyramid's campaign draws one fault on a site only the writable build
reaches; to keep one build of the pyramid in ``make test``, its fault list
is regenerated from the seed and checked, and its faults on sites the
read-only build reaches are replayed (each fault's result is its own: the
harness forks a child per fault).

Refresh (only after a change meant to move outcomes): ``python
fault_injection/tests/test_same_rows.py DIR`` with DIR holding the six
databases, e.g. made by the campaigns' command lines below.
"""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

DATA = Path(__file__).parent / "data" / "same_rows"
CLI = [sys.executable, "-m", "siftqual.cli", "campaign", "--quiet", "-j", "2"]
_SMALL = ["--size", "128x64", "--feature-limit", "60", "--limit-max", "64"]
_FRONT = ["--size", "128x64", "--frames", "2"]
#: The campaigns: name -> their command line's options.
CAMPAIGNS: dict[str, list[str]] = {
    "match": [*_SMALL, "--n", "60", "--seed", "11"],
    "match-h": [*_SMALL, "--n", "60", "--seed", "12", "--variant", "hardened"],
    "frontend": ["--block", "frontend", *_FRONT, "--n", "60", "--seed", "13"],
    "rx": ["--block", "rx", *_FRONT, "--n", "40", "--seed", "14", "--model", "mbu"],
    "bayer": ["--block", "bayer", *_FRONT, "--n", "40", "--seed", "15"],
    "dog": ["--block", "dog", "--n", "60", "--seed", "16"],
}
#: Identity keys that differ between equal campaigns (times, paths, the RTL hash's form).
VOLATILE = ("created", "started", "elapsed", "design_hash", "build_dir")

Rows = dict[str, Any]


def rows(db: Path) -> Rows:
    """A campaign database as plain data: ``meta`` (key, JSON value) pairs without the
    volatile keys, and every row of ``faults``, ``results`` (no ``seconds``) and the
    effects table (any table named ``*effects``), in id order."""
    con = sqlite3.connect(db)
    try:
        tables = [r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")]
        out: Rows = {"meta": sorted(con.execute("SELECT key, value FROM meta"))}
        out["meta"] = [list(kv) for kv in out["meta"] if kv[0] not in VOLATILE]
        for t in tables:
            if t == "meta":
                continue
            cur = con.execute(f"SELECT * FROM {t} ORDER BY id")
            names = [d[0] for d in cur.description]
            recs = [dict(zip(names, r, strict=True)) for r in cur]
            for r in recs:
                r.pop("seconds", None)
            out["effects" if t.endswith("effects") else t] = recs
        return out
    finally:
        con.close()


def expected(name: str) -> Rows:
    return json.loads((DATA / f"{name}.json").read_text())


def campaign(db: Path, *args: str) -> None:
    r = subprocess.run([*CLI, *args, "--db", str(db)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]


def _same(got: list[dict], want: list[dict], what: str) -> None:
    assert len(got) == len(want), what
    for g, w in zip(got, want, strict=True):
        assert g == w, (what, g, w)


def _check(name: str, tmp: Path) -> None:
    db = tmp / f"{name}.sqlite"
    campaign(db, *CAMPAIGNS[name])
    got, want = rows(db), expected(name)
    assert sorted(got) == sorted(want)
    for key in want:
        _same(got[key], want[key], f"{name}: {key}")


class TestMatch:
    """The matching core at LimitMax 64 (the builds of conftest.py's fixtures)."""

    @pytest.mark.parametrize("name", ["match", "match-h"])
    def test_same_rows(self, name: str, tmp_path: Path) -> None:
        """Base and hardened: the same faults, outcomes, registers and identity."""
        _check(name, tmp_path)


class TestFrontend:
    """The front end at 128x64 and its two parts (one build)."""

    @pytest.mark.parametrize("name", ["frontend", "rx", "bayer"])
    def test_same_rows(self, name: str, tmp_path: Path) -> None:
        """The same faults, outcomes and frame-level effects."""
        _check(name, tmp_path)


class TestDog:
    """The pyramid at 160x96 (the read-only build only)."""

    def test_same_rows(self, tmp_path: Path) -> None:
        """The seed's fault list and identity as before, and the same outcomes and
        layer- and keypoint-level effects of every fault the read-only build reaches."""
        from siftqual.fault_injection import faults as faultlib
        from siftqual.fault_injection import simulator
        from siftqual.fault_injection.campaign import golden_for, site_table
        from siftqual.fault_injection.cli import spec_of
        from siftqual.fault_injection.faults import Fault

        want = expected("dog")
        args = _parse(CAMPAIGNS["dog"])
        spec = spec_of(args)
        table = site_table(spec)
        fast = simulator.build(spec.plugin, table)
        _, golden = golden_for(spec.plugin, fast, spec.plugin.stimulus_file(spec.workload))
        meta = {
            **spec.identity(),
            "n": spec.n,
            "golden_cycles": golden.cycles,
            "golden_hash": f"{golden.final_hash:016x}",
        }
        assert [[k, json.dumps(v, sort_keys=True)] for k, v in sorted(meta.items())] == want["meta"]
        selected = table.select(spec.classes, spec.protections, spec.under)
        n = len(want["faults"])
        drawn = faultlib.generate(selected, n, golden.cycles, spec.seed, spec.model, spec.mbu_width)
        by_path = table.by_path()
        keys = [(f.site, f.word, f.bits_text(), f.cycle) for f in drawn]
        assert keys == [(r["site"], r["word"], r["bits"], r["cycle"]) for r in want["faults"]]
        assert [(by_path[f.site].site_class, by_path[f.site].structure) for f in drawn] == [
            (r["site_class"], r["structure"]) for r in want["faults"]
        ]
        reached = [f for f in drawn if f.site not in fast.unreachable]
        assert len(reached) >= 50
        csv = tmp_path / "reached.csv"
        replay = [Fault(i, f.site, f.word, f.bits, f.cycle) for i, f in enumerate(reached)]
        faultlib.write_csv(csv, replay, {p: s.depth for p, s in by_path.items()})
        db = tmp_path / "dog.sqlite"
        campaign(db, "--block", "dog", "--faults", str(csv))
        got = rows(db)
        ids = [f.fault_id for f in reached]
        for key in ("results", "effects"):
            mine = [{**r, "id": i} for r, i in zip(got[key], ids, strict=True)]
            _same(mine, [want[key][i] for i in ids], f"dog: {key}")


def _parse(options: list[str]) -> Any:
    """The campaign's command line, parsed as ``siftqual campaign`` parses it."""
    import argparse

    from siftqual.fault_injection.cli import add_parser

    parser = argparse.ArgumentParser()
    add_parser(parser.add_subparsers())
    return parser.parse_args(["campaign", *options])


def main(folder: Path) -> None:
    """Write the expected rows of the six databases in ``folder`` (``<name>.sqlite``)."""
    DATA.mkdir(parents=True, exist_ok=True)
    for name in CAMPAIGNS:
        tables = rows(folder / f"{name}.sqlite")
        parts = []  # one row a line: a changed outcome is a one-line diff
        for key, recs in sorted(tables.items()):
            lines = ",\n".join(json.dumps(r, sort_keys=True) for r in recs)
            parts.append(f"{json.dumps(key)}: [\n{lines}\n]")
        (DATA / f"{name}.json").write_text("{\n" + ",\n".join(parts) + "\n}\n")
        print(f"wrote {DATA / f'{name}.json'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
