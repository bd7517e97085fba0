"""Campaigns side by side: `siftqual campaign-report DB [DB ...] -o DIR`.

Each database is summarised from its own records (the identity in its meta
table names the block, the variant, the workload and the selected sites, so
the site table and the bits behind FIT are enumerated again from the same
RTL; a block with effects adds their counts under its name) and
the campaigns are laid out in columns: outcome rates with 95 %
Clopper-Pearson intervals, the failure rate with its one-sided upper bound,
AVF per structure, FIT and MTBF for the LEO and GEO upset rates.  Written as
Markdown (for a reader) and JSON (for the certification report).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from siftqual.fault_injection import stats
from siftqual.fault_injection.orbits import ORBITS
from siftqual.fault_injection.plugin import DEFAULT_BLOCK, CampaignPlugin, choice
from siftqual.fault_injection.sites import SiteTable, design_hash, enumerate_sites
from siftqual.fault_injection.store import Store
from siftqual.ground.errors import SiftqualError
from siftqual.ground.outcomes import FAILURES, Outcome


def summarise_db(db: Path, confidence: float = 0.95) -> dict[str, Any]:
    """The summary of one campaign database, FIT for every orbit."""
    if not db.is_file():
        raise SiftqualError(f"{db}: no such campaign database")
    store = Store(db)
    try:
        meta = store.meta()
        if not meta:
            raise SiftqualError(f"{db}: not a campaign database (no identity)")
        rows = store.rows()
        planned = store.fault_count()
        effects = store.effects()
    finally:
        store.close()
    plugin, under = choice(meta.get("block", DEFAULT_BLOCK))
    table = _table(db, meta, plugin)
    # A campaign of the default block names no block: its variant labels it.
    label = meta.get("block", meta["variant"])
    selected = table.select(meta.get("classes"), meta.get("protections"), under)
    if meta.get("protections"):
        label += " (" + "+".join(meta["protections"]) + " sites)"
    if meta.get("classes"):
        label += " [" + ",".join(meta["classes"]) + "]"
    out: dict[str, Any] = {
        "label": label,
        "database": str(db),
        "identity": meta,
        "injections_planned": planned,
        "injections_done": len(rows),
        "selected_bits": sum(s.bits for s in selected),
        "sites_selected": len(selected),
    }
    if not rows:
        return out
    if plugin.EffectRow is not None:
        out[plugin.block.name] = plugin.summarise_effects(effects)
    structures = {r["structure"] for r in rows}
    sites = [s for s in table.sites if s in selected or s.structure in structures]
    population = sum(s.bits for s in selected) * meta["golden_cycles"]
    per_orbit = {}
    for name, orb in sorted(ORBITS.items()):
        per_orbit[name] = stats.summary(
            rows,
            [s for s in sites if s in selected],
            orb.upset_rate_per_bit_day,
            confidence=confidence,
            population=population,
            uninjected_avf=1.0,
        )
    first = next(iter(per_orbit.values()))
    out["statistics"] = {k: v for k, v in first.items() if k not in ("fit",)}
    out["fit"] = {name: s.get("fit") for name, s in per_orbit.items()}
    n = len(rows)
    out["zero_claims"] = {
        c.value: {
            "count": first["counts"][c.value],
            "one_sided_upper": float(
                stats.one_sided_upper(first["counts"][c.value], n, confidence)
            ),
        }
        for c in (Outcome.SDC, Outcome.DETECTED_UNCORRECTABLE)
    }
    return out


def _table(db: Path, meta: dict[str, Any], plugin: CampaignPlugin) -> SiteTable:
    """The campaign's site table, enumerated again from its identity (REQ-FI-7: refused
    if the RTL changed since)."""
    workload = plugin.Workload(**meta["workload"])
    options = {k: meta[k] for k in plugin.OPTIONS}
    params = plugin.parameters(meta["variant"], workload, options)
    table = enumerate_sites(plugin.block, params, meta["variant"])
    if design_hash(plugin.block, params) != meta["design_hash"]:
        raise SiftqualError(f"{db}: the RTL changed since this campaign ran")
    return table


def compare(dbs: list[Path]) -> dict[str, Any]:
    """Every campaign's summary, in the order given."""
    return {"campaigns": [summarise_db(db) for db in dbs]}


