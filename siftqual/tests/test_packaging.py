"""The distribution's package list names every package folder of the repository.

pyproject.toml lists its packages by hand (setuptools' discovery does not follow
``package-dir``).  An editable install finds an unlisted package anyway, so the
gap shows only in a wheel; this test shows it at once.  REQ-SYS-2.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_every_package_folder_is_listed() -> None:
    """REQ-SYS-2: each folder with an __init__.py under a mapped top-level folder is a
    listed package, and each listed package is such a folder."""
    tool = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    folders: set[str] = set()
    for name, rel in tool["package-dir"].items():
        base = ROOT / rel
        for init in base.rglob("__init__.py"):
            parts = init.parent.relative_to(base).parts
            if ".venv" in parts or "build" in parts:
                continue
            folders.add(".".join([name, *parts]))
    listed = set(tool["packages"])
    assert not folders - listed, f"package folders not listed: {sorted(folders - listed)}"
    assert not listed - folders, f"listed packages without a folder: {sorted(listed - folders)}"
