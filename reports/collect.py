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

Each input is parsed once, here, into the types of ``inputs_*.py``; the
sections read those, never the raw JSON.  An input that is absent is
``None`` (the report says "not run"); one that exists but cannot be read,
or whose fields have the wrong type, is a :class:`SiftqualError` (one line).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from siftqual.ground.errors import SiftqualError
from siftqual.ground.variants import VARIANTS
from siftqual.reports import inputs_campaigns, inputs_closure, inputs_evidence, inputs_runs
from siftqual.reports.inputs_campaigns import Campaigns
from siftqual.reports.inputs_closure import Closure, Waiver
from siftqual.reports.inputs_evidence import CodeCoverage, Functional, Model, Synthesis
from siftqual.reports.inputs_runs import Junit, Regression, Step, read_junit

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

#: Input name -> (what it is, the command that produces it): the "not run" lines of
#: the sections and the open items of the verdict, in section order.
EXPECTED = {
    "regressions": (
        "regression (regress/<variant>/)",
        "siftqual regress --profile smoke --variant base --out regress/base",
    ),
    "closure": (
        "requirement closure (coverage/closure.json)",
        "siftqual coverage closure ... -o coverage/closure.json",
    ),
    "functional": (
        "functional coverage (coverage/functional.json)",
        "siftqual coverage merge RUNS -o coverage",
    ),
    "code": (
        "code coverage (coverage/code/summary.json)",
        "siftqual coverage code regress/*/coverage -o coverage/code",
    ),
    "campaigns": (
        "fault campaigns (campaigns/campaigns.json)",
        "siftqual campaign-report base.sqlite hardened.sqlite -o campaigns",
    ),
    "synth": (
        "synthesis (synth/synth.json)",
        "siftqual synth --quick --target all --variant base --variant hardened "
        "--json synth/synth.json",
    ),
    "model": (
        "model path figures (model/summary.json)",
        "siftqual qualify --out QUALIFY_DIR",
    ),
}

#: How each JSON input is parsed.
_PARSERS: dict[str, Callable[[Any, Path], Any]] = {
    "campaigns": inputs_campaigns.campaigns,
    "synth": inputs_evidence.synthesis,
    "functional": inputs_evidence.functional,
    "code": inputs_evidence.code,
    "closure": inputs_closure.closure,
    "model": inputs_evidence.model,
    "commands": inputs_runs.steps,
}


@dataclass
class Inputs:
    """Everything the report is made from."""

    root: Path
    regressions: list[Regression] = field(default_factory=list)
    campaigns: Campaigns | None = None
    synth: Synthesis | None = None
    functional: Functional | None = None
    code: CodeCoverage | None = None
    closure: Closure | None = None
    model: Model | None = None
    commands: list[Step] | None = None
    pytest: Junit | None = None
    waivers: list[Waiver] | None = None
    waivers_file: Path | None = None
    found: list[str] = field(default_factory=list)  #: relative paths read

    def command_of(self, folder: str, step_words: tuple[str, ...] = ()) -> str | None:
        """The recorded command of an input: its folder's command.txt or commands.json."""
        txt = self.root / folder / "command.txt"
        if txt.is_file():
            return txt.read_text().strip() or None
        for s in self.commands or []:
            name = s.step.lower()
            if step_words and all(w in name for w in step_words):
                return s.command or None
        return None

    def step(self, name: str) -> Step | None:
        """The qualify step of exactly this name."""
        return next((s for s in self.commands or [] if s.step == name), None)

    def missing(self) -> list[tuple[str, str]]:
        """(what, command) of every expected input that is not there, in section order."""
        absent = {
            "regressions": not self.regressions,
            "campaigns": self.campaigns is None or not self.campaigns.campaigns,
            **{
                k: getattr(self, k) is None
                for k in EXPECTED
                if k not in ("regressions", "campaigns")
            },
        }
        return [EXPECTED[k] for k in EXPECTED if absent[k]]

    def is_missing(self, name: str) -> bool:
        """Whether input ``name`` (a key of EXPECTED) is not there."""
        return EXPECTED[name] in self.missing()


def read_json(path: Path) -> Any:
    """A JSON file, or a one-line error naming it."""
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise SiftqualError(f"{path}: not valid JSON ({exc.msg}, line {exc.lineno})") from exc
    except UnicodeDecodeError as exc:
        raise SiftqualError(f"{path}: not a text file") from exc


def _regression(variant: str, folder: Path) -> Regression:
    summary = read_json(folder / "summary.json") if (folder / "summary.json").is_file() else None
    if summary is not None and not isinstance(summary, dict):
        raise SiftqualError(f"{folder / 'summary.json'}: not a regression summary")
    junit = read_junit(folder / "junit.xml") if (folder / "junit.xml").is_file() else None
    return inputs_runs.regression(variant, folder, summary, junit)


def _waivers(root: Path) -> tuple[list[Waiver] | None, Path | None]:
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
        return inputs_closure.waivers(data), path
    return None, None


def _throughputs(inp: Inputs) -> None:
    """Each campaign's throughput, from its own summary (the campaign run timed it)."""
    for c in inp.campaigns.campaigns if inp.campaigns else []:
        path = inputs_campaigns.own_summary(inp.root, c)
        if path is not None:
            c.throughput = inputs_campaigns.throughput(read_json(path), path, c)


def collect(root: Path) -> Inputs:
    """Read and parse every input that exists under ``root``."""
    if not root.exists():
        raise SiftqualError(f"{root}: no such qualify folder (run 'siftqual qualify' first)")
    if not root.is_dir():
        raise SiftqualError(f"{root}: not a folder (give --from QUALIFY_DIR)")
    inp = Inputs(root=root)
    for name, rel in FILES.items():
        path = root / rel
        if not path.is_file():
            continue
        value = read_junit(path) if path.suffix == ".xml" else _PARSERS[name](read_json(path), path)
        setattr(inp, name, value)
        inp.found.append(rel)
    legacy = root / "summary.json"  # a model-path-only `siftqual qualify` wrote it at the top
    if inp.model is None and legacy.is_file():
        value = read_json(legacy)
        if isinstance(value, dict) and ("pairs" in value or "speed" in value):
            inp.model = inputs_evidence.model(value, legacy)
            inp.found.append("summary.json")
    regress = root / "regress"
    if regress.is_dir():
        for folder in sorted(p for p in regress.iterdir() if p.is_dir()):
            if (folder / "summary.json").is_file() or (folder / "junit.xml").is_file():
                inp.regressions.append(_regression(folder.name, folder))
                inp.found.append(f"regress/{folder.name}/")
    order = {v: i for i, v in enumerate(VARIANTS)}
    inp.regressions.sort(key=lambda r: (order.get(r.variant, len(order)), r.variant))
    if not inp.found:
        raise SiftqualError(
            f"{root}: none of the qualify inputs (regress/<variant>/, "
            + ", ".join(FILES.values())
            + ") is there; is this the folder 'siftqual qualify --out' wrote?"
        )
    _throughputs(inp)
    inp.waivers, inp.waivers_file = _waivers(root)
    return inp
