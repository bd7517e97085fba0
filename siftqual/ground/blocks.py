"""Block descriptions: one ``block.yaml`` beside each block's ``.core``, read here only.

A block of the design (``dut/<name>/``) is its RTL, its FuseSoC core file and
one description, ``dut/<name>/block.yaml``, that every layer reads instead of
a list of its own: the top and its core, the model stage it is checked
against, its build parameters and their defaults, its variants, its fault-site
class rules, the streams its scoreboard compares, its synthesis figures from
the paper, its testlist and testplan fragments, and the Python plugins that
the commands call for it (``campaign``, ``bench``, ``sim``).  ``siftqual
campaign --block``, ``siftqual synth --top``, ``siftqual sim``, ``siftqual
regress``, ``siftqual bench``, the report's scope and per-block sections, the
campaign cache keys and the package list all come from :func:`blocks`.

Folders named in the environment variable :data:`BLOCK_PATH_ENV` (separated
by ``os.pathsep``) are searched as well, after ``dut/``: each holds
``<name>/block.yaml`` and ``<name>/<name>.core`` like ``dut/``.  That is how a
test adds a toy block in a temporary tree without touching a shared file,
and how a user keeps a block of their own outside the checkout.

The schema (every key but ``name``, ``title``, ``core`` optional)::

    name: dog                      # the one name of the block in every layer
    title: the Gaussian and DoG pyramid
    core: siftqual:dog:pyramid     # its core; its default target names the top
    env_core: siftqual:dog:pyramid # the core its environment builds (default: core)
    model: siftqual.model.pyramid  # the model stage the RTL equals (a module)
    requirements: [DOG]            # SPEC requirement prefixes (REQ-DOG-n)
    parameters: {W: 2048, H: 1088} # build parameters of the top and their defaults
    variants: [base]               # build variants (siftqual/ground/variants.py)
    parts: {}                      # sub-blocks of its campaign: name -> site prefix
    fault_sites:                   # ordered class rules: [pattern, class, structure]
      - ["*", control, dog_control]
    scoreboard: [gauss, dog]       # the streams its scoreboard compares
    synthesis: {paper: {...}}      # the paper's figures for the synthesis report
    plugins: {campaign: MODULE, bench: MODULE, sim: MODULE}
    testlist: dv/testlist.yaml     # regression entries, included by the central testlist
    testplan: dv/testplan.yaml     # requirements, included by coverage/testplan.yaml
"""

from __future__ import annotations

import functools
import importlib
import re
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

import yaml

from siftqual.ground import sources
from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import BLOCK_PATH_ENV, REPO_ROOT, extra_block_roots

__all__ = ["BLOCK_PATH_ENV", "Block", "block", "blocks", "by_top", "campaign_choices"]
#: The file name of a description, beside the block's core file.
DESCRIPTION = "block.yaml"
#: Plugin kinds the commands know (a description naming another kind is refused).
PLUGIN_KINDS = ("campaign", "bench", "sim")
#: Site classes of the campaigns (dut/SPEC.md REQ-FI-1).
SITE_CLASSES = ("memory", "descriptor", "configuration", "control")

_NAME = re.compile(r"^[a-z][a-z0-9_]*$")
_KEYS = {
    "name",
    "title",
    "core",
    "env_core",
    "model",
    "requirements",
    "parameters",
    "variants",
    "parts",
    "fault_sites",
    "scoreboard",
    "synthesis",
    "plugins",
    "testlist",
    "testplan",
}


@dataclass(frozen=True)
class Block:
    """One block's description (see the module docstring for the keys)."""

    name: str
    title: str
    root: Path  #: the block's folder (dut/<name>/)
    core: str  #: vendor:library:name of its core file
    #: The core the block's environment builds: a testbench core when the block's
    #: inputs are another block's outputs (the keypoint core behind the pyramid).
    env_core: str | None = None
    model: str | None = None
    requirements: tuple[str, ...] = ()
    parameters: dict[str, int] = field(default_factory=dict)
    variants: tuple[str, ...] = ("base",)
    parts: dict[str, str] = field(default_factory=dict)
    fault_sites: tuple[tuple[str, str, str], ...] = ()
    scoreboard: tuple[str, ...] = ()
    synthesis: dict[str, Any] = field(default_factory=dict)
    plugins: dict[str, str] = field(default_factory=dict)
    testlist: Path | None = None
    testplan: Path | None = None

    @property
    def top(self) -> str:
        """The top module: the default target of the block's core file."""
        top = sources.cores().get(self.core)
        if top is None:
            raise SiftqualError(f"block {self.name}: no core {self.core!r} (block.yaml)")
        name = top.toplevel()
        if not name:
            raise SiftqualError(f"block {self.name}: core {self.core} names no toplevel")
        return name

    def plugin(self, kind: str) -> ModuleType:
        """The block's plugin module of ``kind`` (imported on first use)."""
        if kind not in self.plugins:
            raise SiftqualError(f"block {self.name} has no {kind} plugin (its block.yaml)")
        try:
            return importlib.import_module(self.plugins[kind])
        except ImportError as e:
            raise SiftqualError(
                f"block {self.name}: {kind} plugin {self.plugins[kind]}: {e}"
            ) from None


def block_roots() -> tuple[Path, ...]:
    """The folders searched for blocks: ``dut/``, then those of :data:`BLOCK_PATH_ENV`."""
    return (REPO_ROOT / "dut", *extra_block_roots())


