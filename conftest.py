"""Marks ``fast_rtl`` on the one small RTL build of ``make test-fast``
(siftqual/ground/test_tiers.py); a test marks ``sim`` itself."""

from __future__ import annotations

from pathlib import Path

import pytest

from siftqual.ground.test_tiers import FAST_RTL

ROOT = Path(__file__).resolve().parent


def _rel(item: pytest.Item) -> str:
    try:
        return Path(str(item.path)).resolve().relative_to(ROOT).as_posix()
    except ValueError:
        return str(item.path)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Mark ``fast_rtl`` from siftqual.ground.test_tiers."""
    for item in items:
        rel = _rel(item)
        if rel in FAST_RTL:
            item.add_marker(pytest.mark.fast_rtl)
