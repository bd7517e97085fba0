"""First-difference reports: which packet, byte and field, or which element, differs first.

A failing comparison of long streams is only useful when it names the first
difference; the packet and field naming is the model's
(``siftqual/model/tx_fields.first_difference``), this module adds the
caller's context (which image frame a packet belongs to) and the same for
arrays.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from siftqual.model.tx_fields import first_difference


def packets(
    expected: Sequence[bytes],
    actual: Sequence[bytes],
    context: Callable[[int], str] | None = None,
) -> str | None:
    """None when equal; else the first differing packet, byte and field, and its context.

    ``context(k)`` names packet ``k`` in the caller's terms (e.g. "image frame
    2, packet 1").
    """
    msg = first_difference(list(expected), list(actual))
    if msg is None:
        return None
    k = next(
        (i for i, (e, a) in enumerate(zip(expected, actual, strict=False)) if e != a),
        min(len(expected), len(actual)),
    )
    notes = []
    if context is not None and k < len(expected):
        notes.append(context(k))
    if k < len(expected) and k < len(actual):
        notes.append(f"lengths {len(actual[k])}/{len(expected[k])}")
    return msg + (f" ({'; '.join(notes)})" if notes else "")


def arrays(
    expected: np.ndarray, actual: np.ndarray, name: str = "array", around: int = 2
) -> str | None:
    """None when equal; else the first differing element with ``around`` neighbours."""
    e, a = np.asarray(expected), np.asarray(actual)
    if e.shape != a.shape:
        return f"{name}: shape {a.shape}, expected {e.shape}"
    bad = np.argwhere(e != a)
    if not len(bad):
        return None
    idx = tuple(int(i) for i in bad[0])
    flat = int(np.ravel_multi_index(idx, e.shape))
    lo, hi = max(0, flat - around), min(e.size, flat + around + 1)
    return (
        f"{name}{list(idx)}: got {a.flat[flat]}, expected {e.flat[flat]} "
        f"({len(bad)} of {e.size} differ; flat [{lo}:{hi}] got {a.ravel()[lo:hi].tolist()}, "
        f"expected {e.ravel()[lo:hi].tolist()})"
    )
