"""What every section builder shares: the typed inputs, the verdict's findings, and
the evidence it gathers for junit.xml and summary.json."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from siftqual.reports.collect import EXPECTED, Inputs
from siftqual.reports.document import Document, Figure, Para, Section
from siftqual.reports.inputs_closure import Requirement
from siftqual.reports.verdict import Assessment

#: Rows of a long list (code holes) shown before "... N more".
MAX_ROWS = 400
NOT_RUN = "not run"
NOT_RECORDED = "not recorded"


@dataclass
class Context:
    """One report being built."""

    inp: Inputs
    config: dict[str, Any]
    out: Path
    requirements: list[Requirement]
    assessment: Assessment
    doc: Document
    junit: dict[str, list[dict[str, Any]]] = field(default_factory=dict)  #: suite -> cases
    sections: dict[str, Any] = field(default_factory=dict)  #: summary.json's "sections"
    plots: list[str] = field(default_factory=list)  #: figures, relative to ``out``

    @property
    def figures_dir(self) -> Path:
        return self.out / "figures"

    def check(self, suite: str, name: str, status: str, message: str = "", **extra: Any) -> None:
        """One testcase of junit.xml (status pass, fail or skipped)."""
        case = {"name": name, "status": status, "message": message, **extra}
        self.junit.setdefault(suite, []).append(case)

    def present(self, name: str) -> None:
        """An input that was read."""
        self.check("inputs", name, "pass")

    def missing(self, sec: Section, name: str) -> bool:
        """Say input ``name`` (a key of collect.EXPECTED) is not run, if so."""
        if not self.inp.is_missing(name):
            return False
        what, command = EXPECTED[name]
        sec.add(Para(f"{what}: {NOT_RUN}. Produce it with: {command}", "notrun"))
        self.check("inputs", what, "skipped", NOT_RUN)
        return True

    def figure(self, sec: Section, path: Path | None, caption: str) -> None:
        """A plot, when the plotter drew one."""
        if path is not None:
            sec.add(Figure(path, caption))
            self.plots.append(str(path.relative_to(self.out)))


def f(x: float | None, fmt: str = ".2f", unit: str = "") -> str:
    """A number, or '-' when there is none."""
    return "-" if x is None else f"{x:{fmt}}{unit}"
