"""Layer-by-layer comparison of the RTL pyramid with the model (REQ-DOG-1..5).

:func:`first_mismatch` names the first difference as a reader wants it:
the frame, the octave, the layer (``G[k][i]`` or ``D[k][i]``), the row, the
column and both values; or a frame that is missing, cut or extra; or a
value out of raster order.
"""

from __future__ import annotations

import numpy as np

from siftqual.dut.dog.dv.dog_harness import N_GAUSS, N_OCTAVES, Result
from siftqual.model.pyramid import Octave


def layer_names() -> list[tuple[str, int, int]]:
    """Every layer in SPEC order: ("gauss", k, i) for i = 0..5, then ("dog", k, i) for 0..4."""
    out: list[tuple[str, int, int]] = []
    for k in range(N_OCTAVES):
        out += [("gauss", k, i) for i in range(N_GAUSS)]
        out += [("dog", k, i) for i in range(N_GAUSS - 1)]
    return out


def rtl_layer(res: Result, frame: int, kind: str, k: int, i: int) -> np.ndarray | None:
    """Layer ``kind`` [k][i] of the RTL's ``frame``-th frame, (H_k, W_k); None if absent or cut."""
    stream = res.streams[(k, i if kind == "gauss" else i + 1)]
    if frame >= len(stream):
        return None
    f = stream[frame]
    hk, wk = res.height >> k, res.width >> k
    v = f.gauss if kind == "gauss" else f.dog
    if v is None or v.size != hk * wk:
        return None
    return v.reshape(hk, wk)


def first_mismatch(model: list[list[Octave]], res: Result) -> str | None:
    """None if every layer of every frame equals the model's; else the first difference."""
    if res.timed_out:
        return f"the harness hit its cycle limit at {res.total_cycles}"
    if res.order_errors:
        e = res.order_errors[0]
        return (
            f"octave {e.octave} layer {e.layer}: a value at row {e.row} col {e.col} in period "
            f"{e.period}, expected row {e.expected_row} col {e.expected_col}"
        )
    for (k, i), frames in sorted(res.streams.items()):
        if len(frames) != len(model):
            return f"G[{k}][{i}]: {len(frames)} frame(s) out, {len(model)} in"
    for n, octaves in enumerate(model):
        for kind, k, i in layer_names():
            want = (octaves[k].gauss if kind == "gauss" else octaves[k].dog)[i]
            tag = f"frame {n} {'G' if kind == 'gauss' else 'D'}[{k}][{i}]"
            got = rtl_layer(res, n, kind, k, i)
            if got is None:
                size = res.streams[(k, i if kind == "gauss" else i + 1)][n].gauss.size
                return f"{tag}: {size} of {want.size} values"
            bad = np.argwhere(got != want)
            if bad.size:
                y, x = (int(v) for v in bad[0])
                return (
                    f"{tag} row {y} col {x}: RTL {int(got[y, x])}, model {int(want[y, x])} "
                    f"({len(bad)} values differ)"
                )
    return None
