"""The inputs of the certification report, read from one qualify folder.

``siftqual report --from QUALIFY_DIR`` reads whatever of these exists:

=================================  ==========================================
``regress/<variant>/``             ``siftqual regress --out``: summary.json
                                   and junit.xml
``pytest/junit.xml``               the model and classification tests
``campaigns/campaigns.json``       ``siftqual campaign-report``
``synth/synth.json``               ``siftqual synth --json``
``coverage/functional.json``       functional coverage (covergroups)
``coverage/code/summary.json``     code coverage (per module)
``coverage/closure.json``          requirement closure and waivers
``model/summary.json``             the model path of ``siftqual qualify``
``commands.json``                  the qualify job's steps
=================================  ==========================================

An input that is absent is ``None`` (the report says "not run"); one that
exists but cannot be read is a :class:`SiftqualError` (one line).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from siftqual.ground.errors import SiftqualError

#: Input name -> path inside QUALIFY_DIR (regressions are found per variant).
FILES = {
    "campaigns": "campaigns/campaigns.json",
    "synth": "synth/synth.json",
    "functional": "coverage/functional.json",
    "code": "coverage/code/summary.json",
    "closure": "coverage/closure.json",
    "model": "model/summary.json",
    "commands": "commands.json",
    "pytest": "pytest/junit.xml",
}


@dataclass
class Regression:
    """One ``siftqual regress --out`` folder."""

    variant: str
    folder: Path
    summary: dict[str, Any] | None
    junit: dict[str, Any] | None  #: counts and failures read from junit.xml
    command: str | None  #: command.txt or the summary's "command", if recorded


@dataclass
class Inputs:
    """Everything the report is made from."""

    root: Path
    regressions: list[Regression] = field(default_factory=list)
    campaigns: dict[str, Any] | None = None
    synth: dict[str, Any] | None = None
    functional: dict[str, Any] | None = None
    code: dict[str, Any] | None = None
    closure: dict[str, Any] | None = None
    model: dict[str, Any] | None = None
    commands: list[dict[str, Any]] | None = None
    pytest: dict[str, Any] | None = None
    waivers: list[dict[str, Any]] | None = None
    waivers_file: Path | None = None
    found: list[str] = field(default_factory=list)  #: relative paths read

    def command_of(self, folder: str, step_words: tuple[str, ...] = ()) -> str | None:
        """The recorded command of an input: its folder's command.txt or commands.json."""
        txt = self.root / folder / "command.txt"
        if txt.is_file():
            return txt.read_text().strip() or None
        for s in self.commands or []:
            name = str(s.get("step", "")).lower()
            if step_words and all(w in name for w in step_words):
                return s.get("command") or None
        return None


def read_json(path: Path) -> Any:
    """A JSON file, or a one-line error naming it."""
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise SiftqualError(f"{path}: not valid JSON ({exc.msg}, line {exc.lineno})") from exc
    except UnicodeDecodeError as exc:
        raise SiftqualError(f"{path}: not a text file") from exc


def read_junit(path: Path) -> dict[str, Any]:
    """Counts, time and the non-passing testcases of a JUnit XML file."""
    from junitparser import Error, Failure, JUnitXml, Skipped

    try:
        xml = JUnitXml.fromfile(str(path))
    except Exception as exc:  # junitparser raises lxml/ElementTree errors
        raise SiftqualError(f"{path}: not a JUnit XML file ({exc})") from exc
    suites = [xml] if xml._tag == "testsuite" else list(xml)
    out: dict[str, Any] = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0, "time": 0.0}
    bad: list[dict[str, str]] = []
    cases: list[dict[str, Any]] = []
    for suite in suites:
        out["time"] += float(suite.time or 0.0)
        for case in suite:
            out["tests"] += 1
            status, message = "pass", ""
            for r in case.result:
                if isinstance(r, Failure):
                    status = "fail"
                elif isinstance(r, Error):
                    status = "error"
                elif isinstance(r, Skipped):
                    status = "skipped"
                message = (r.message or r.text or "").strip().splitlines()[0:1]
                message = message[0] if message else ""
            key = {"pass": None, "fail": "failures", "error": "errors", "skipped": "skipped"}
            if key[status]:
                out[key[status]] += 1
            row = {
                "suite": suite.name or "",
                "name": f"{case.classname}.{case.name}" if case.classname else str(case.name),
                "status": status,
                "time": float(case.time or 0.0),
                "message": message,
            }
            cases.append(row)
            if status in ("fail", "error"):
                bad.append(row)
    out["time"] = round(out["time"], 3)
    out["failed"] = bad
    out["cases"] = cases
    return out


