"""Where the repository is: siftqual is installed editable and works on its own RTL."""

from __future__ import annotations

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
