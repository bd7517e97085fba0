"""One block's part of ``make bench``: the protocol of a block's ``bench`` plugin.

A block names its bench module in its description (``plugins: bench:``); the
module has ``TITLE`` (the line printed above its table), ``AFTER`` (the blocks
whose sections it reads, run first when chosen) and ``section(full, earlier)``,
which measures and returns a :class:`Section`.  ``earlier`` holds the sections
already run in the same ``make bench``, by block name, so that a block can put
another's figures beside its own (the simulation cost per clock, side by side
in one run on a shared machine).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from siftqual.ground import blocks

#: The sections before the blocks' (the model's quality and speed) and after them
#: (the environment's speed, the fault-injection throughput).
MODEL_SECTIONS = ("quality", "speed")
TAIL_SECTIONS = ("env", "fault_injection")


def names() -> tuple[str, ...]:
    """Every section name, the blocks' from their descriptions (light: no plugin is
    imported, so the command line can offer them)."""
    return (*MODEL_SECTIONS, *sorted(blocks.with_plugin("bench")), *TAIL_SECTIONS)


@dataclass
class Section:
    """A block's measured figures: the objects, their table and their JSON."""

    figures: list = field(default_factory=list)
    text: str = ""
    json: list[dict] = field(default_factory=list)
