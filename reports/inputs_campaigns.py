"""Typed fault-injection campaigns: campaigns/campaigns.json and each campaign's own
summary (``siftqual campaign`` writes ``<database>.json`` beside its database, with
the throughput of its injections)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypedDict

from siftqual.ground.errors import SiftqualError
from siftqual.reports.inputs_fields import (
    JSON,
    integer,
    mapping,
    number,
    obj,
    objects,
    strings,
    text,
)


class Rate(TypedDict):
    """A proportion with its two-sided 95 % Clopper-Pearson interval."""

    k: int
    n: int
    p: float
    lo: float
    hi: float


class Statistics(TypedDict, total=False):
    """fault_injection.stats.summary, passed through to the tables and plots."""

    injections: int
    counts: dict[str, int]
    rates: dict[str, dict[str, Rate]]
    failure: dict[str, float]
    avf: dict[str, dict[str, Any]]
    uninjected_structures: dict[str, dict[str, Any]]
    sample_size: dict[str, Any]


@dataclass(frozen=True)
class Identity:
    """What a campaign injected: its database's meta table."""

    variant: str
    seed: str | None
    model: str
    protections: list[str]
    workload: JSON


@dataclass(frozen=True)
class ZeroClaim:
    """Events of one outcome class and the one-sided 95 % upper bound of its rate."""

    count: int | None
    one_sided_upper: float


@dataclass(frozen=True)
class Throughput:
    """The injections of one ``siftqual campaign`` run and their wall time."""

    injections: int
    seconds: float
    per_hour: float | None


@dataclass
class Campaign:
    """One campaign of campaigns.json."""

    label: str
    database: str
    identity: Identity
    injections_planned: int
    injections_done: int
    selected_bits: int
    statistics: Statistics | None
    fit: dict[str, dict[str, float] | None] = field(default_factory=dict)
    zero_claims: dict[str, ZeroClaim] = field(default_factory=dict)
    throughput: Throughput | None = None  #: from the campaign's own summary
    raw: JSON = field(default_factory=dict)  #: the JSON, for the plots

    @property
    def name(self) -> str:
        """The campaign's name in the qualify job: its database's stem."""
        return Path(self.database).stem


@dataclass
class Campaigns:
    """campaigns/campaigns.json."""

    campaigns: list[Campaign]
    command: str | None = None

    @property
    def with_results(self) -> list[Campaign]:
        return [c for c in self.campaigns if c.statistics is not None]


def _campaign(c: JSON, where: str) -> Campaign:
    ident = obj(c, "identity", where)
    stats = c.get("statistics")
    if stats is not None:
        s = mapping(stats, f"{where}: statistics")
        for key in ("counts", "rates", "failure"):
            mapping(s.get(key), f"{where}: statistics: {key}")
        mapping(s["rates"].get("overall"), f"{where}: statistics: rates: overall")
    fit = obj(c, "fit", where)
    for orbit, f in fit.items():
        if f is not None:
            for k in ("nominal", "lo", "hi"):
                number(mapping(f, f"{where}: fit: {orbit}"), k, f"{where}: fit: {orbit}", 0.0)
    zc = {
        k: ZeroClaim(
            None if z.get("count") is None else integer(z, "count", where),
            number(z, "one_sided_upper", f"{where}: zero_claims: {k}", 1.0) or 0.0,
        )
        for k, z in (
            (k, mapping(v, f"{where}: zero_claims: {k}"))
            for k, v in obj(c, "zero_claims", where).items()
        )
    }
    return Campaign(
        label=text(c, "label", where) or text(ident, "variant", where, "?") or "?",
        database=text(c, "database", where, "") or "",
        identity=Identity(
            variant=text(ident, "variant", f"{where}: identity", "?") or "?",
            seed=text(ident, "seed", f"{where}: identity"),
            model=text(ident, "model", f"{where}: identity", "sbu") or "sbu",
            protections=strings(ident, "protections", f"{where}: identity"),
            workload=obj(ident, "workload", f"{where}: identity"),
        ),
        injections_planned=integer(c, "injections_planned", where),
        injections_done=integer(c, "injections_done", where),
        selected_bits=integer(c, "selected_bits", where),
        statistics=stats,
        fit=fit,
        zero_claims=zc,
        raw=c,
    )


def own_summary(root: Path, c: Campaign) -> Path | None:
    """The campaign's own summary: ``<database stem>.json`` in the qualify folder's
    campaigns/, else beside the database as recorded."""
    if not c.database:
        return None
    db = Path(c.database)
    for p in (root / "campaigns" / f"{c.name}.json", db.with_suffix(".json")):
        if p.is_file() and p.name != "campaigns.json":
            return p
    return None


def throughput(value: Any, path: Path, c: Campaign) -> Throughput | None:
    """The throughput of a campaign's own summary; a summary of another campaign (another
    variant or seed than campaigns.json records) is an error, not a figure to show."""
    d = mapping(value, str(path))
    meta = obj(d, "campaign", str(path))
    for key, want in (("variant", c.identity.variant), ("seed", c.identity.seed)):
        got = text(meta, key, f"{path}: campaign")
        if got is not None and want is not None and got != want:
            raise SiftqualError(
                f"{path}: {key} {got} is not that of campaign {c.label} ({want}) in "
                "campaigns.json; rerun the campaign or campaign-report"
            )
    t = d.get("throughput")
    if t is None:
        return None
    t = mapping(t, f"{path}: throughput")
    where = f"{path}: throughput"
    seconds = number(t, "seconds", where, 0.0) or 0.0
    ran = integer(t, "injections", where)
    return Throughput(ran, seconds, 3600.0 * ran / seconds if seconds > 0 else None)


def campaigns(value: Any, path: Path) -> Campaigns:
    """campaigns.json, validated."""
    d = mapping(value, str(path))
    cs = [
        _campaign(c, f"{path}: campaigns[{i}]")
        for i, c in enumerate(objects(d, "campaigns", str(path)))
    ]
    return Campaigns(cs, text(d, "command", str(path)))
