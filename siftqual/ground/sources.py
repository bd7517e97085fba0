"""Source manifests: one FuseSoC CAPI2 ``.core`` file per block, read here only.

Every build (cocotb tests, the C++ harnesses, the fast transport, the
fault-injection harness), every lint, the synthesis and the report take
their file lists from :func:`sources`, so a block's files are written down
once, in its core file, with the cores it depends on.

The reader takes the part of CAPI2 this project writes (``name``,
``filesets`` with ``files``, ``file_type`` and ``depend``, ``targets`` with
``filesets`` and ``toplevel``); the same files are valid input for FuseSoC
itself (``fusesoc --cores-root dut core list`` lists them).  A dependency
names a core by ``vendor:library:name``, with or without a version (any
version matches); its ``default`` target is taken.
Files come out dependencies first, each once, in the order written.
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from siftqual.ground.errors import SiftqualError
from siftqual.ground.paths import REPO_ROOT, extra_block_roots

#: Where core files live (searched recursively; build outputs are skipped).
CORE_ROOTS = ("dut", "uvm_env", "fault_injection", "coverage")

#: File types that are HDL (compiled by Verilator and Yosys).
HDL_TYPES = frozenset({"systemVerilogSource", "verilogSource", "vlt"})


@dataclass(frozen=True)
class SourceFile:
    """One file of a fileset."""

    path: Path
    file_type: str
    is_include_file: bool = False


@dataclass(frozen=True)
class Core:
    """One parsed ``.core`` file."""

    name: str  # vendor:library:name (the version is dropped)
    root: Path
    filesets: dict[str, tuple[tuple[SourceFile, ...], tuple[str, ...]]]
    targets: dict[str, tuple[tuple[str, ...], str | None]] = field(default_factory=dict)

    def toplevel(self, target: str = "default") -> str | None:
        return self._target(target)[1]

    def _target(self, target: str) -> tuple[tuple[str, ...], str | None]:
        try:
            return self.targets[target]
        except KeyError:
            raise SiftqualError(f"core {self.name} has no target {target!r}") from None


def _parse(path: Path) -> Core:
    text = path.read_text()
    if not text.startswith("CAPI=2:"):
        raise SiftqualError(f"{path}: not a CAPI2 core file (first line must be 'CAPI=2:')")
    doc = yaml.safe_load(text[len("CAPI=2:") :]) or {}
    name = str(doc.get("name", ""))
    if name.count(":") != 3:
        raise SiftqualError(f"{path}: name must be vendor:library:name:version, got {name!r}")
    filesets: dict[str, tuple[tuple[SourceFile, ...], tuple[str, ...]]] = {}
    for fs_name, fs in (doc.get("filesets") or {}).items():
        default_type = fs.get("file_type", "user")
        files: list[SourceFile] = []
        for entry in fs.get("files") or []:
            if isinstance(entry, dict):
                ((rel, attrs),) = entry.items()
            else:
                rel, attrs = entry, {}
            attrs = attrs or {}
            p = path.parent / rel
            if not p.is_file():
                raise SiftqualError(f"{path}: fileset {fs_name} names a missing file {rel}")
            files.append(
                SourceFile(
                    p, attrs.get("file_type", default_type), bool(attrs.get("is_include_file"))
                )
            )
        filesets[fs_name] = (tuple(files), tuple(fs.get("depend") or ()))
    targets = {
        t: (tuple(spec.get("filesets") or ()), spec.get("toplevel"))
        for t, spec in (doc.get("targets") or {}).items()
    }
    return Core(name.rsplit(":", 1)[0], path.parent, filesets, targets)


def cores(root: Path = REPO_ROOT) -> dict[str, Core]:
    """Every core of the repository by name, and those of the extra block folders
    (siftqual.ground.paths.BLOCK_PATH_ENV)."""
    return _cores(root, extra_block_roots())


@functools.cache
def _cores(root: Path, extra: tuple[Path, ...]) -> dict[str, Core]:
    found: dict[str, Core] = {}
    for base in (*(root / top for top in CORE_ROOTS), *extra):
        for path in sorted(base.rglob("*.core")):
            if "build" in path.relative_to(base).parts:
                continue
            core = _parse(path)
            if core.name in found:
                raise SiftqualError(f"core {core.name} is defined twice ({path})")
            found[core.name] = core
    return found


def _split(ref: str) -> tuple[str, str]:
    """``vendor:lib:name[:version]`` -> (core name, its default target)."""
    parts = ref.split(":")
    if len(parts) not in (3, 4) or not all(parts):
        raise SiftqualError(f"bad core reference {ref!r} (vendor:library:name[:version])")
    return ":".join(parts[:3]), "default"


def files(ref: str, types: Iterable[str] | None = None) -> list[SourceFile]:
    """Every file of core ``ref`` (and its dependencies), dependencies first."""
    wanted = None if types is None else frozenset(types)
    out: list[SourceFile] = []
    seen_files: set[Path] = set()
    visiting: list[str] = []
    done: set[str] = set()

    def visit(r: str) -> None:
        name, target = _split(r)
        key = f"{name}:{target}"
        if key in done:
            return
        if key in visiting:
            raise SiftqualError(f"core dependency cycle: {' -> '.join([*visiting, key])}")
        try:
            core = cores()[name]
        except KeyError:
            raise SiftqualError(f"unknown core {name!r} (known: {', '.join(cores())})") from None
        visiting.append(key)
        for fs_name in core._target(target)[0]:
            fs_files, deps = core.filesets[fs_name]
            for dep in deps:
                visit(dep)
            for f in fs_files:
                if f.path not in seen_files and (wanted is None or f.file_type in wanted):
                    seen_files.add(f.path)
                    out.append(f)
        visiting.pop()
        done.add(key)

    visit(ref)
    return out


def sources(ref: str) -> list[Path]:
    """The HDL files of ``ref`` in compile order (packages before their users)."""
    return [f.path for f in files(ref, HDL_TYPES)]


def cpp_sources(ref: str) -> list[Path]:
    """The C++ files of ``ref`` to compile (include files excluded)."""
    return [f.path for f in files(ref, {"cppSource", "cSource"}) if not f.is_include_file]


def include_dirs(ref: str) -> list[Path]:
    """Folders of the include files of ``ref``, for ``-I``."""
    dirs: list[Path] = []
    for f in files(ref):
        if f.is_include_file and f.path.parent not in dirs:
            dirs.append(f.path.parent)
    return dirs


def digest(ref: str) -> str:
    """SHA-256 over the names and contents of every file of ``ref``: a build-cache key."""
    h = hashlib.sha256()
    for f in files(ref):
        h.update(f.path.name.encode() + b"\0" + f.path.read_bytes())
    return h.hexdigest()


#: The matching core: every synthesizable file behind ``match_top``.
MATCH_TOP = "siftqual:match:top"
