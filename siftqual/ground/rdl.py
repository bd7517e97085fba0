"""The register description (dut/regs/siftqual.rdl) and its generated files.

``load()`` compiles the SystemRDL with systemrdl-compiler and reduces it to
plain dataclasses; the emitters (``rdl_sv``, ``rdl_py``, ``rdl_md``) turn that
into the checked-in files, which ``rdl_gen`` writes and checks.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT

RDL_DIR = REPO_ROOT / "dut" / "regs"
RDL_TOP = RDL_DIR / "siftqual.rdl"
#: The block whose registers match_regs.sv implements.
MATCH_BLOCK = "match"
#: Bytes of every block's window: a block's port decodes 8 address bits.
WINDOW = 0x100
#: Markers around the generated tables in dut/SPEC.md.
SPEC = REPO_ROOT / "dut" / "SPEC.md"


@dataclass(frozen=True)
class Field:
    """One field of a register, with the properties the generators read."""

    name: str
    lsb: int
    width: int
    reset: int | None  #: None: no storage (a wire of the block, e.g. a status bit)
    sw: str  #: "rw" or "r"
    counter: bool  #: a saturating counter (adds a per-cycle increment)
    sticky: bool  #: set by the block, cleared by reset only
    model_name: str | None
    model_set: str | None  #: "config", "counters", "hardened", "rx_counters", ...
    model_lsb: int
    model_fmt: str | None  #: "mac", "ipv4" or None (decimal)
    sat: tuple[int, int] | None  #: REQ-SYS-3 range
    sat_param: str | None  #: build parameter that lowers sat[1] and the reset
    desc: str
    req: str | None


@dataclass(frozen=True)
class Register:
    """One 32-bit register of a block."""

    name: str
    block: str
    offset: int  #: byte offset in the block's window (what its port decodes)
    addr: int  #: byte address in the pipeline map
    desc: str
    write_sat: bool  #: the whole 32-bit write saturates to the field's range
    fi_group: str | None  #: the prim_tmr_reg its stored fields go into
    fields: tuple[Field, ...]  #: LSB first

    @property
    def access(self) -> str:
        return "RW" if any(f.sw == "rw" for f in self.fields) else "RO"

    @property
    def reset(self) -> int:
        return sum((f.reset or 0) << f.lsb for f in self.fields)

    def slot(self, f: Field) -> str:
        """The name of a field in the generated structs."""
        single = len(self.fields) == 1 and f.name == "value"
        return self.name.lower() if single else f"{self.name.lower()}_{f.name}"


@dataclass(frozen=True)
class Block:
    """A window of the pipeline map: registers, or a reserved region."""

    name: str
    title: str
    base: int
    size: int
    rtl: bool
    desc: str
    regs: tuple[Register, ...]


def _field(node: object) -> Field:
    from systemrdl.node import FieldNode

    assert isinstance(node, FieldNode)
    p = node.get_property
    lo, hi = p("sat_min"), p("sat_max")
    if (lo is None) != (hi is None):
        raise SiftqualError(f"{node.get_path()}: sat_min and sat_max go together")
    return Field(
        name=node.inst_name,
        lsb=node.lsb,
        width=node.width,
        reset=p("reset"),
        sw="rw" if node.is_sw_writable else "r",
        counter=bool(p("counter")),
        sticky=bool(p("stickybit")),
        model_name=p("model_name"),
        model_set=p("model_set"),
        model_lsb=p("model_lsb") or 0,
        model_fmt=p("model_fmt"),
        sat=None if lo is None else (lo, hi),
        sat_param=p("sat_param"),
        desc=p("desc") or "",
        req=p("req"),
    )


def load(top: Path = RDL_TOP) -> tuple[Block, ...]:
    """The pipeline map of ``top``, blocks in address order."""
    from systemrdl import RDLCompileError, RDLCompiler
    from systemrdl.node import AddrmapNode, MemNode, RegNode

    rdlc = RDLCompiler()
    try:
        rdlc.compile_file(str(top), incl_search_paths=[str(top.parent)])
        root = rdlc.elaborate(top.stem)
    except RDLCompileError as exc:
        raise SiftqualError(f"{top}: SystemRDL does not compile ({exc})") from exc
    blocks: list[Block] = []
    for node in root.top.children():
        p = node.get_property
        if isinstance(node, MemNode):
            blocks.append(
                Block(
                    node.inst_name,
                    node.inst_name,
                    node.absolute_address,
                    node.size,
                    bool(p("rtl")),
                    p("desc") or "",
                    (),
                )
            )
            continue
        assert isinstance(node, AddrmapNode), node.get_path()
        regs: list[Register] = []
        for r in node.children():
            assert isinstance(r, RegNode), r.get_path()
            fields = tuple(_field(f) for f in r.fields())
            reg = Register(
                r.inst_name,
                node.inst_name,
                r.address_offset,
                r.absolute_address,
                r.get_property("desc") or "",
                bool(r.get_property("write_sat")),
                r.get_property("fi_group"),
                fields,
            )
            if reg.write_sat and (len(fields) != 1 or fields[0].sat is None):
                raise SiftqualError(f"{reg.name}: write_sat needs one field with a range")
            regs.append(reg)
        blocks.append(
            Block(
                node.inst_name,
                p("name") or node.inst_name,
                node.absolute_address,
                node.size,
                bool(p("rtl")),
                p("desc") or "",
                tuple(regs),
            )
        )
    names = [r.name for b in blocks for r in b.regs]
    if len(names) != len(set(names)):
        raise SiftqualError(f"{top}: register names are not unique across blocks")
    return tuple(blocks)


def block(blocks: tuple[Block, ...], name: str) -> Block:
    """The block called ``name``."""
    return next(b for b in blocks if b.name == name)


def cfg_layout(b: Block) -> list[tuple[str, int, list[tuple[Register, Field]]]]:
    """The packed cfg_t: each configuration value of ``b`` once, in address order
    (a register's fields MSB first), its width and the fields that hold its bits."""
    out: dict[str, list[tuple[Register, Field]]] = {}
    for r in b.regs:
        for f in reversed(r.fields):
            if f.model_set == "config" and f.model_name:
                out.setdefault(f.model_name, []).append((r, f))
    layout = []
    for name, parts in out.items():
        width = max(f.model_lsb + f.width for _, f in parts)
        if sum(f.width for _, f in parts) != width:
            raise SiftqualError(f"{name}: its fields do not cover bits {width - 1}:0 once")
        layout.append((name, width, parts))
    return layout
