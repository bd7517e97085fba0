"""The campaign database: SQLite, one row per injection, written as it completes.

Tables:

* ``meta`` (key, value): the campaign's identity as JSON values: variant,
  parameters, design hash, workload, seed, fault model, site classes, the
  golden run's cycles and state hash.  A resume must match it exactly.
* ``faults``: the whole fault list, written before the first injection
  (id, site, word, bits, cycle, site_class, structure).
* ``results``: one row per completed injection (id, outcome, status,
  cycles, out_eq, regs_eq, state_eq, early, registers, seconds).  Each is
  committed on its own, so a campaign killed at any point keeps every
  injection that finished and the resume runs exactly the others.
* ``effects`` (a block whose plugin judges at a finer level than the
  outcome: ``CampaignPlugin.EffectRow``): one row per completed injection,
  ``id`` and then the plugin's columns, the fields of its ``EffectRow`` in
  their order (a ``str`` field is TEXT, an ``int`` INTEGER): the front
  end's frame-level effect, the pyramid's layer- and keypoint-level one
  (fault_injection/blocks/).  Written in the same transaction as its
  ``results`` row, so a result never lacks its effect; a block without
  effects (the matching core) has no such table, and readers of ``results``
  need none.  A pyramid database written before this one schema holds the
  same columns in ``dog_effects`` (any ``<name>_effects`` table is read).
"""

from __future__ import annotations

import dataclasses
import json
import sqlite3
import typing
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from siftqual.fault_injection.faults import Fault
from siftqual.ground.errors import SiftqualError

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS faults (
  id INTEGER PRIMARY KEY, site TEXT NOT NULL, word INTEGER NOT NULL, bits TEXT NOT NULL,
  cycle INTEGER NOT NULL, site_class TEXT NOT NULL, structure TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS results (
  id INTEGER PRIMARY KEY REFERENCES faults(id), outcome TEXT NOT NULL, status TEXT NOT NULL,
  cycles INTEGER NOT NULL, out_eq INTEGER NOT NULL, regs_eq INTEGER NOT NULL,
  state_eq INTEGER NOT NULL, early INTEGER NOT NULL, registers TEXT NOT NULL,
  seconds REAL NOT NULL);
"""


#: SQL column types of an effect row's field types.
_SQL_TYPES = {str: "TEXT", int: "INTEGER", float: "REAL", bool: "INTEGER"}


def effect_columns(row: type) -> list[tuple[str, str]]:
    """(name, SQL type) of each field of a plugin's ``EffectRow`` dataclass, in order."""
    hints = typing.get_type_hints(row)
    return [(f.name, _SQL_TYPES[hints[f.name]]) for f in dataclasses.fields(row)]


@dataclass(frozen=True)
class ResultRow:
    """One completed injection, as stored."""

    fault_id: int
    outcome: str
    status: str
    cycles: int
    out_eq: bool
    regs_eq: bool
    state_eq: bool
    early: bool
    registers: tuple[int, ...]
    seconds: float


class Store:
    """A campaign database."""

    def __init__(self, path: Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self.db = sqlite3.connect(path)
            self.db.execute("PRAGMA journal_mode=WAL")
            self.db.execute("PRAGMA synchronous=NORMAL")
            self.db.executescript(_SCHEMA)
        except sqlite3.DatabaseError as exc:
            raise SiftqualError(f"{path}: not a campaign database ({exc})") from None

    def close(self) -> None:
        self.db.close()

    # ---- identity ---------------------------------------------------------------

    def meta(self) -> dict[str, Any]:
        return {k: json.loads(v) for k, v in self.db.execute("SELECT key, value FROM meta")}

    def set_meta(self, meta: dict[str, Any]) -> None:
        with self.db:
            self.db.executemany(
                "INSERT OR REPLACE INTO meta VALUES (?, ?)",
                [(k, json.dumps(v, sort_keys=True)) for k, v in meta.items()],
            )

    # ---- faults and results -------------------------------------------------------

    def fault_count(self) -> int:
        return self.db.execute("SELECT COUNT(*) FROM faults").fetchone()[0]

    def add_faults(self, faults: Iterable[Fault], classes: dict[str, tuple[str, str]]) -> None:
        with self.db:
            self.db.executemany(
                "INSERT INTO faults VALUES (?, ?, ?, ?, ?, ?, ?)",
                [
                    (f.fault_id, f.site, f.word, f.bits_text(), f.cycle, *classes[f.site])
                    for f in faults
                ],
            )

    def faults(self) -> list[Fault]:
        return [
            Fault(i, site, word, tuple(int(b) for b in bits.split(";")), cycle)
            for i, site, word, bits, cycle in self.db.execute(
                "SELECT id, site, word, bits, cycle FROM faults ORDER BY id"
            )
        ]

    def done_ids(self) -> set[int]:
        return {r[0] for r in self.db.execute("SELECT id FROM results")}

    def add_result(self, r: ResultRow, effect: Any | None = None) -> None:
        """Commit one injection's result and its effect (an ``EffectRow``) at once."""
        with self.db:
            if effect is not None:
                values = dataclasses.astuple(effect)
                self.db.execute(
                    f"INSERT OR REPLACE INTO effects VALUES ({', '.join('?' * (1 + len(values)))})",
                    (r.fault_id, *values),
                )
            self.db.execute(
                "INSERT INTO results VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    r.fault_id,
                    r.outcome,
                    r.status,
                    r.cycles,
                    int(r.out_eq),
                    int(r.regs_eq),
                    int(r.state_eq),
                    int(r.early),
                    " ".join(map(str, r.registers)),
                    r.seconds,
                ),
            )

    def enable_effects(self, row: type) -> None:
        """Create the ``effects`` table with the columns of a plugin's ``EffectRow``."""
        cols = "".join(f", {name} {sql} NOT NULL" for name, sql in effect_columns(row))
        with self.db:
            self.db.execute(
                "CREATE TABLE IF NOT EXISTS effects"
                f" (id INTEGER PRIMARY KEY REFERENCES faults(id){cols})"
            )

    def _effects_table(self) -> str | None:
        names = [
            r[0]
            for r in self.db.execute(
                "SELECT name FROM sqlite_master WHERE type='table' AND name LIKE '%effects'"
            )
        ]
        return "effects" if "effects" in names else next(iter(names), None)

    def effects(self) -> list[dict[str, Any]]:
        """Every stored effect of a finished injection, with its fault's site, class and
        structure and its outcome (an effect without a result is left out)."""
        table = self._effects_table()
        if table is None:
            return []
        cur = self.db.execute(
            "SELECT e.*, f.site, f.site_class, f.structure, r.outcome"
            f" FROM {table} e JOIN faults f ON f.id = e.id JOIN results r ON r.id = e.id"
            " ORDER BY e.id"
        )
        names = [d[0] for d in cur.description]
        return [dict(zip(names, row, strict=True)) for row in cur]

    def rows(self) -> list[dict[str, Any]]:
        """Every completed injection joined with its fault (for the statistics)."""
        cur = self.db.execute(
            "SELECT f.id, f.site, f.word, f.bits, f.cycle, f.site_class, f.structure,"
            " r.outcome, r.status, r.cycles, r.early, r.seconds"
            " FROM faults f JOIN results r ON r.id = f.id ORDER BY f.id"
        )
        names = [d[0] for d in cur.description]
        return [dict(zip(names, row, strict=False)) for row in cur]
