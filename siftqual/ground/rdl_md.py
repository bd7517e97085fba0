"""Markdown exporter of the register description: the SPEC's tables and the
whole pipeline map (dut/regs/siftqual_regs.md).

The SPEC keeps its prose; only the text between a pair of markers
``<!-- BEGIN rdl:NAME -->`` / ``<!-- END rdl:NAME -->`` is generated.
"""

from __future__ import annotations

import re

from siftqual.ground.errors import SiftqualError
from siftqual.ground.rdl import MATCH_BLOCK, Block, Field, Register, block

_GEN = "<!-- generated from dut/regs/*.rdl by `make regs`: edit the .rdl, not this table -->"


def _bits(f: Field) -> str:
    return f"bit {f.lsb}" if f.width == 1 else f"{f.lsb + f.width - 1}:{f.lsb}"


def _range(f: Field) -> str:
    if f.sat is None:
        return ""
    lo, hi = f.sat
    top = f"{f.sat_param} (at most {hi})" if f.sat_param else str(hi)
    return f"{lo}..{top}"


def _reg_bits(r: Register) -> str:
    if r.name == "ID":
        return f"0x{r.reset >> 16:04X}_{r.reset & 0xFFFF:04X}"
    if len(r.fields) == 1 and r.fields[0].counter:
        text = "counter"
    else:
        parts = []
        for f in reversed(r.fields):
            p = _bits(f) if f.name == "value" else f"{_bits(f)} `{f.name}`"
            full = f.sat is not None and f.sat == (0, (1 << f.width) - 1)
            if r.write_sat and not full:
                p += f", {_range(f)}"
            parts.append(p)
        text = ", ".join(parts)
    return f"{text}; {r.desc}" if r.desc else text


def reg_table(b: Block) -> str:
    rows = ["| addr | name | access | reset | bits |", "|---|---|---|---|---|"]
    for r in b.regs:
        reset = "" if r.access == "RO" and r.name != "ID" else f"0x{r.reset:X}"
        rows.append(f"| 0x{r.offset:02X} | `{r.name}` | {r.access} | {reset} | {_reg_bits(r)} |")
    return "\n".join(rows)


def _fmt(f: Field, value: int, width: int) -> str:
    if f.model_fmt == "mac":
        return ":".join(f"{b:02x}" for b in value.to_bytes(width // 8, "big"))
    if f.model_fmt == "ipv4":
        return ".".join(str(b) for b in value.to_bytes(4, "big"))
    return str(value)


def config_table(blocks: tuple[Block, ...]) -> str:
    """REQ-SYS-3: every configuration value of the pipeline, address order."""
    rows = ["| register | width | reset | range | meaning | requirement |", "|---" * 6 + "|"]
    vals: dict[str, list[tuple[Register, Field]]] = {}
    for b in blocks:
        for r in b.regs:
            for f in r.fields:
                if f.model_set == "config" and f.model_name:
                    vals.setdefault(f.model_name, []).append((r, f))
    for name, parts in vals.items():
        width = max(f.model_lsb + f.width for _, f in parts)
        reset = sum((f.reset or 0) << f.model_lsb for _, f in parts)
        head = max(parts, key=lambda p: p[1].model_lsb)[1]
        rng = _range(head) or "any"
        where = ", ".join(r.name for r, _ in parts)
        rows.append(
            f"| `{name}` | {width} | {_fmt(head, reset, width)} | {rng} | {head.desc}"
            f" ({where}) | {head.req or ''} |"
        )
    return "\n".join(rows)


def spec(text: str, blocks: tuple[Block, ...]) -> str:
    """``text`` (dut/SPEC.md) with its generated tables replaced."""
    tables = {"REQ-REG-1": reg_table(block(blocks, MATCH_BLOCK)), "REQ-SYS-3": config_table(blocks)}
    for name, table in tables.items():
        pat = re.compile(rf"(<!-- BEGIN rdl:{name} -->\n).*?(<!-- END rdl:{name} -->)", re.DOTALL)
        if not pat.search(text):
            raise SiftqualError(f"dut/SPEC.md: no markers for the {name} table")
        text = pat.sub(lambda m, t=table: f"{m[1]}{_GEN}\n\n{t}\n\n{m[2]}", text)
    return text


def address_map(blocks: tuple[Block, ...]) -> str:
    """The whole map: every block's window and registers, implemented or not."""
    out = [
        "# Register map of the siftqual pipeline",
        "",
        _GEN,
        "",
        "Each block decodes its own 0x100-byte window (8 address bits, as the",
        "matching core's `reg_addr_i`); a block marked *not in RTL* is specified",
        "for the model and the documents only.",
        "",
        "| base | size | block | in RTL | description |",
        "|---|---|---|---|---|",
    ]
    for b in blocks:
        out.append(
            f"| 0x{b.base:03X} | 0x{b.size:X} | `{b.name}` | {'yes' if b.rtl else 'no'} "
            f"| {b.title}: {b.desc} |"
        )
    for b in blocks:
        if not b.regs:
            continue
        state = "" if b.rtl else " (not in RTL)"
        out += ["", f"## `{b.name}` at 0x{b.base:03X}: {b.title}{state}", "", reg_table(b)]
    return "\n".join(out) + "\n"
