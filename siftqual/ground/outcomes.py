"""The outcome classes of one SEU injection, and which of them are failures.

Every injection of a campaign ends in exactly one :class:`Outcome`, decided
by comparing the faulty run with the fault-free (golden) run.  The
campaign statistics (fault_injection/stats.py) count these classes; the
architectural vulnerability factor counts only the classes in
:data:`FAILURES`.  The vocabulary lives in the ground layer because the
functional covergroups (dut/dv/fcov.py) bin campaign rows by it too, and the
DV library sits below fault_injection.
"""

from __future__ import annotations

from enum import StrEnum

from siftqual.ground.errors import SiftqualError


class Outcome(StrEnum):
    """What one injected upset did to the run, judged against the golden run.

    Each member's ``__doc__`` is its one-line definition.
    """

    def __new__(cls, value: str, doc: str) -> Outcome:
        """A member whose value is ``value`` and whose docstring is ``doc``."""
        member = str.__new__(cls, value)
        member._value_ = value
        member.__doc__ = doc
        return member

    MASKED = "masked", "Outputs and final state equal the golden run."
    LATENT = "latent", "Outputs are right, but the state differs from the golden run at the end."
    SDC = "sdc", "Outputs differ from the golden run and nothing was flagged (silent corruption)."
    DETECTED_CORRECTED = (
        "detected_corrected",
        "The design's ECC/TMR counters show a correction and the outputs are right.",
    )
    DETECTED_UNCORRECTABLE = (
        "detected_uncorrectable",
        "The design flagged an uncorrectable error.",
    )
    HANG = "hang", "No completion within the stated bound over the golden run's duration."
    CRASH = "crash", "The simulation stopped abnormally (fatal assertion or signal)."


FAILURES: frozenset[Outcome] = frozenset(
    {Outcome.SDC, Outcome.DETECTED_UNCORRECTABLE, Outcome.HANG, Outcome.CRASH}
)
"""The outcomes that count as a failure of the design for AVF and FIT.

A failure is an upset after which the system did not deliver a right result
on time: silent data corruption, a flagged but uncorrectable error, a hang
or a crash.  ``masked``, ``latent`` and ``detected_corrected`` are not
failures: the outputs were right.  A latent upset may still fail later (a
second upset, or a read of the corrupted state after the workload ended);
the campaign's workload length bounds what it can see, and the README says
so.
"""


def parse_outcome(value: str | Outcome) -> Outcome:
    """``value`` as an :class:`Outcome`; a :class:`SiftqualError` names an unknown one."""
    try:
        return Outcome(value)
    except ValueError:
        known = ", ".join(o.value for o in Outcome)
        raise SiftqualError(f"unknown outcome {value!r} (known: {known})") from None
