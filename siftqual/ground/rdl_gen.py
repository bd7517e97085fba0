"""Writes and checks the files generated from dut/regs/*.rdl (dut/regs/README.md).

``python -m siftqual.ground.rdl_gen --write`` (``make regs``) rewrites the
stale ones; ``--check`` lists them and fails; siftqual/tests/test_regmap.py
runs the same check.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from siftqual.ground import rdl, rdl_md, rdl_py, rdl_sv
from siftqual.ground.paths import REPO_ROOT


def generated(blocks: tuple[rdl.Block, ...] | None = None) -> dict[Path, str]:
    """Every generated file (path under the repository -> text), SPEC.md included."""
    blocks = blocks if blocks is not None else rdl.load()
    match = rdl.block(blocks, rdl.MATCH_BLOCK)
    # The pipeline top decodes every other window in RTL (siftqual_top_regs.sv).
    windows = {
        REPO_ROOT / f"dut/top/rtl/{b.name}_reg_pkg.sv": rdl_sv.package(b, f"{b.name}_reg_pkg")
        for b in blocks
        if b.rtl and b.regs and b.name != rdl.MATCH_BLOCK
    }
    return {
        REPO_ROOT / "dut/match/rtl/match_reg_pkg.sv": rdl_sv.package(match),
        **windows,
        REPO_ROOT / "siftqual/ground/regmap.py": rdl_py.module(blocks),
        REPO_ROOT / "dut/regs/siftqual_regs.md": rdl_md.address_map(blocks),
        rdl.SPEC: rdl_md.spec(rdl.SPEC.read_text(), blocks),
    }


def drift(files: dict[Path, str] | None = None) -> list[Path]:
    """Generated files whose checked-in text differs from a fresh generation."""
    files = files if files is not None else generated()
    return [p for p, text in files.items() if not p.exists() or p.read_text() != text]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m siftqual.ground.rdl_gen", description=__doc__)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="fail if a generated file drifted")
    mode.add_argument("--write", action="store_true", help="rewrite the generated files")
    args = ap.parse_args(argv)
    files = generated()
    stale = drift(files)
    if args.write:
        for p in stale:
            p.write_text(files[p])
            print(f"wrote {p.relative_to(REPO_ROOT)}")
        return 0
    for p in stale:
        print(f"{p.relative_to(REPO_ROOT)} differs from dut/regs/*.rdl: run make regs")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
