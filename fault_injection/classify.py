"""Outcome of one injection against the golden run (REQ-FI-4).

The harness reports, per fault, how the run ended (done, hang, crash), whether
the output byte stream and the register dump equal the golden run's, and
whether the final state does.  The decision, first rule that applies:

1. ``crash``: the child process died (a fatal assertion of
   fault_injection/harness/fi_checks.sv, or a signal).
2. ``hang``: no completion within the bound (``hang_factor`` x the golden
   run's cycles + ``HANG_SLACK``).
3. ``detected_uncorrectable``: ECC_UNCORRECTABLE rose over the golden run's
   (REQ-HARD: the design flagged what it could not repair), whatever the
   outputs.
4. ``sdc``: an output differs, on the wire or in a status register other
   than the detection counters, and nothing was flagged uncorrectable.
5. ``detected_corrected``: outputs right and ECC_CORRECTED or TMR_MISMATCH
   rose (the design saw and repaired the upset).  A flip in a correction
   counter's own flops is the exception: its rise is the upset, so unless
   TMR repaired it, it is an SDC of that status register.
6. ``masked``: outputs right and the final state equals the golden state.
7. ``latent``: outputs right, state different at the end.

The detection counters are not outputs for rule 4 (they differ by design
when something was corrected), and SCRUB_PASSES is a function of the idle
cycles, which a fault may shift without any output being wrong.
"""

from __future__ import annotations

from siftqual.fault_injection.simulator import RawResult
from siftqual.ground.outcomes import Outcome
from siftqual.ground.regmap import HARDENED_REGS, REG

#: Slack over the golden run's cycles before a run counts as hung.
HANG_SLACK = 10_000
#: Default hang bound factor: a run that takes 1.5 x the golden cycles is hung.
HANG_FACTOR = 1.5

_IDX = {name: addr // 4 for name, addr in REG.items()}
#: The REQ-HARD-7 counters (the model's, and the scrubber's sweeps).
DETECTION_REGS = (*HARDENED_REGS.values(), "SCRUB_PASSES")
_NOT_OUTPUT = {_IDX[n] for n in DETECTION_REGS if n in _IDX}


def hang_bound(golden_cycles: int, factor: float = HANG_FACTOR) -> int:
    """Cycles after which an injection run counts as hung."""
    return int(golden_cycles * factor) + HANG_SLACK


def _reg(regs: tuple[int, ...] | list[int], name: str) -> int:
    i = _IDX.get(name)
    return regs[i] if i is not None and i < len(regs) else 0


def outputs_equal(raw: RawResult, golden_regs: list[int]) -> bool:
    """Wire bytes and every output register equal the golden run's."""
    if not raw.out_eq:
        return False
    if len(raw.registers) != len(golden_regs):
        return False
    pairs = enumerate(zip(raw.registers, golden_regs, strict=True))
    return all(a == b for i, (a, b) in pairs if i not in _NOT_OUTPUT)


def classify(raw: RawResult, golden_regs: list[int], struck_counter: bool = False) -> Outcome:
    """The outcome class of ``raw``.

    ``struck_counter``: the fault hit a correction counter's own flops.  A
    rise of that counter is then the upset itself, not a correction, so the
    counter is an output like any status register: only TMR_MISMATCH (the
    copies outvoted and repaired) makes it detected and corrected.
    """
    if raw.status.startswith(("crash", "exit")):
        return Outcome.CRASH
    if raw.status == "hang":
        return Outcome.HANG
    regs = raw.registers
    if _reg(regs, "ECC_UNCORRECTABLE") > _reg(golden_regs, "ECC_UNCORRECTABLE"):
        return Outcome.DETECTED_UNCORRECTABLE
    tmr_fixed = _reg(regs, "TMR_MISMATCH") > _reg(golden_regs, "TMR_MISMATCH")
    ecc_fixed = _reg(regs, "ECC_CORRECTED") > _reg(golden_regs, "ECC_CORRECTED")
    if (
        struck_counter
        and not tmr_fixed
        and (ecc_fixed or _reg(regs, "TMR_MISMATCH") != _reg(golden_regs, "TMR_MISMATCH"))
    ):
        return Outcome.SDC
    if not outputs_equal(raw, golden_regs):
        return Outcome.SDC
    if tmr_fixed or ecc_fixed:
        return Outcome.DETECTED_CORRECTED
    if raw.state_eq:
        return Outcome.MASKED
    return Outcome.LATENT
