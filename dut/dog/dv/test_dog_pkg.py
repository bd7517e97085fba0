"""dog_pkg.sv carries the model's kernels and shifts, so the fact lives in one place.

REQ-DOG-1..4: the SystemVerilog package is parsed as text and every
constant the RTL takes from it is compared with ``siftqual/model/constants.py``
(which test_spec_tables.py compares with the SPEC's table): the octave and
layer counts, the value widths, the tap width, each kernel's radius and its
half kernel (centre tap first, the unused high taps zero), the two final
shifts.  The model's pyramid (``build_pyramid``) uses the same constants.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from siftqual.model import constants

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

PKG = Path(__file__).resolve().parents[1] / "rtl" / "dog_pkg.sv"


def _text() -> str:
    """The package without its comments."""
    return re.sub(r"//[^\n]*", "", PKG.read_text())


def _ints(text: str) -> dict[str, int]:
    return {
        m[1]: int(m[2])
        for m in re.finditer(r"localparam\s+int\s+unsigned\s+(\w+)\s*=\s*(\d+)\s*;", text)
    }


def _vector(body: str) -> tuple[int, list[int]]:
    """``{10'd0, ..., 10'd472}`` -> (tap width, taps centre first)."""
    lits = re.findall(r"(\d+)'d(\d+)", body)
    widths = {int(w) for w, _ in lits}
    assert len(widths) == 1, f"taps of mixed widths {widths}: {body}"
    return widths.pop(), [int(v) for _, v in reversed(lits)]  # tap 0 is the low bits


def _kernels(text: str) -> tuple[list[int], dict[int, list[int]], int]:
    """KInit, KLayer[1..5] (half kernels, centre first) and the width of their taps."""
    m = re.search(r"KInit\s*=\s*(\{[^;]*\})\s*;", text)
    assert m, "no KInit in dog_pkg.sv"
    w_init, k_init = _vector(m[1])
    m = re.search(r"KLayer\s*\[\s*1\s*:\s*5\s*\]\s*=\s*'\{(.*?)\}\s*;", text, re.S)
    assert m, "no KLayer[1:5] in dog_pkg.sv"
    bodies = re.findall(r"\{[^{}]*\}", m[1])
    assert len(bodies) == 5, f"KLayer has {len(bodies)} kernels"
    layer = {}
    for i, body in enumerate(bodies, start=1):  # '{...} fills [1:5] from the left
        w, layer[i] = _vector(body)
        assert w == w_init, f"KLayer[{i}] taps are {w} bits, KInit's {w_init}"
    return k_init, layer, w_init


def _full(half: list[int], r: int) -> tuple[int, ...]:
    """The symmetric kernel of radius ``r`` from its half; the taps beyond ``r`` must be 0."""
    assert all(t == 0 for t in half[r + 1 :]), f"taps beyond radius {r}: {half}"
    return (*reversed(half[1 : r + 1]), *half[: r + 1])


def test_counts_and_widths() -> None:
    """REQ-DOG-1, REQ-DOG-2, REQ-DOG-3: octaves, layers, U8.4 and DoG widths, 10-bit taps."""
    p = _ints(_text())
    assert p["NOct"] == constants.N_OCTAVES
    assert p["NGauss"] == constants.N_GAUSS
    assert p["NDog"] == constants.N_DOG
    assert p["GW"] == 8 + constants.FRAC_BITS  # U8.4 (REQ-DOG-2)
    assert p["DW"] == p["GW"] + 1  # signed difference of two GW-bit values
    assert p["TapW"] == constants.KERNEL_SUM_BITS  # taps sum to 2^10 (REQ-DOG-3)
    assert p["MaxR"] == max(len(k) // 2 for k in (constants.K_INIT, *constants.K_LAYER.values()))


def test_kernels_equal_the_model() -> None:
    """REQ-DOG-3: each kernel's radius and taps in dog_pkg.sv are the model's K_INIT, K_LAYER."""
    text = _text()
    p = _ints(text)
    k_init, k_layer, tap_w = _kernels(text)
    assert tap_w == p["TapW"]
    assert p["RInit"] == len(constants.K_INIT) // 2
    assert _full(k_init, p["RInit"]) == constants.K_INIT
    m = re.search(r"RLayer\s*\[\s*1\s*:\s*5\s*\]\s*=\s*'\{([^}]*)\}", text)
    assert m, "no RLayer[1:5] in dog_pkg.sv"
    radii = [int(v) for v in m[1].split(",")]
    assert sorted(k_layer) == sorted(constants.K_LAYER) == [1, 2, 3, 4, 5]
    for i, taps in constants.K_LAYER.items():
        assert radii[i - 1] == len(taps) // 2, f"RLayer[{i}]"
        assert _full(k_layer[i], radii[i - 1]) == taps, f"KLayer[{i}]"
        assert len(k_layer[i]) == p["MaxR"] + 1


def test_shifts_equal_the_model() -> None:
    """REQ-DOG-4: 8-bit input to U8.4 shifts by 20 - 4, U8.4 to U8.4 by 20."""
    p = _ints(_text())
    assert p["ShiftInit"] == 2 * constants.KERNEL_SUM_BITS - constants.FRAC_BITS
    assert p["ShiftLayer"] == 2 * constants.KERNEL_SUM_BITS


def test_parser_sees_a_changed_tap() -> None:
    """REQ-DOG-3: the comparison can fail: one tap of KLayer[3] changed in a copy is seen."""
    text = _text().replace("10'd87, 10'd240, 10'd334", "10'd87, 10'd241, 10'd334")
    assert text != _text()
    _, k_layer, _ = _kernels(text)
    assert _full(k_layer[3], 4) != constants.K_LAYER[3]
