"""Classification rules in their order (REQ-FI-4)."""

from __future__ import annotations

from siftqual.fault_injection.blocks.match import RawResult, classify
from siftqual.fault_injection.classify import hang_bound
from siftqual.ground.outcomes import Outcome
from siftqual.ground.regmap import REG

GOLDEN = [0] * 32
GOLDEN[REG["KP_IN"] // 4] = 700
GOLDEN[REG["SCRUB_PASSES"] // 4] = 12


def raw(status: str = "done", out_eq: bool = True, state_eq: bool = True, **regs: int) -> RawResult:
    r = list(GOLDEN)
    for name, v in regs.items():
        r[REG[name] // 4] = v
    return RawResult(1, status, 100, out_eq, r == GOLDEN, state_eq, False, tuple(r))


def test_rules_in_order() -> None:
    """Each rule of REQ-FI-4, and that the earlier rule wins (REQ-FI-4)."""
    assert classify(raw("crash:6"), GOLDEN) is Outcome.CRASH
    assert classify(raw("exit:1"), GOLDEN) is Outcome.CRASH
    assert classify(raw("hang", out_eq=False), GOLDEN) is Outcome.HANG
    assert (
        classify(raw(out_eq=False, ECC_UNCORRECTABLE=1), GOLDEN) is Outcome.DETECTED_UNCORRECTABLE
    )
    assert classify(raw(out_eq=False, ECC_CORRECTED=1), GOLDEN) is Outcome.SDC
    assert classify(raw(KP_IN=701), GOLDEN) is Outcome.SDC  # a status register is an output
    assert classify(raw(state_eq=False, ECC_CORRECTED=2), GOLDEN) is Outcome.DETECTED_CORRECTED
    assert classify(raw(state_eq=False, TMR_MISMATCH=1), GOLDEN) is Outcome.DETECTED_CORRECTED
    assert classify(raw(SCRUB_PASSES=11), GOLDEN) is Outcome.MASKED  # not an output
    assert classify(raw(state_eq=False), GOLDEN) is Outcome.LATENT


def test_a_struck_counter_is_not_a_correction() -> None:
    """A flip in ECC_CORRECTED's own flops is an SDC unless TMR repaired it (REQ-FI-4)."""
    assert classify(raw(state_eq=False, ECC_CORRECTED=64), GOLDEN, True) is Outcome.SDC
    assert classify(raw(state_eq=False, TMR_MISMATCH=1), GOLDEN, True) is Outcome.DETECTED_CORRECTED


def test_hang_bound() -> None:
    """1.5 x the golden cycles plus 10,000 (REQ-FI-4)."""
    assert hang_bound(100_000) == 160_000