def _regression(variant: str, folder: Path) -> Regression:
    summary = read_json(folder / "summary.json") if (folder / "summary.json").is_file() else None
    if summary is not None and not isinstance(summary, dict):
        raise SiftqualError(f"{folder / 'summary.json'}: not a regression summary")
    junit = read_junit(folder / "junit.xml") if (folder / "junit.xml").is_file() else None
    command = None
    if (folder / "command.txt").is_file():
        command = (folder / "command.txt").read_text().strip() or None
    elif summary and summary.get("command"):
        command = str(summary["command"])
    return Regression(variant, folder, summary, junit, command)


def _waivers(root: Path) -> tuple[list[dict[str, Any]] | None, Path | None]:
    """coverage/waivers.yaml of the qualify folder, else the repository's."""
    import yaml

    from siftqual.ground.paths import REPO_ROOT

    for path in (root / "coverage" / "waivers.yaml", REPO_ROOT / "coverage" / "waivers.yaml"):
        if not path.is_file():
            continue
        try:
            data = yaml.safe_load(path.read_text())
        except yaml.YAMLError as exc:
            raise SiftqualError(f"{path}: not valid YAML ({exc})") from exc
        if isinstance(data, dict):
            data = data.get("waivers", [data])
        rows = []
        for w in data or []:
            rows.append(w if isinstance(w, dict) else {"what": str(w)})
        return rows, path
    return None, None


def collect(root: Path) -> Inputs:
    """Read every input that exists under ``root``."""
    if not root.exists():
        raise SiftqualError(f"{root}: no such qualify folder (run 'siftqual qualify' first)")
    if not root.is_dir():
        raise SiftqualError(f"{root}: not a folder (give --from QUALIFY_DIR)")
    inp = Inputs(root=root)
    for name, rel in FILES.items():
        path = root / rel
        if not path.is_file():
            continue
        value = read_junit(path) if path.suffix == ".xml" else read_json(path)
        kind = list if name == "commands" else dict
        if not isinstance(value, kind):
            raise SiftqualError(f"{path}: expected a JSON {kind.__name__}")
        setattr(inp, name, value)
        inp.found.append(rel)
    legacy = root / "summary.json"  # a model-path-only `siftqual qualify` wrote it at the top
    if inp.model is None and legacy.is_file():
        value = read_json(legacy)
        if isinstance(value, dict) and ("pairs" in value or "speed" in value):
            inp.model = value
            inp.found.append("summary.json")
    regress = root / "regress"
    if regress.is_dir():
        for folder in sorted(p for p in regress.iterdir() if p.is_dir()):
            if (folder / "summary.json").is_file() or (folder / "junit.xml").is_file():
                inp.regressions.append(_regression(folder.name, folder))
                inp.found.append(f"regress/{folder.name}/")
    order = {"base": 0, "tmr": 1, "ecc": 2, "hardened": 3}
    inp.regressions.sort(key=lambda r: (order.get(r.variant, 9), r.variant))
    if not inp.found:
        raise SiftqualError(
            f"{root}: none of the qualify inputs (regress/<variant>/, "
            + ", ".join(FILES.values())
            + ") is there; is this the folder 'siftqual qualify --out' wrote?"
        )
    inp.waivers, inp.waivers_file = _waivers(root)
    return inp
