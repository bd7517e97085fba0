"""The report as data: sections of paragraphs, tables and figures.

The HTML and the PDF are two renderings of one :class:`Document`, so they
cannot disagree.  Cell text is plain; a status cell (pass, pass with
waivers, fail, not covered, waived, not run) is coloured by both renderers alike.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

#: Status words that renderers colour.
STATUS_CLASS = {
    "pass": "ok",
    "pass with waivers": "ok",
    "fail": "bad",
    "error": "bad",
    "timeout": "bad",
    "violated": "bad",
    "not covered": "warn",
    "not_covered": "warn",
    "not run": "warn",
    "not recorded": "warn",
    "open": "warn",
    "waived": "info",
    "skipped": "info",
}


@dataclass
class Para:
    """A paragraph; ``kind`` is "p", "note" or "notrun"."""

    text: str
    kind: str = "p"


@dataclass
class Table:
    """A table with a header row; ``status`` is the index of a status column."""

    header: list[str]
    rows: list[list[str]]
    caption: str = ""
    status: int | None = None
    widths: list[float] | None = None  #: relative column widths for the PDF


@dataclass
class Figure:
    """A PNG written by :mod:`siftqual.reports.plots`."""

    path: Path
    caption: str


Block = Para | Table | Figure


@dataclass
class Section:
    """A numbered section (``number`` "6" or "6.2")."""

    number: str
    title: str
    blocks: list[Block] = field(default_factory=list)
    subsections: list[Section] = field(default_factory=list)
    anchor: str = ""

    def sub(self, title: str) -> Section:
        """Add a numbered subsection."""
        s = Section(f"{self.number}.{len(self.subsections) + 1}", title)
        s.anchor = "s" + s.number.replace(".", "-")
        self.subsections.append(s)
        return s

    def add(self, *blocks: Block) -> Section:
        """Append blocks; returns self."""
        self.blocks.extend(blocks)
        return self


@dataclass
class Document:
    """The whole report."""

    title: str
    subtitle: str
    doc_id: str
    revision: str
    date: str
    config_id: str
    verdict: str
    identity: list[tuple[str, str]]  #: title-page rows
    sections: list[Section] = field(default_factory=list)

    def section(self, title: str) -> Section:
        """Add a numbered top-level section."""
        s = Section(str(len(self.sections) + 1), title)
        s.anchor = f"s{s.number}"
        self.sections.append(s)
        return s


def status_class(text: str) -> str:
    """The colour class of a status cell ("" when it is not a status)."""
    return STATUS_CLASS.get(text.strip().lower().split(":")[0], "")