def _pct(r: dict[str, Any]) -> str:
    return f"{100 * r['p']:.2f} % [{100 * r['lo']:.2f}, {100 * r['hi']:.2f}]"


def markdown(rep: dict[str, Any]) -> str:
    """The side-by-side tables."""
    cs = [c for c in rep["campaigns"] if "statistics" in c]
    if not cs:
        return "No campaign has results.\n"
    head = "| | " + " | ".join(c["label"] for c in cs) + " |"
    sep = "|---|" + "---|" * len(cs)
    lines = ["# SEU campaigns side by side", "", head, sep]
    lines.append("| injections | " + " | ".join(str(c["injections_done"]) for c in cs) + " |")
    lines.append("| bits in scope | " + " | ".join(f"{c['selected_bits']:,}" for c in cs) + " |")
    for cls in Outcome:
        cells = [_pct(c["statistics"]["rates"]["overall"][cls.value]) for c in cs]
        lines.append(f"| {cls.value} | " + " | ".join(cells) + " |")
    fail = [c["statistics"]["failure"] for c in cs]
    classes = ", ".join(sorted(f.value for f in FAILURES))
    lines.append(f"| failure ({classes}) | " + " | ".join(_pct(f) for f in fail) + " |")
    lines.append(
        "| failure, one-sided 95 % upper bound | "
        + " | ".join(f"{100 * f['one_sided_upper']:.4f} %" for f in fail)
        + " |"
    )
    for orbit in sorted(cs[0]["fit"]):
        cells = []
        for c in cs:
            fit = c["fit"][orbit]
            cells.append(
                f"{fit['nominal']:.3g} FIT [{fit['lo']:.3g}, {fit['hi']:.3g}]" if fit else "-"
            )
        lines.append(f"| FIT ({orbit}) | " + " | ".join(cells) + " |")
    lines += ["", "Rates are two-sided 95 % Clopper-Pearson intervals (dut/SPEC.md REQ-FI-6).", ""]
    for c in cs:
        lines += [f"## {c['label']}: AVF per structure", ""]
        lines += ["| structure | injections | AVF |", "|---|---|---|"]
        for name, r in sorted(c["statistics"]["avf"].items()):
            lines.append(f"| {name} | {r['n']} | {_pct(r)} |")
        z = c["zero_claims"]
        lines += [
            "",
            f"SDC {z['sdc']['count']} (upper bound {100 * z['sdc']['one_sided_upper']:.4f} %), "
            f"detected uncorrectable {z['detected_uncorrectable']['count']} "
            f"(upper bound {100 * z['detected_uncorrectable']['one_sided_upper']:.4f} %).",
            "",
        ]
        plugin = choice(c["identity"].get("block", DEFAULT_BLOCK))[0]
        if c.get(plugin.block.name):
            lines += plugin.markdown_effects(c["label"], c[plugin.block.name])
    return "\n".join(lines) + "\n"


def write(dbs: list[Path], out: Path) -> tuple[Path, Path]:
    """Write campaigns.md and campaigns.json to ``out``."""
    rep = compare(dbs)
    out.mkdir(parents=True, exist_ok=True)
    md, js = out / "campaigns.md", out / "campaigns.json"
    md.write_text(markdown(rep))
    js.write_text(json.dumps(rep, indent=1) + "\n")
    return md, js


def format_outcomes(summary: dict) -> str:
    """The overall outcome table of a summary, as text."""
    st = summary.get("statistics")
    if not st:
        return "no injection completed"
    lines = [f"{'outcome':24} {'count':>7} {'rate':>8}  95% interval"]
    overall = st["rates"]["overall"]
    for name, r in overall.items():
        ci = f"[{100 * r['lo']:.2f}%, {100 * r['hi']:.2f}%]"
        lines.append(f"{name:24} {r['k']:7d} {100 * r['p']:7.2f}%  {ci}")
    return "\n".join(lines)
