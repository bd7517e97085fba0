"""The distribution's package list is found on disk (setup.py), blocks included.

setuptools' discovery does not follow ``package-dir``; setup.py walks the mapped
folders instead, so a new block's packages need no edit of a shared list.  An
editable install finds an unpackaged folder anyway, so a gap would show only in
a wheel; these tests show it at once.  REQ-SYS-2.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

from siftqual.ground import blocks

ROOT = Path(__file__).resolve().parents[2]


def _setup() -> ModuleType:
    spec = importlib.util.spec_from_file_location("siftqual_setup", ROOT / "setup.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # its setup() call is guarded by __main__
    return mod


def test_every_package_folder_is_packaged() -> None:
    """REQ-SYS-2: each folder with an __init__.py under a mapped top-level folder is a
    package of the distribution, build outputs excepted."""
    setup = _setup()
    found = set(setup.packages())
    for name, rel in setup.package_dirs().items():
        for init in (ROOT / rel).rglob("__init__.py"):
            parts = init.parent.relative_to(ROOT / rel).parts
            if "build" in parts or ".venv" in parts:
                continue
            assert ".".join([name, *parts]) in found, init
    assert {"siftqual.model", "siftqual.fault_injection", "siftqual.dut.dog.dv"} <= found


def test_every_block_is_packaged_with_its_data() -> None:
    """REQ-SYS-2: each described block's folder is a package and carries its
    description, core and fragments as package data."""
    setup = _setup()
    data = setup.block_data()
    for name, b in blocks.blocks().items():
        if b.root.parent != ROOT / "dut":
            continue
        assert f"siftqual.dut.{name}" in setup.packages(), name
        assert "block.yaml" in data[f"siftqual.dut.{name}"], name
