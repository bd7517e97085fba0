"""The distribution's packages and block data, found on disk (pyproject.toml has the rest).

Every folder with an ``__init__.py`` under a folder that ``package-dir`` maps is
a package, so a new block (``dut/<name>/`` with its ``dv/``) is packaged with no
edit of a shared list; each block's description, core file, RTL and testlist and
testplan fragments go with it as package data.  setuptools' own discovery does
not follow ``package-dir``, hence this file.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from setuptools import setup

ROOT = Path(__file__).resolve().parent
#: Folders never packaged (build outputs, virtualenvs, caches).
SKIP = {"build", ".venv", "__pycache__"}
#: Data files of the packages that are not blocks.
PACKAGE_DATA = {
    "siftqual.ground": ["objcache.sh"],
    "siftqual.uvm_env.regress": ["testlist.yaml"],
    "siftqual.uvm_env.fastpath": ["sv/*.sv", "sv/*.vlt", "c/*.cpp", "README.md"],
    "siftqual.reports": ["templates/*.j2"],
}
#: A block folder's data files (dut/<name>/).
BLOCK_DATA = ["block.yaml", "*.core", "README.md", "rtl/*", "dv/*.yaml", "dv/*.core"]


def package_dirs() -> dict[str, str]:
    """``package-dir`` of pyproject.toml: package name -> folder."""
    tool = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    return tool["package-dir"]


def packages() -> list[str]:
    """Every package folder under the mapped folders, sorted."""
    out: set[str] = set()
    for name, rel in package_dirs().items():
        base = ROOT / rel
        for init in base.rglob("__init__.py"):
            parts = init.parent.relative_to(base).parts
            if SKIP.isdisjoint(parts):
                out.add(".".join([name, *parts]))
    return sorted(out)


def block_data() -> dict[str, list[str]]:
    """Package data of each block folder (one with a block.yaml) under dut/."""
    return {
        f"siftqual.dut.{d.parent.name}": BLOCK_DATA
        for d in sorted((ROOT / "dut").glob("*/block.yaml"))
        if (d.parent / "__init__.py").is_file()
    }


if __name__ == "__main__":
    setup(packages=packages(), package_data={**PACKAGE_DATA, **block_data()})
