"""The verdict rules (reports/verdict.py), each with a case that fires it and one
that does not: the zero-claims of the hardened variant are REQ-HARD-1 and REQ-HARD-4
(no SDC, no uncorrectable error) with the statistics of REQ-FI-6."""

from __future__ import annotations

from pathlib import Path

from siftqual.reports import verdict as v
from siftqual.reports.inputs_campaigns import Campaign, Campaigns, Identity, ZeroClaim
from siftqual.reports.inputs_closure import Closure, Evidence, Hole, Requirement
from siftqual.reports.inputs_runs import Case, Junit, Regression, Run, Step

SBU = Identity("hardened", "1", "sbu", ["ecc", "tmr"], {})


def _reg(*status: str, results: bool = True) -> Regression:
    runs = [
        Run(f"engine.t{i}.s1", "engine", s, reproduce=f"repro {i}") for i, s in enumerate(status)
    ]
    junit = Junit([Case(f"regress.engine.t{i}", s) for i, s in enumerate(status)], 1.0)
    return Regression("base", Path("r"), results, results=runs if results else [], junit=junit)


def _camp(ident: Identity = SBU, upper: float = 0.0005, stats: bool = True) -> Campaign:
    zc = {k: ZeroClaim(0, upper) for k in v.ZERO_CLAIM_CLASSES}
    return Campaign(
        "hardened",
        "hardened.sqlite",
        ident,
        3000,
        3000,
        10,
        {} if stats else None,
        zero_claims=zc,
    )


def test_failed_tests() -> None:
    assert v.failed_tests([_reg("pass", "pass")], Junit([Case("a", "pass")], 0.0)) == []
    items = v.failed_tests([_reg("pass", "fail")], Junit([Case("a", "error")], 0.0))
    assert [(i.what, i.detail) for i in items] == [
        ("base: engine.t1.s1", "repro 1"),
        ("pytest: a", ""),
    ]
    # Without a summary's results, the junit.xml failures count.
    assert [i.what for i in v.failed_tests([_reg("fail", results=False)], None)] == [
        "base: regress.engine.t0"
    ]


def test_failed_requirements_and_not_covered() -> None:
    reqs = [
        Requirement("XREQ-A-1", "a", "pass"),
        Requirement("XREQ-A-2", "b", "fail", [Evidence("regress:x.y", "fail")]),
        Requirement("XREQ-A-3", "c", "not_covered"),
        Requirement("XREQ-A-4", "d", "pass_with_waivers", waiver="why"),
        Requirement("XREQ-A-5", "e", "waived", waiver="why"),
    ]
    assert [(i.what, i.detail) for i in v.failed_requirements(reqs)] == [
        ("XREQ-A-2", "regress:x.y (fail)")
    ]
    # Neither a pass with waivers nor a waived requirement is open.
    assert [i.what for i in v.requirements_not_covered(reqs)] == ["XREQ-A-3"]


def test_failed_steps_and_the_closure_step() -> None:
    steps = [
        Step("synthesis", "siftqual synth", 1.0, 0),
        Step("coverage closure", "siftqual coverage closure", 1.0, 1),
        Step("certification report", "siftqual report", 1.0, 1),
        Step("SEU campaign (base)", "siftqual campaign", 1.0, None),
    ]
    assert v.failed_steps(steps) == []
    assert [i.what for i in v.closure_step_open(steps)] == ["coverage closure"]
    steps.append(Step("regression", "siftqual regress", 2.0, 3))
    assert [(i.what, i.detail) for i in v.failed_steps(steps)] == [
        ("regression", "exit 3: siftqual regress")
    ]
    assert v.failed_steps(None) == [] and v.closure_step_open(None) == []


def test_zero_claims_are_those_of_single_upsets_in_protected_sites() -> None:
    """REQ-FI-6: a double-bit campaign or one over unprotected sites claims nothing."""
    assert v.is_zero_claim_campaign(SBU)
    for other in (
        Identity("hardened", "1", "mbu", ["ecc"], {}),
        Identity("hardened", "1", "sbu", [], {}),
        Identity("hardened", "1", "sbu", ["tmr", "none"], {}),
        Identity("base", "1", "sbu", ["ecc", "tmr"], {}),
    ):
        assert not v.is_zero_claim_campaign(other)


