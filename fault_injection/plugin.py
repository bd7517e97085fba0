"""The campaign plugin interface: what one block's SEU campaign does that no other block does.

The engine runs every block's campaign the same way: the sites from the
block's netlist and the class rules of its ``block.yaml`` (sites.py), one
harness build and golden run (simulator.py), the fault list, the workers, Dask
and resume (campaign.py), one database (store.py), one command line (cli.py)
and one side-by-side report (report.py).  What differs is the block's
plugin, the module its ``block.yaml`` names under ``plugins: campaign:``,
which defines ``Plugin``, a subclass of :class:`CampaignPlugin`
(fault_injection/blocks/ holds the design's; the engine never imports them
by name, ground/blocks.py imports the module its description names):

* the workload (``Workload``, a frozen dataclass whose fields are the
  identity's ``workload``) and the harness stimulus it makes;
* the block's own options beyond the workload (``OPTIONS``, identity keys
  with their defaults) and the build parameters of the top they give;
* the harness build (its core, Verilator flags, C++ defines, extra control
  lines) and what its command lines add (``golden_args``, ``inject_args``);
* the golden file's layout (``read_golden``) and the harness's result line
  (``parse``);
* the judgement (REQ-FI-4): the outcome class of one result and, for a
  block whose outputs are judged at a finer level, its stored effect
  (``EffectRow``: the effects table's columns), counted for the summary
  under the block's name and printed.

Choices of ``--block`` are :func:`siftqual.ground.blocks.campaign_choices`;
nothing here or in the engine lists block names, but :data:`DEFAULT_BLOCK`.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import inspect
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, ClassVar, Protocol

from siftqual.dut.dv import cpp_harness
from siftqual.fault_injection import workload as pan
from siftqual.fault_injection.workload import PanWorkload
from siftqual.ground import blocks as described
from siftqual.ground.blocks import Block
from siftqual.ground.errors import SiftqualError
from siftqual.ground.outcomes import Outcome
from siftqual.ground.variants import parameters as variant_parameters

#: The block a campaign means when none is named: the matching core, the
#: campaigns' first subject.  Its databases predate ``--block`` and name no
#: block in their identity, so they still resume and report as they are.
DEFAULT_BLOCK = "match"


class Stimulus(Protocol):
    """A harness stimulus (the dut/<block>/dv/<block>_harness.py formats)."""

    def write(self, path: Path) -> None: ...


class Golden(Protocol):
    """What the engine reads of every golden run (a plugin's layout has more)."""

    cycles: int
    final_hash: int


class Raw(Protocol):
    """What the engine stores of every harness result (the ``results`` row)."""

    fault_id: int
    status: str  #: done | hang | crash:SIG | exit:CODE
    cycles: int
    out_eq: bool
    regs_eq: bool
    state_eq: bool
    early: bool
    registers: tuple[int, ...]


@dataclasses.dataclass(frozen=True)
class StatuslessRaw:
    """The fields every harness result line starts with, for a block that keeps no
    status register the engine compares (the pyramid, the keypoint core): a block's
    result adds its own fields after these."""

    fault_id: int
    status: str  #: done | hang | crash:SIG | exit:CODE
    cycles: int
    out_eq: bool = False  #: every output equals the golden run's
    state_eq: bool = False
    early: bool = False  #: decided before the end (REQ-FI-5)

    @property
    def registers(self) -> tuple[int, ...]:
        """The store's register field: none."""
        return ()

    @property
    def regs_eq(self) -> bool:
        return True

    @staticmethod
    def split(line: str, what: str, fields: int) -> tuple[int, str, int, list[str]]:
        """A result line ``R id status cycles [...]``: id, status, cycles and, when the
        status is done, its ``fields`` further fields (else none)."""
        f = line.split()
        if len(f) < 4 or f[0] != "R":
            raise SiftqualError(f"unexpected {what} harness output: {line[:80]!r}")
        if f[2] != "done":
            return int(f[1]), f[2], int(f[3]), []
        if len(f) != 4 + fields:
            raise SiftqualError(f"malformed {what} harness result: {line[:80]!r}")
        return int(f[1]), f[2], int(f[3]), f[4:]


class CampaignPlugin:
    """A block's campaign plugin; the defaults are those most blocks share."""

    #: The workload's frozen dataclass, every field with a default (a pan over a
    #: photograph, or a subclass with the block's own fields).
    Workload: ClassVar[type] = PanWorkload
    #: The block's own campaign options beyond the workload: name -> default.
    OPTIONS: ClassVar[Mapping[str, Any]] = {}
    #: The harness's core file (fault_injection/harness/*.core).
    HARNESS_CORE: ClassVar[str]
    #: Verilator flags of the harness build: no RTL assertion (an upset may break
    #: any; only a bound FSM checker makes a crash, REQ-FI-4), and SIFTQUAL_FI
    #: for the blocks that guard their own checks with it.
    VERILATOR_FLAGS: ClassVar[tuple[str, ...]] = ("--no-assert", "-DSIFTQUAL_FI")
    #: Verilator control lines beyond the sites' (ports the harness reads).
    EXTRA_VLT: ClassVar[str] = ""
    #: Suffixes of the files the golden run writes beside the golden file.
    GOLDEN_FILES: ClassVar[tuple[str, ...]] = ()
    #: The stored effect (its fields are the effects table's columns, in order),
    #: or None: the block's judgement is its outcome alone.
    EffectRow: ClassVar[type | None] = None
    #: The title of the printed effects table.
    EFFECTS_TITLE: ClassVar[str] = "effect"

    def __init__(self, block: Block) -> None:
        self.block = block

    # ---- workload and build ------------------------------------------------------

    def default_workload(self) -> Any:
        """The workload of a campaign that names none."""
        return self.Workload()

    def workload(self, given: Mapping[str, Any]) -> Any:
        """The workload with the fields ``given`` sets (None: the default's)."""
        names = {f.name for f in dataclasses.fields(self.Workload)}
        return dataclasses.replace(
            self.default_workload(),
            **{k: v for k, v in given.items() if k in names and v is not None},
        )

    def options(self, given: Mapping[str, Any]) -> dict[str, Any]:
        """:data:`OPTIONS` with the values ``given`` sets (None: the default)."""
        return {k: v if given.get(k) is None else given[k] for k, v in self.OPTIONS.items()}

    def check(self, workload: Any, options: Mapping[str, Any]) -> None:
        """Refuse options that contradict each other (a SiftqualError)."""

    def parameters(self, variant: str, workload: Any, options: Mapping[str, Any]) -> dict[str, int]:
        """The top's build parameters: the block's defaults, ``W`` and ``H`` from the
        workload's frame size where the top has them, and the variant's."""
        size = {"W": getattr(workload, "width", None), "H": getattr(workload, "height", None)}
        params = {
            k: v if size.get(k) is None else size[k] for k, v in self.block.parameters.items()
        }
        return {**params, **variant_parameters(variant)}

    def stimulus(self, workload: Any) -> Stimulus:
        """The harness stimulus of ``workload``."""
        raise NotImplementedError

    def maker_files(self) -> list[Path]:
        """The code a stimulus is made by (its digest names the cached file): the plugin,
        the pan and the harnesses' shared stimulus writer (dut/dv/cpp_harness.py)."""
        return [
            Path(inspect.getfile(type(self))).resolve(),
            Path(pan.__file__).resolve(),
            Path(cpp_harness.__file__).resolve(),
        ]

    def stimulus_file(self, workload: Any, root: Path | None = None) -> Path:
        """The workload's stimulus file, made once and cached (workload.py)."""
        root = root or pan.ROOT
        key = hashlib.sha1(repr(workload).encode()).hexdigest()[:12]
        h = hashlib.sha1()
        for f in self.maker_files():
            h.update(f.read_bytes())
        path = root / f"{self.block.name}-{key}-{h.hexdigest()[:8]}.bin"
        if not path.is_file():
            root.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(f".{os.getpid()}.tmp")  # concurrent makers never share it
            self.stimulus(workload).write(tmp)
            tmp.replace(path)
        return path

    def cflags(self, parameters: Mapping[str, int]) -> list[str]:
        """C++ defines of the harness build."""
        return []

    def check_stimulus(self) -> Stimulus:
        """A stimulus for the harness's site check (any replay will do)."""
        raise NotImplementedError

    # ---- the harness's files and lines -------------------------------------------

    def site_flag(self, site: Any) -> str:
        """The flag column of a site's line in the harness's sites file."""
        return "-"

    def golden_args(self, out: Path) -> list[str]:
        """What a golden run's command line adds after the checkpoint interval."""
        return []

    def read_golden(self, path: Path) -> Golden:
        """The golden file (and its companions) written to ``path``."""
        raise NotImplementedError

    def inject_args(self, work: Path) -> list[str]:
        """What an injection run's command line adds after the converge flag."""
        return []

    def parse(self, line: str, work: Path) -> Raw:
        """One result line of the harness (``R ...``), with any file it left in ``work``."""
        raise NotImplementedError

    # ---- judgement ----------------------------------------------------------------

    def judge(self, raw: Any, site: Any, golden: Any) -> tuple[Outcome, Any | None]:
        """The outcome class of ``raw`` (a fault at ``site``) and its stored effect."""
        raise NotImplementedError

    def summarise_effects(self, effects: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
        """The summary's ``<block name>`` key, from the stored effects."""
        return {}

    def format_effects(self, summary: Mapping[str, Any]) -> str:
        """That key as printed after the outcome table."""
        return ""

    def markdown_effects(self, label: str, summary: Mapping[str, Any]) -> list[str]:
        """That key's lines in campaign-report's Markdown (none by default)."""
        return []


@functools.cache
def plugin(name: str) -> CampaignPlugin:
    """The campaign plugin of the block called ``name``."""
    block = described.block(name)
    cls = getattr(block.plugin("campaign"), "Plugin", None)
    if not (isinstance(cls, type) and issubclass(cls, CampaignPlugin)):
        raise SiftqualError(
            f"block {name}: campaign plugin {block.plugins['campaign']} defines no Plugin"
            " (a subclass of siftqual.fault_injection.plugin.CampaignPlugin)"
        )
    return cls(block)


def choice(name: str) -> tuple[CampaignPlugin, str]:
    """The plugin and the site-path prefix of a ``--block`` choice ("" for all sites)."""
    choices = described.campaign_choices()
    if name not in choices:
        raise SiftqualError(f"unknown block {name!r} (choose from {', '.join(choices)})")
    block, prefix = choices[name]
    return plugin(block.name), prefix
