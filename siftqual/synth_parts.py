"""Synthesis in parts: a block's top with its large repeated modules as black boxes.

A block's description may name ``synthesis: parts:`` (the keypoint core: its
26 engines and 4 detectors).  :func:`siftqual.synth.synthesize` then maps the
top once with those modules black-boxed (``read_slang --blackboxed-module``),
reads every black-box instance and its parameters from the elaborated
netlist (:func:`read_instances`), maps each distinct (module, parameters)
once on its own, and adds its cells once per instance (:func:`compose`).

Why: Yosys's flattening flow maps every instance again, and yosys-slang's
hierarchy modes give each instance a module of its own, so the 26 identical
engines would be mapped 26 times (hours on this machine).  What it costs:
nothing is optimised across a part's boundary (a constant input port, logic
two parts could share), so the figure is an upper bound of the flattened
one; ports are kept, as a real floorplan with these modules would keep them.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable
from pathlib import Path

#: The elaborated netlist's part instances, as Yosys ``dump`` writes them.
DUMP = "parts.il"

_CELL = re.compile(r"^\s*cell \\(\S+) ")
_PARAM = re.compile(r"^\s*parameter \\(\S+) (\S+)")


def script(top: str, parts: Iterable[str], names: dict[str, list[str]]) -> tuple[str, str]:
    """``read_slang`` options and the commands to run right after it.

    ``names`` gives each part's declared parameters and localparams (an
    elaborated instance carries both): Yosys refuses a black box used with
    parameters, so they are written out and then unset.
    """
    parts = list(parts)
    if not parts:
        return "", ""
    options = "".join(f" --blackboxed-module {p}" for p in parts)
    sel = " ".join(f"{top}/t:{p}" for p in parts)
    lines = [f"tee -q -o {DUMP} dump {sel}"]
    for p in parts:
        unset = " ".join(f"-unset {n}" for n in names[p])
        if unset:
            lines.append(f"setparam {unset} {top}/t:{p}")
    return options, "".join(f"{ln}\n" for ln in lines)


def _value(text: str) -> int:
    """An RTLIL constant: ``44`` or ``32'00000000000000000000000000101100``."""
    return int(text.split("'", 1)[1], 2) if "'" in text else int(text)


def read_instances(path: Path, parts: Iterable[str]) -> Counter[tuple[str, tuple]]:
    """Instances per (part, sorted parameter items) in a ``dump`` of the part cells."""
    wanted = set(parts)
    out: Counter[tuple[str, tuple]] = Counter()
    cell: str | None = None
    params: dict[str, int] = {}
    for line in [*path.read_text().splitlines(), "end"]:
        if m := _CELL.match(line):
            cell, params = m.group(1), {}
        elif cell is not None and (m := _PARAM.match(line)):
            params[m.group(1)] = _value(m.group(2))
        elif cell is not None and line.strip() == "end":
            if cell in wanted:
                out[(cell, tuple(sorted(params.items())))] += 1
            cell = None
    return out


def compose(glue: dict[str, int], parts: Iterable[tuple[dict[str, int], int]]) -> dict[str, int]:
    """The top's cells: the glue's (without the black boxes) plus each part's per instance."""
    total = Counter(glue)
    for cells, n in parts:
        for name, k in cells.items():
            total[name] += n * k
    return dict(sorted(total.items()))
