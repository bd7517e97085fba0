"""The verdict rules: non-conformances, open items, and pass or fail.

A *non-conformance* is a failed test (regression or pytest), a failed
requirement, a failed qualify step, or a violated zero-claim: the hardened
variant's SDC or detected-uncorrectable one-sided 95 % upper bound at or
above :data:`ZERO_CLAIM_LIMIT`.  An *open item* is a requirement not covered,
a hole without waiver, a closure problem, an input not run, a campaign
without results, or a zero-claim not demonstrated.  The verdict is ``pass``
only when there is neither.  A requirement that passed with waivers, or
whose verification is waived, is neither: the waiver register says why.

Every rule is a pure function of the typed inputs (collect.py), so each can
be tested by itself; the sections only show what these return.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from siftqual.reports.inputs_campaigns import Campaign, Campaigns, Identity
from siftqual.reports.inputs_closure import Closure, Requirement
from siftqual.reports.inputs_runs import Junit, Regression, Step

#: The zero-claims of the hardened variant: one-sided 95 % upper bounds below this.
ZERO_CLAIM_LIMIT = 0.001
ZERO_CLAIM_CLASSES = ("sdc", "detected_uncorrectable")


@dataclass(frozen=True)
class Item:
    """A non-conformance or an open item."""

    kind: str
    what: str
    detail: str = ""

    def as_dict(self) -> dict[str, str]:
        return {"kind": self.kind, "what": self.what, "detail": self.detail}


# ---- non-conformances -------------------------------------------------------------------


def failed_tests(regressions: list[Regression], pytest: Junit | None) -> list[Item]:
    """Every regression run and pytest test that failed or errored."""
    out = [
        Item("test failed", f"{r.variant}: {x.id}", x.reproduce or x.message)
        for r in regressions
        for x in r.failed()
    ]
    if pytest is not None:
        out += [Item("test failed", f"pytest: {c.name}", c.message) for c in pytest.failed]
    return out


def failed_requirements(reqs: list[Requirement]) -> list[Item]:
    """Every requirement the closure failed, with the evidence that failed it."""
    return [
        Item("requirement failed", r.id, "; ".join(f"{t.id} ({t.status})" for t in r.tests))
        for r in reqs
        if r.status == "fail"
    ]


def _step_item(s: Step) -> Item:
    return Item("qualify step failed", s.step, f"exit {s.status}: {s.command}")


def failed_steps(steps: list[Step] | None) -> list[Item]:
    """Qualify steps that exited non-zero, but the closure step (open while holes
    remain, see :func:`closure_step_open`) and the report itself."""
    return [
        _step_item(s)
        for s in steps or []
        if s.failed and "report" not in s.step and "closure" not in s.step
    ]


def is_zero_claim_campaign(identity: Identity) -> bool:
    """A campaign the zero-claims apply to: hardened, single-bit upsets, only sites the
    variant protects (REQ-HARD-1..6 promise nothing for a double-bit upset in one SECDED
    word or for the unprotected datapath of REQ-HARD-2)."""
    prot = set(identity.protections)
    return (
        identity.variant == "hardened"
        and identity.model == "sbu"
        and bool(prot)
        and prot <= {"tmr", "ecc"}
    )


@dataclass(frozen=True)
class ZeroClaimCheck:
    """One zero-claim of one campaign."""

    campaign: str
    outcome: str
    count: int | None
    upper: float
    injections: int

    @property
    def ok(self) -> bool:
        return self.upper < ZERO_CLAIM_LIMIT

    @property
    def name(self) -> str:
        return f"{self.campaign}: {self.outcome} upper bound < {100 * ZERO_CLAIM_LIMIT:.1f} %"


def zero_claim_checks(campaigns: list[Campaign]) -> list[ZeroClaimCheck]:
    """The zero-claims of every campaign with results they apply to; a class the campaign
    does not record counts as an upper bound of 1 (not demonstrated is not a pass)."""
    out = []
    for c in campaigns:
        if c.statistics is None or not is_zero_claim_campaign(c.identity):
            continue
        for k in ZERO_CLAIM_CLASSES:
            z = c.zero_claims.get(k)
            count, upper = (z.count, z.one_sided_upper) if z else (None, 1.0)
            out.append(ZeroClaimCheck(c.label, k, count, upper, c.injections_done))
    return out


def violated_zero_claims(checks: list[ZeroClaimCheck]) -> list[Item]:
    """Each zero-claim whose upper bound is at or above the limit."""
    return [
        Item(
            "zero-claim violated",
            z.name,
            f"{z.count} events in {z.injections} injections, upper bound {100 * z.upper:.3f} %",
        )
        for z in checks
        if not z.ok
    ]


# ---- open items -------------------------------------------------------------------------


def inputs_not_run(missing: list[tuple[str, str]]) -> list[Item]:
    """Every expected input that is not there, with the command that makes it."""
    return [Item("input not run", what, command) for what, command in missing]


def closure_step_open(steps: list[Step] | None) -> list[Item]:
    """The closure step exits non-zero while holes remain: open, not non-conforming."""
    return [
        _step_item(s)
        for s in steps or []
        if s.failed and "report" not in s.step and "closure" in s.step
    ]


def requirements_not_covered(reqs: list[Requirement]) -> list[Item]:
    """Every requirement without complete evidence (and no waiver accepting the gap)."""
    return [
        Item("requirement not covered", r.id, r.title) for r in reqs if r.status == "not_covered"
    ]


def closure_problems(closure: Closure | None) -> list[Item]:
    """The closure's problems, but a hole without waiver (listed per hole instead)."""
    if closure is None:
        return []
    return [Item("closure problem", p) for p in closure.problems if "has no waiver" not in p]


