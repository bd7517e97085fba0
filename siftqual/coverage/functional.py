"""Functional coverage, the reading side: merge run databases, summarise, sample campaigns.

The covergroups themselves and what a test samples into them (the groups,
bins, :class:`~siftqual.dut.dv.fcov.FunctionalCoverage`, ``export_run``) are
the DV library's (dut/dv/fcov.py): the cocotb and pyuvm tests sample there,
below fault_injection, while this module reads campaign databases
(fault_injection/store.py) and so sits above both.

:func:`merge` adds the hits of many runs with cocotb-coverage's
``merge_coverage`` and :func:`summary` gives the ``functional.json`` of
``siftqual coverage merge``.
"""

from __future__ import annotations

import ast
import json
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cocotb_coverage import coverage as cc

from siftqual.dut.dv.fcov import (
    GROUPS,
    OUTCOMES,
    ROOT,
    SITE_CLASSES,
    TOOL,
    FunctionalCoverage,
    group_entry,
)
from siftqual.ground.errors import SiftqualError

# ---- reading databases ------------------------------------------------------------------------


def _label(text: str) -> str:
    """A bin key as exported (str of a label or of a cross tuple) as a bin name part."""
    if text.startswith("("):
        try:
            parts = ast.literal_eval(text)
        except (ValueError, SyntaxError):
            return text
        return "/".join(str(p) for p in parts)
    return text


def read_xml(path: Path) -> list[dict[str, Any]]:
    """The covergroups of one cocotb-coverage XML database (merged or not)."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise SiftqualError(f"{path}: not a cocotb-coverage XML database ({exc})") from None
    items = {el.get("abs_name"): el for el in root.iter() if el.get("abs_name")}
    groups: list[dict[str, Any]] = []
    prefix = f"top.{ROOT}."
    for name, el in items.items():
        parts = name.split(".")
        if not name.startswith(prefix) or len(parts) != 3:
            continue
        bins = []
        for item in el:
            at_least = int(item.get("at_least", "1"))
            for b in item:
                if b.get("bin") is None:
                    continue
                hits = int(b.get("hits", "0"))
                bins.append(
                    {
                        "name": f"{item.tag}.{_label(b.get('bin', ''))}",
                        "hits": hits,
                        "at_least": at_least,
                        "covered": hits >= at_least,
                    }
                )
        groups.append(group_entry(parts[2], bins))
    order = {g: i for i, g in enumerate(GROUPS)}
    groups.sort(key=lambda g: (order.get(g["name"], len(order)), g["name"]))
    return groups


def summary(groups: list[dict[str, Any]], runs: int) -> dict[str, Any]:
    """The ``functional.json`` document of a merged database."""
    total = sum(len(g["bins"]) for g in groups)
    covered = sum(b["covered"] for g in groups for b in g["bins"])
    return {
        "tool": TOOL,
        "runs": runs,
        "covergroups": groups,
        "total": {
            "bins": total,
            "covered": covered,
            "percent": round(100.0 * covered / total, 2) if total else 0.0,
        },
    }


def run_files(paths: Sequence[Path]) -> list[Path]:
    """Every run database under the given folders (or the files themselves), sorted."""
    found: list[Path] = []
    for p in paths:
        if p.is_dir():
            found.extend(sorted(q for q in p.rglob("*.xml") if q.is_file()))
        elif p.is_file():
            found.append(p)
        else:
            raise SiftqualError(f"{p}: no such file or folder")
    return found


def campaign_db(dbs: Sequence[Path], out: Path) -> tuple[Path, int]:
    """A database holding only the campaign covergroup, sampled from SQLite campaign results."""
    from siftqual.fault_injection.store import Store

    cov = FunctionalCoverage()
    n = 0
    for path in dbs:
        if not path.is_file():
            raise SiftqualError(f"{path}: no such campaign database")
        store = Store(path)
        try:
            rows = store.rows()
        except Exception as exc:  # sqlite3.DatabaseError on a file that is not one
            raise SiftqualError(f"{path}: not a campaign database ({exc})") from None
        finally:
            store.close()
        bad = [
            r for r in rows if r["site_class"] not in SITE_CLASSES or r["outcome"] not in OUTCOMES
        ]
        if bad:
            r = bad[0]
            raise SiftqualError(
                f"{path}: injection {r['id']} has site class {r['site_class']!r} / outcome "
                f"{r['outcome']!r} outside the covergroup's bins"
            )
        n += cov.sample_campaign(rows)
    return cov.export(out), n


def empty_db(out: Path) -> Path:
    """A database of every group with no hits (the base every merge starts from)."""
    return FunctionalCoverage().export(out)


#: The files :func:`merge` writes into its output folder.
MERGE_OUTPUTS = ("functional.xml", "campaign.xml", "empty.xml")


def merge(run_dirs: Sequence[Path], out: Path, campaigns: Sequence[Path] = ()) -> dict[str, Any]:
    """Merge every run database of ``run_dirs`` and the campaigns into ``out``.

    Writes ``out/functional.xml`` (cocotb-coverage's merge_coverage) and
    ``out/functional.json``; returns the JSON document.
    """
    # A previous merge's output is not a run.  Only the files a merge writes are
    # skipped: the runs may well live in a folder below ``out`` (make qualify
    # keeps them in out/functional-runs/<variant>/).
    outdir = out.resolve()
    own = {outdir / n for n in MERGE_OUTPUTS}
    files = [f for f in run_files(run_dirs) if f.resolve() not in own]
    out.mkdir(parents=True, exist_ok=True)
    for f in files:
        read_xml(f)  # a clear error on a file that is not a database
    parts = [empty_db(out / "empty.xml")]
    if campaigns:
        db, _ = campaign_db(list(campaigns), out / "campaign.xml")
        parts.append(db)
    merged = out / "functional.xml"
    cc.merge_coverage(lambda _msg: None, str(merged), *(str(p) for p in [*parts, *files]))
    (out / "empty.xml").unlink()
    doc = summary(read_xml(merged), runs=len(files))
    (out / "functional.json").write_text(json.dumps(doc, indent=1) + "\n")
    return doc
