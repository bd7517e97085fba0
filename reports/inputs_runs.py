"""Typed test runs: JUnit XML files, regression folders, the qualify job's steps."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from siftqual.ground.errors import SiftqualError
from siftqual.reports.inputs_fields import (
    JSON,
    counts,
    integer,
    mapping,
    number,
    objects,
    text,
)


@dataclass(frozen=True)
class Case:
    """One JUnit testcase: status is pass, fail, error or skipped."""

    name: str
    status: str
    time: float = 0.0
    message: str = ""
    suite: str = ""


@dataclass(frozen=True)
class Junit:
    """Counts, time and testcases of one JUnit XML file."""

    cases: list[Case]
    time: float

    def count(self, status: str) -> int:
        """Testcases of ``status``."""
        return sum(1 for c in self.cases if c.status == status)

    @property
    def tests(self) -> int:
        return len(self.cases)

    @property
    def failed(self) -> list[Case]:
        """The failed and errored testcases."""
        return [c for c in self.cases if c.status in ("fail", "error")]


def read_junit(path: Path) -> Junit:
    """A JUnit XML file, or a one-line error naming it."""
    from junitparser import Error, Failure, JUnitXml, Skipped

    try:
        xml = JUnitXml.fromfile(str(path))
    except Exception as exc:  # junitparser raises lxml/ElementTree errors
        raise SiftqualError(f"{path}: not a JUnit XML file ({exc})") from exc
    suites = [xml] if xml._tag == "testsuite" else list(xml)
    cases: list[Case] = []
    time = 0.0
    for suite in suites:
        time += float(suite.time or 0.0)
        for case in suite:
            status, message = "pass", ""
            for r in case.result:
                if isinstance(r, Failure):
                    status = "fail"
                elif isinstance(r, Error):
                    status = "error"
                elif isinstance(r, Skipped):
                    status = "skipped"
                lines = (r.message or r.text or "").strip().splitlines()
                message = lines[0] if lines else ""
            name = f"{case.classname}.{case.name}" if case.classname else str(case.name)
            cases.append(Case(name, status, float(case.time or 0.0), message, suite.name or ""))
    return Junit(cases, round(time, 3))


@dataclass(frozen=True)
class Run:
    """One run of a regression (a test, shape and seed)."""

    id: str
    test: str
    status: str
    seed: str | None = None
    duration: float | None = None
    message: str = ""
    reproduce: str | None = None


@dataclass
class Regression:
    """One ``siftqual regress --out`` folder: summary.json and/or junit.xml."""

    variant: str
    folder: Path
    has_summary: bool
    profile: str | None = None
    executor: str | None = None
    duration_s: float | None = None
    counts: dict[str, int] = field(default_factory=dict)
    results: list[Run] = field(default_factory=list)
    junit: Junit | None = None
    command: str | None = None  #: command.txt or the summary's "command", if recorded

    def failed(self) -> list[Run]:
        """The runs that did not pass (from junit.xml when there is no summary)."""
        if not self.results and self.junit is not None:
            return [Run(c.name, c.suite, c.status, message=c.message) for c in self.junit.failed]
        return [r for r in self.results if r.status != "pass"]


def regression(variant: str, folder: Path, summary: Any, junit: Junit | None) -> Regression:
    """A regression folder from its parsed files (``summary`` None when absent)."""
    where = str(folder / "summary.json")
    d: JSON = mapping(summary, where) if summary is not None else {}
    runs = [
        Run(
            id=text(x, "id", where, "") or "",
            test=text(x, "test", where, "") or "",
            status=text(x, "status", where, "") or "",
            seed=text(x, "seed", where),
            duration=number(x, "duration", where),
            message=text(x, "message", where, "") or "",
            reproduce=text(x, "reproduce", where),
        )
        for x in objects(d, "results", where)
    ]
    n = counts(d, "counts", where)
    if not n and junit is not None:
        n = {
            "pass": junit.count("pass"),
            "fail": junit.count("fail"),
            "error": junit.count("error"),
        }
    duration = number(d, "duration_s", where)
    if duration is None and junit is not None:
        duration = junit.time
    command = None
    if (folder / "command.txt").is_file():
        command = (folder / "command.txt").read_text().strip() or None
    command = command or text(d, "command", where)
    return Regression(
        variant=variant,
        folder=folder,
        has_summary=summary is not None,
        profile=text(d, "profile", where),
        executor=text(d, "executor", where),
        duration_s=duration,
        counts=n,
        results=runs,
        junit=junit,
        command=command,
    )


@dataclass(frozen=True)
class Step:
    """One step of the qualify job (commands.json)."""

    step: str
    command: str
    seconds: float | None
    status: int | None  #: exit status; None when not recorded
    start: float | None = None  #: seconds from the job's start (steps run two at once)

    @property
    def failed(self) -> bool:
        return self.status not in (0, None)


def steps(value: Any, path: Path) -> list[Step]:
    """commands.json: a list of steps."""
    if not isinstance(value, list):
        raise SiftqualError(f"{path}: expected a JSON list of steps")
    out = []
    for i, raw in enumerate(value):
        where = f"{path}: [{i}]"
        s = mapping(raw, where)
        st = s.get("status")
        out.append(
            Step(
                step=text(s, "step", where, "") or "",
                command=text(s, "command", where, "") or "",
                seconds=number(s, "seconds", where),
                status=None if st is None else integer(s, "status", where),
                start=number(s, "start", where),
            )
        )
    return out