def campaigns_without_results(campaigns: Campaigns | None) -> list[Item]:
    """Campaigns of campaigns.json that completed no injection."""
    return [
        Item("campaign without results", c.label, f"{c.injections_done} injections done")
        for c in (campaigns.campaigns if campaigns else [])
        if c.statistics is None
    ]


def zero_claims_not_demonstrated(campaigns: Campaigns | None) -> list[Item]:
    """Open when no campaign with results is one the zero-claims apply to."""
    if campaigns is None or not campaigns.campaigns:
        why = "no campaign"
    elif not zero_claim_checks(campaigns.campaigns):
        why = "no hardened campaign of single-bit upsets in protected sites"
    else:
        return []
    return [Item("zero-claim not demonstrated", "hardened SDC and uncorrectable upper bounds", why)]


def holes_without_waiver(closure: Closure | None) -> list[Item]:
    """Every hole of the closure that no waiver accepts."""
    if closure is None:
        return []
    return [Item(f"{h.kind} hole without waiver", h.what) for h in closure.holes if not h.waived]


# ---- the verdict ------------------------------------------------------------------------


def verdict(nonconformances: list[Item], open_items: list[Item]) -> str:
    """``pass`` only without non-conformance and without open item."""
    return "fail" if nonconformances or open_items else "pass"


@dataclass
class Assessment:
    """Everything the verdict rests on."""

    nonconformances: list[Item] = field(default_factory=list)
    open_items: list[Item] = field(default_factory=list)
    zero_claims: list[ZeroClaimCheck] = field(default_factory=list)

    @property
    def verdict(self) -> str:
        return verdict(self.nonconformances, self.open_items)


def assess(
    *,
    regressions: list[Regression],
    pytest: Junit | None,
    requirements: list[Requirement],
    closure: Closure | None,
    campaigns: Campaigns | None,
    steps: list[Step] | None,
    missing: list[tuple[str, str]],
) -> Assessment:
    """Apply every rule."""
    checks = zero_claim_checks(campaigns.campaigns) if campaigns else []
    return Assessment(
        nonconformances=[
            *failed_steps(steps),
            *failed_tests(regressions, pytest),
            *failed_requirements(requirements),
            *violated_zero_claims(checks),
        ],
        open_items=[
            *inputs_not_run(missing),
            *closure_step_open(steps),
            *requirements_not_covered(requirements),
            *closure_problems(closure),
            *campaigns_without_results(campaigns),
            *zero_claims_not_demonstrated(campaigns),
            *holes_without_waiver(closure),
        ],
        zero_claims=checks,
    )