def _tuple_of_str(v: Any, what: str, where: Path) -> tuple[str, ...]:
    if v is None:
        return ()
    if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
        raise SiftqualError(f"{where}: {what} must be a list of strings")
    return tuple(v)


def _mapping(v: Any, what: str, where: Path) -> dict:
    if v is None:
        return {}
    if not isinstance(v, dict):
        raise SiftqualError(f"{where}: {what} must be a mapping")
    return dict(v)


def _rules(v: Any, where: Path) -> tuple[tuple[str, str, str], ...]:
    out = []
    for r in v or ():
        if not (isinstance(r, list) and len(r) == 3 and all(isinstance(x, str) for x in r)):
            raise SiftqualError(f"{where}: fault_sites: each rule is [pattern, class, structure]")
        if r[1] not in SITE_CLASSES:
            raise SiftqualError(f"{where}: fault_sites: class {r[1]!r} not in {SITE_CLASSES}")
        out.append((r[0], r[1], r[2]))
    return tuple(out)


def parse(path: Path) -> Block:
    """One description file (errors name the file and the key)."""
    try:
        doc = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise SiftqualError(f"{path}: not a readable block description ({e})") from None
    if not isinstance(doc, dict):
        raise SiftqualError(f"{path}: a block description is a mapping")
    unknown = set(doc) - _KEYS
    if unknown:
        raise SiftqualError(f"{path}: unknown keys {sorted(unknown)}")
    name = doc.get("name")
    if not isinstance(name, str) or not _NAME.match(name) or name != path.parent.name:
        raise SiftqualError(f"{path}: name must be the folder's name, lower case ({name!r})")
    for key in ("title", "core"):
        if not isinstance(doc.get(key), str):
            raise SiftqualError(f"{path}: {key} is required (a string)")
    if not isinstance(doc.get("env_core", ""), str):
        raise SiftqualError(f"{path}: env_core is a core's name (a string)")
    params = _mapping(doc.get("parameters"), "parameters", path)
    if not all(isinstance(v, int) for v in params.values()):
        raise SiftqualError(f"{path}: parameters: every default is an integer")
    plugins = _mapping(doc.get("plugins"), "plugins", path)
    bad = set(plugins) - set(PLUGIN_KINDS)
    if bad:
        raise SiftqualError(f"{path}: plugins: unknown kinds {sorted(bad)} (of {PLUGIN_KINDS})")
    parts = _mapping(doc.get("parts"), "parts", path)

    def rel(key: str) -> Path | None:
        v = doc.get(key)
        if v is None:
            return None
        p = path.parent / str(v)
        if not p.is_file():
            raise SiftqualError(f"{path}: {key}: no file {p}")
        return p

    return Block(
        name=name,
        title=doc["title"],
        root=path.parent,
        core=doc["core"],
        env_core=doc.get("env_core"),
        model=doc.get("model"),
        requirements=_tuple_of_str(doc.get("requirements"), "requirements", path),
        parameters=params,
        variants=_tuple_of_str(doc.get("variants"), "variants", path) or ("base",),
        parts={str(k): str(v) for k, v in parts.items()},
        fault_sites=_rules(doc.get("fault_sites"), path),
        scoreboard=_tuple_of_str(doc.get("scoreboard"), "scoreboard", path),
        synthesis=_mapping(doc.get("synthesis"), "synthesis", path),
        plugins={str(k): str(v) for k, v in plugins.items()},
        testlist=rel("testlist"),
        testplan=rel("testplan"),
    )


@functools.cache
def _blocks(roots: tuple[Path, ...]) -> dict[str, Block]:
    out: dict[str, Block] = {}
    for root in roots:
        for path in sorted(root.glob(f"*/{DESCRIPTION}")):
            b = parse(path)
            if b.name in out:
                raise SiftqualError(f"{path}: block {b.name} is described twice")
            out[b.name] = b
    return out


def blocks() -> dict[str, Block]:
    """Every described block by name, ``dut/`` first, in name order within a root."""
    return _blocks(block_roots())


def block(name: str) -> Block:
    """The block called ``name`` (a one-line error naming the choices otherwise)."""
    bs = blocks()
    if name not in bs:
        raise SiftqualError(f"unknown block {name!r} (choose from {', '.join(bs)})")
    return bs[name]


def with_plugin(kind: str) -> dict[str, Block]:
    """The blocks that have a ``kind`` plugin, by name."""
    return {n: b for n, b in blocks().items() if kind in b.plugins}


def synth_tops() -> dict[str, str]:
    """Synthesis tops: top module -> core, one per block."""
    return {b.top: b.core for b in blocks().values()}


def by_top(top: str) -> Block:
    """The block whose top module is ``top``."""
    for b in blocks().values():
        if b.top == top:
            return b
    raise SiftqualError(f"no block has the top {top!r} (choose from {', '.join(synth_tops())})")


def campaign_choices() -> dict[str, tuple[Block, str]]:
    """``--block`` choices of a campaign: name -> (block, site-path prefix).  A block
    with a campaign plugin is a choice with prefix "" (all its sites); each of its
    ``parts`` is a choice with the part's prefix (the same build and workload)."""
    out: dict[str, tuple[Block, str]] = {}
    for b in with_plugin("campaign").values():
        out[b.name] = (b, "")
    for b in with_plugin("campaign").values():
        for part, prefix in b.parts.items():
            if part in out:
                raise SiftqualError(f"block {b.name}: part {part} is a campaign block too")
            out[part] = (b, prefix)
    return out
