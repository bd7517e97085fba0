"""Build-time variants of the matching core, in one place.

A variant is a set of ``match_top`` parameters.  ``base`` is the design as
the paper describes it (no parameters overridden); ``tmr`` triplicates every
control flop, ``ecc`` puts SECDED on every RAM, ``hardened`` does both.
Every builder (C++ harness, cocotb tests, fault-injection harness,
synthesis) takes its parameters from here, so a variant means the same RTL
everywhere.
"""

from __future__ import annotations

from siftqual.ground.errors import SiftqualError

VARIANTS: dict[str, dict[str, int]] = {
    "base": {},
    "tmr": {"Tmr": 1, "Ecc": 0},
    "ecc": {"Tmr": 0, "Ecc": 1},
    "hardened": {"Tmr": 1, "Ecc": 1},
}


def parameters(variant: str) -> dict[str, int]:
    """The ``match_top`` parameter overrides of ``variant``."""
    try:
        return dict(VARIANTS[variant])
    except KeyError:
        raise SiftqualError(
            f"unknown variant {variant!r} (choose from {', '.join(VARIANTS)})"
        ) from None
