"""Marks the test tiers of siftqual/ground/test_tiers.py on every collected test:
``sim`` for the tests that build or run RTL, ``fast_rtl`` for the one small RTL
build of ``make test-fast``."""

from __future__ import annotations

from pathlib import Path

import pytest

from siftqual.ground.test_tiers import FAST_RTL, is_rtl_test

ROOT = Path(__file__).resolve().parent


def _rel(item: pytest.Item) -> str:
    try:
        return Path(str(item.path)).resolve().relative_to(ROOT).as_posix()
    except ValueError:
        return str(item.path)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Mark ``sim`` and ``fast_rtl`` from the lists of siftqual.ground.test_tiers."""
    for item in items:
        rel = _rel(item)
        if is_rtl_test(rel, item.name):
            item.add_marker(pytest.mark.sim)
        if rel in FAST_RTL:
            item.add_marker(pytest.mark.fast_rtl)
