"""Where the repository is: siftqual is installed editable and works on its own RTL."""

from __future__ import annotations

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]

#: Extra folders of blocks (``os.pathsep``-separated), searched after ``dut/`` by
#: the block descriptions (siftqual/ground/blocks.py) and the core files
#: (siftqual/ground/sources.py): a block kept outside the checkout, or a test's toy.
BLOCK_PATH_ENV = "SIFTQUAL_BLOCK_PATH"


def extra_block_roots() -> tuple[Path, ...]:
    """The folders of :data:`BLOCK_PATH_ENV`, in order."""
    import os

    return tuple(Path(p) for p in os.environ.get(BLOCK_PATH_ENV, "").split(os.pathsep) if p)