def test_zero_claim_violated_at_or_above_the_limit() -> None:
    ok = v.zero_claim_checks([_camp(upper=0.00099)])
    assert len(ok) == 2 and all(z.ok for z in ok)
    assert v.violated_zero_claims(ok) == []
    for upper in (v.ZERO_CLAIM_LIMIT, 0.0198):
        bad = v.violated_zero_claims(v.zero_claim_checks([_camp(upper=upper)]))
        assert [i.kind for i in bad] == ["zero-claim violated"] * 2
    # A class the campaign does not record is not demonstrated: bound 1, violated.
    c = _camp()
    c.zero_claims.pop("sdc")
    assert [i.what for i in v.violated_zero_claims(v.zero_claim_checks([c]))] == [
        "hardened: sdc upper bound < 0.1 %"
    ]
    # A base campaign's SDC is expected, not a violation.
    assert v.zero_claim_checks([_camp(Identity("base", "1", "sbu", [], {}), upper=0.5)]) == []


def test_zero_claims_not_demonstrated() -> None:
    assert v.zero_claims_not_demonstrated(Campaigns([_camp()])) == []
    assert v.zero_claims_not_demonstrated(None)[0].detail == "no campaign"
    assert v.zero_claims_not_demonstrated(Campaigns([]))[0].detail == "no campaign"
    mbu = _camp(Identity("hardened", "1", "mbu", ["ecc"], {}))
    assert "no hardened campaign" in v.zero_claims_not_demonstrated(Campaigns([mbu]))[0].detail
    # A campaign without results demonstrates nothing either, and is open itself.
    empty = Campaigns([_camp(stats=False)])
    assert v.zero_claims_not_demonstrated(empty)
    assert [i.kind for i in v.campaigns_without_results(empty)] == ["campaign without results"]
    assert v.campaigns_without_results(Campaigns([_camp()])) == []


def test_holes_and_closure_problems() -> None:
    closure = Closure(
        [],
        [Hole("code", "code:m:line:f:1:if", True, "why"), Hole("functional", "g.b", False)],
        False,
        ["XREQ-A-1: functional hole g.b has no waiver", "XREQ-B-1 is not in the testplan"],
        [],
    )
    assert [i.what for i in v.holes_without_waiver(closure)] == ["g.b"]
    # The hole is listed once, as a hole, not again as a problem.
    assert [i.what for i in v.closure_problems(closure)] == ["XREQ-B-1 is not in the testplan"]
    assert v.holes_without_waiver(None) == [] and v.closure_problems(None) == []
    clean = Closure([], [Hole("code", "x", True, "why")], True, [], [])
    assert v.holes_without_waiver(clean) == [] and v.closure_problems(clean) == []


def test_inputs_not_run_and_the_verdict() -> None:
    assert v.inputs_not_run([]) == []
    assert v.inputs_not_run([("synthesis", "siftqual synth")]) == [
        v.Item("input not run", "synthesis", "siftqual synth")
    ]
    item = v.Item("k", "w")
    assert v.verdict([], []) == "pass"
    assert v.verdict([item], []) == "fail"
    assert v.verdict([], [item]) == "fail"


def test_assess_passes_only_a_clean_set() -> None:
    clean = {
        "regressions": [_reg("pass")],
        "pytest": None,
        "requirements": [Requirement("XREQ-A-1", "a", "pass_with_waivers", waiver="why")],
        "closure": Closure([], [], True, [], []),
        "campaigns": Campaigns([_camp()]),
        "steps": [Step("synthesis", "s", 1.0, 0)],
        "missing": [],
    }
    a = v.assess(**clean)
    assert a.verdict == "pass" and len(a.zero_claims) == 2
    assert v.assess(**{**clean, "missing": [("x", "y")]}).verdict == "fail"
    assert v.assess(**{**clean, "regressions": [_reg("fail")]}).verdict == "fail"
    hot = Campaigns([_camp(upper=0.01)])
    assert v.assess(**{**clean, "campaigns": hot}).nonconformances[0].kind == "zero-claim violated"
