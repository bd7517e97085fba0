"""Statistics of SEU fault-injection campaigns against known values."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.stats import binom, binomtest

from siftqual.fault_injection.orbits import (
    GEO,
    GEO_CREME96,
    LEO,
    ORBITS,
    orbit,
)
from siftqual.fault_injection.stats import (
    OVERALL,
    Rate,
    avf_by_structure,
    clopper_pearson,
    design_fit,
    fit_per_bit,
    margin_of_error,
    mtbf_hours,
    one_sided_upper,
    outcome_table,
    rate,
    sample_size,
    summary,
    upper_bound_zero,
    wilson,
)
from siftqual.ground.errors import SiftqualError
from siftqual.ground.outcomes import FAILURES, Outcome, parse_outcome

# -- outcome classes ----------------------------------------------------------


def test_outcome_classes_are_exactly_the_seven():
    """The classes and their string values are fixed; each has a one-line docstring."""
    assert [o.value for o in Outcome] == [
        "masked",
        "latent",
        "sdc",
        "detected_corrected",
        "detected_uncorrectable",
        "hang",
        "crash",
    ]
    for o in Outcome:
        assert isinstance(o, str) and o == o.value
        assert o.__doc__ and "\n" not in o.__doc__ and o.__doc__.endswith(".")
    assert len({o.__doc__ for o in Outcome}) == len(Outcome)


def test_failures_are_sdc_uncorrectable_hang_crash():
    """Latent and corrected upsets are not failures."""
    assert {Outcome.SDC, Outcome.DETECTED_UNCORRECTABLE, Outcome.HANG, Outcome.CRASH} == FAILURES
    assert Outcome.LATENT not in FAILURES and Outcome.DETECTED_CORRECTED not in FAILURES


def test_parse_outcome():
    """Strings parse; an unknown class is a user error naming it."""
    assert parse_outcome("hang") is Outcome.HANG
    assert parse_outcome(Outcome.SDC) is Outcome.SDC
    with pytest.raises(SiftqualError, match="'timeout'"):
        parse_outcome("timeout")


# -- sample size ----------------------------------------------------------------


def test_sample_size_95_percent_1_percent():
    """Leveugle et al.: 95 % / +-1 % needs about 9,604 injections for a large N."""
    assert sample_size(None, 0.01, 0.95) == 9604
    assert sample_size(10**9, 0.01, 0.95) == 9604
    assert sample_size(10**6, 0.01, 0.95) == 9513  # 1e6 / (1 + 1e-4 (1e6-1) / (1.96^2 / 4))


def test_sample_size_99_percent_infinite():
    """99 % / +-1 %: t^2 p(1-p) / e^2 = 16,587.2, rounded up to 16,588."""
    t = 2.5758293035489004
    assert t * t * 0.25 / 1e-4 == pytest.approx(16587.24, abs=0.01)
    assert sample_size(None, 0.01, 0.99) == 16588


def test_sample_size_small_population():
    """A small N needs at most N; N = 100 at 95 % / 1 % needs 99."""
    assert sample_size(100, 0.01, 0.95) == 99
    assert sample_size(1, 0.01, 0.95) == 1
    for n_pop in (2, 10, 500, 5000):
        assert sample_size(n_pop, 0.05, 0.95) <= n_pop


def test_sample_size_known_p():
    """A guessed p below 0.5 needs fewer injections: p = 0.1 at 95 % / 1 % gives 3,458."""
    assert sample_size(None, 0.01, 0.95, p=0.1) == 3458


@pytest.mark.parametrize(
    ("population", "margin", "confidence", "p"),
    [
        (100, 0.0, 0.95, 0.5),
        (100, 1.0, 0.95, 0.5),
        (100, -0.1, 0.95, 0.5),
        (100, 0.01, 0.0, 0.5),
        (100, 0.01, 1.0, 0.5),
        (100, 0.01, 95, 0.5),
        (0, 0.01, 0.95, 0.5),
        (-5, 0.01, 0.95, 0.5),
        (100, 0.01, 0.95, 0.0),
        (100, 0.01, 0.95, 1.0),
    ],
)
def test_sample_size_rejects_bad_arguments(population, margin, confidence, p):
    """Margins and confidences outside (0, 1) and populations below 1 are user errors."""
    with pytest.raises(SiftqualError):
        sample_size(population, margin, confidence, p)


def test_margin_of_error_inverts_sample_size():
    """The margin 9,604 injections achieve is 1 %; a full population leaves none."""
    assert margin_of_error(9604, None, 0.95) == pytest.approx(0.01, rel=1e-4)
    n = sample_size(50_000, 0.02, 0.99)
    assert margin_of_error(n, 50_000, 0.99) <= 0.02 < margin_of_error(n - 1, 50_000, 0.99)
    assert margin_of_error(50, 50, 0.95) == 0.0


# -- binomial intervals -----------------------------------------------------------


def test_clopper_pearson_known_values():
    """5/10 at 95 %: (0.1871, 0.8129); 0/10: upper 1 - 0.025^(1/10) = 0.3085."""
    lo, hi = clopper_pearson(5, 10)
    assert (lo, hi) == pytest.approx((0.187086, 0.812914), abs=1e-6)
    assert clopper_pearson(0, 10) == pytest.approx((0.0, 1 - 0.025**0.1))
    assert clopper_pearson(10, 10) == pytest.approx((0.025**0.1, 1.0))


def test_wilson_known_values():
    """5/10 at 95 %: (0.2366, 0.7634)."""
    assert wilson(5, 10) == pytest.approx((0.236593, 0.763407), abs=1e-6)
    lo, hi = wilson(0, 10)
    assert lo == 0.0 and 0 < hi < clopper_pearson(0, 10)[1]


@pytest.mark.parametrize(("k", "n"), [(0, 1), (1, 1), (0, 30), (3, 30), (17, 40), (250, 9604)])
@pytest.mark.parametrize("confidence", [0.9, 0.95, 0.99])
def test_intervals_match_scipy_binomtest(k, n, confidence):
    """Both intervals agree with scipy.stats.binomtest's ``exact`` and ``wilson``."""
    test = binomtest(k, n)
    exact = test.proportion_ci(confidence, method="exact")
    score = test.proportion_ci(confidence, method="wilson")
    assert clopper_pearson(k, n, confidence) == pytest.approx((exact.low, exact.high), abs=1e-9)
    assert wilson(k, n, confidence) == pytest.approx((score.low, score.high), abs=1e-9)


def test_intervals_are_vectorised():
    """Arrays of k broadcast against n and give arrays, element by element the scalars."""
    k = np.array([0, 3, 10])
    lo, hi = clopper_pearson(k, 10)
    assert isinstance(lo, np.ndarray) and lo.shape == (3,)
    for i, ki in enumerate(k):
        assert (lo[i], hi[i]) == pytest.approx(clopper_pearson(int(ki), 10))


@pytest.mark.parametrize(("k", "n"), [(-1, 10), (11, 10), (0, 0), (1.5, 10), (True, 10)])
def test_intervals_reject_bad_counts(k, n):
    """k outside 0..n, n below 1 and fractions are user errors."""
    with pytest.raises(SiftqualError):
        clopper_pearson(k, n)


def test_upper_bound_zero_3000_trials():
    """0 failures in 3,000 trials bounds the rate below 0.1 % at 95 % (one-sided)."""
    bound = upper_bound_zero(3000, 0.95)
    assert bound == pytest.approx(1 - 0.05 ** (1 / 3000), rel=1e-12)
    assert bound == pytest.approx(0.000998079, abs=1e-9)
    assert bound < 0.001


def test_zero_failure_bounds_rule_of_three():
    """One-sided 95 %: about 3/n; the two-sided CP upper end is 1 - 0.025^(1/n), about 3.69/n."""
    n = 10_000
    assert upper_bound_zero(n) * n == pytest.approx(-math.log(0.05), rel=1e-3)  # 2.996
    assert one_sided_upper(0, n) == pytest.approx(upper_bound_zero(n), rel=1e-12)
    assert clopper_pearson(0, n)[1] * n == pytest.approx(-math.log(0.025), rel=1e-3)  # 3.689


def test_one_sided_upper_known_value():
    """1 failure in 100 trials: the 95 % one-sided bound solves P(X <= 1; p) = 0.05, 0.04656."""
    bound = one_sided_upper(1, 100)
    assert bound == pytest.approx(0.0465598, abs=1e-7)
    assert binom.cdf(1, 100, bound) == pytest.approx(0.05, abs=1e-12)
    less = binomtest(1, 100, alternative="less").proportion_ci(0.95, method="exact")
    assert bound == pytest.approx(less.high, abs=1e-9)
    assert one_sided_upper(5, 5) == 1.0


def test_rate():
    """A Rate carries k, n, p and the chosen two-sided interval."""
    r = rate(5, 10)
    assert r == Rate(5, 10, 0.5, *clopper_pearson(5, 10), 0.95, "clopper-pearson")
    w = rate(5, 10, confidence=0.9, method="wilson")
    assert (w.lo, w.hi) == wilson(5, 10, 0.9) and w.method == "wilson"
    assert json.loads(json.dumps(r.to_dict())) == r.to_dict()
    with pytest.raises(SiftqualError, match="agresti"):
        rate(5, 10, method="agresti")


# -- campaign tables ---------------------------------------------------------------


def _campaign() -> list[dict[str, object]]:
    """Structure A (flip-flops): 10 injections, 3 failures; B (BRAM): 20, 1 failure."""
    a = ["sdc", "hang", "crash", "latent", "latent", "detected_corrected"] + ["masked"] * 4
    b = ["detected_uncorrectable"] + ["detected_corrected"] * 4 + ["masked"] * 15
    rows = []
    for structure, site_class, outcomes in (("A", "ff", a), ("B", "bram", b)):
        for i, outcome in enumerate(outcomes):
            rows.append(
                {
                    "site": f"{structure}.q[{i}]",
                    "site_class": site_class,
                    "structure": structure,
                    "bits": 1,
                    "cycle": 100 + i,
                    "outcome": outcome,
                }
            )
    return rows


SITES = [  # A: 1000 bits; B: 300 + 200 = 500 bits
    {"site": "A.q", "structure": "A", "site_class": "ff", "bits": 1000},
    {"site": "B.mem", "structure": "B", "site_class": "bram", "bits": 300},
    {"site": "B.mem2", "structure": "B", "site_class": "bram", "bits": 200},
]


def test_outcome_table_overall():
    """Counts of every class, zeros included, with n the number of injections."""
    table = outcome_table(_campaign())
    assert list(table) == [OVERALL]
    counts = {c: r.k for c, r in table[OVERALL].items()}
    assert counts == {
        Outcome.MASKED: 19,
        Outcome.LATENT: 2,
        Outcome.SDC: 1,
        Outcome.DETECTED_CORRECTED: 5,
        Outcome.DETECTED_UNCORRECTABLE: 1,
        Outcome.HANG: 1,
        Outcome.CRASH: 1,
    }
    masked = table[OVERALL][Outcome.MASKED]
    assert masked.n == 30 and masked.p == pytest.approx(19 / 30)
    assert (masked.lo, masked.hi) == pytest.approx(clopper_pearson(19, 30))


@pytest.mark.parametrize("by", ["site_class", "structure"])
def test_outcome_table_grouped(by):
    """One group per value; each group's rates use its own n."""
    table = outcome_table(_campaign(), by=by, method="wilson")
    names = {"site_class": ["bram", "ff"], "structure": ["A", "B"]}[by]
    assert list(table) == names
    ff = table["ff" if by == "site_class" else "A"]
    assert ff[Outcome.LATENT].k == 2 and ff[Outcome.LATENT].n == 10
    assert (ff[Outcome.LATENT].lo, ff[Outcome.LATENT].hi) == pytest.approx(wilson(2, 10))
    bram = table["bram" if by == "site_class" else "B"]
    assert bram[Outcome.SDC].k == 0 and bram[Outcome.SDC].n == 20
    assert sum(r.k for r in bram.values()) == 20


def test_outcome_table_rejects_bad_input():
    """No rows, an unknown class, a missing field or group key are user errors."""
    with pytest.raises(SiftqualError, match="no rows"):
        outcome_table([])
    rows = _campaign()
    rows[3] = {**rows[3], "outcome": "timeout"}
    with pytest.raises(SiftqualError, match="timeout"):
        outcome_table(rows)
    rows = _campaign()
    del rows[4]["structure"]
    with pytest.raises(SiftqualError, match="row 4"):
        outcome_table(rows, by="structure")
    with pytest.raises(SiftqualError, match="cycle"):
        outcome_table(_campaign(), by="cycle")


def test_avf_by_structure():
    """AVF = failures (sdc, uncorrectable, hang, crash) / injections per structure."""
    avf = avf_by_structure(_campaign())
    assert list(avf) == ["A", "B"]
    assert (avf["A"].k, avf["A"].n, avf["A"].p) == (3, 10, pytest.approx(0.3))
    assert (avf["B"].k, avf["B"].n, avf["B"].p) == (1, 20, pytest.approx(0.05))
    assert (avf["A"].lo, avf["A"].hi) == pytest.approx(clopper_pearson(3, 10))


# -- FIT and MTBF -------------------------------------------------------------------


def test_fit_per_bit_and_mtbf():
    """2.4e-7 upsets/bit/day is 10 FIT per bit; 1e9 / FIT hours between failures."""
    assert fit_per_bit(2.4e-7) == pytest.approx(10.0)
    assert fit_per_bit(0) == 0.0
    assert mtbf_hours(3500.0) == pytest.approx(285_714.2857)
    assert mtbf_hours(0.0) == math.inf
    for bad in (-1e-7, math.nan, math.inf):
        with pytest.raises(SiftqualError):
            fit_per_bit(bad)


def test_design_fit_known_value():
    """1000 bits x 10 FIT x 0.3 + 500 bits x 10 FIT x 0.1 = 3,500 FIT."""
    fit = design_fit({"A": 1000, "B": 500}, {"A": 0.3, "B": 0.1}, 2.4e-7)
    assert fit.fit == pytest.approx(3500.0) and fit.lo == fit.hi == fit.fit
    assert fit.by_structure == pytest.approx({"A": 3000.0, "B": 500.0})
    assert fit.mtbf_hours == pytest.approx(1e9 / 3500)


def test_design_fit_propagates_avf_intervals():
    """The FIT range puts every structure's AVF at its interval ends."""
    avf = avf_by_structure(_campaign())
    fit = design_fit({"A": 1000, "B": 500}, avf, 2.4e-7)
    assert fit.fit == pytest.approx(10 * (1000 * 0.3 + 500 * 0.05))
    assert fit.lo == pytest.approx(10 * (1000 * avf["A"].lo + 500 * avf["B"].lo))
    assert fit.hi == pytest.approx(10 * (1000 * avf["A"].hi + 500 * avf["B"].hi))
    assert fit.lo < fit.fit < fit.hi
    assert fit.mtbf_lo_hours < fit.mtbf_hours < fit.mtbf_hi_hours


def test_design_fit_rejects_mismatched_structures():
    """Every structure needs both a bit count and an AVF."""
    with pytest.raises(SiftqualError, match="only in bits"):
        design_fit({"A": 10, "C": 5}, {"A": 0.1}, 1e-7)
    with pytest.raises(SiftqualError, match=r"\[0, 1\]"):
        design_fit({"A": 10}, {"A": 1.5}, 1e-7)


# -- orbits ---------------------------------------------------------------------------


def test_orbit_defaults_are_sourced_raw_rates():
    """LEO and GEO defaults: the published figures, each with its source and conditions."""
    assert LEO.upset_rate_per_bit_day == 4.04e-7
    assert (LEO.altitude_km, LEO.inclination_deg) == (700.0, 98.0)
    assert GEO.upset_rate_per_bit_day == pytest.approx(0.491 / 9_589_408, rel=1e-3)
    assert GEO_CREME96.upset_rate_per_bit_day == pytest.approx(0.491 / 0.169 / 9_589_408, rel=1e-2)
    for o in ORBITS.values():
        assert o.source and o.shielding and o.solar_condition and o.assumptions
        assert 1e-9 < o.upset_rate_per_bit_day < 1e-5  # raw rates, not post-EDAC ones
    assert orbit("leo") is LEO
    with pytest.raises(SiftqualError, match="heo"):
        orbit("heo")


# -- summary ----------------------------------------------------------------------------


def test_summary_is_json_and_consistent():
    """The summary serialises to strict JSON and repeats the functions' results."""
    rows = _campaign()
    s = summary(rows, SITES, 2.4e-7)
    text = json.dumps(s, allow_nan=False)
    assert json.loads(text) == s
    assert s["injections"] == 30
    assert s["failure_classes"] == ["crash", "detected_uncorrectable", "hang", "sdc"]
    assert s["counts"]["detected_corrected"] == 5
    assert s["rates"]["overall"]["masked"]["k"] == 19
    assert set(s["rates"]["site_class"]) == {"bram", "ff"}
    assert s["rates"]["structure"]["B"]["detected_uncorrectable"]["n"] == 20
    assert s["failure"]["k"] == 4 and s["failure"]["one_sided_upper"] == pytest.approx(
        one_sided_upper(4, 30)
    )
    assert s["avf"]["A"]["p"] == pytest.approx(0.3) and s["avf"]["B"]["bits"] == 500
    assert s["fit_per_bit"] == pytest.approx(10.0)
    assert s["fit"]["nominal"] == pytest.approx(3250.0)
    assert s["mtbf_hours"]["nominal"] == pytest.approx(1e9 / 3250)
    assert s["mtbf_hours"]["lo"] < s["mtbf_hours"]["nominal"] < s["mtbf_hours"]["hi"]
    basis = s["sample_size"]
    assert basis["required"] == 9604 and basis["injections"] == 30 and not basis["sufficient"]
    assert basis["achieved_margin"] == pytest.approx(margin_of_error(30, None, 0.95))


def test_summary_with_zero_failures_has_no_infinite_mtbf():
    """No failures: FIT 0, MTBF None (JSON has no infinity), failure bound from 0/n."""
    rows = [{**r, "outcome": "masked"} for r in _campaign()]
    s = summary(rows, SITES, 2.4e-7, population=30)
    assert s["fit"]["nominal"] == 0.0 and s["mtbf_hours"]["nominal"] is None
    assert s["mtbf_hours"]["lo"] is not None  # the upper FIT bound is above 0
    assert s["failure"]["one_sided_upper"] == pytest.approx(upper_bound_zero(30))
    assert s["sample_size"]["sufficient"] and s["sample_size"]["achieved_margin"] == 0.0
    json.dumps(s, allow_nan=False)


def test_summary_uninjected_structures():
    """A structure with bits and no injections is refused unless an AVF is stated for it."""
    sites = [*SITES, {"structure": "C", "site_class": "ff", "bits": 200}]
    with pytest.raises(SiftqualError, match="'C'"):
        summary(_campaign(), sites, 2.4e-7)
    s = summary(_campaign(), sites, 2.4e-7, uninjected_avf=1.0)
    assert s["uninjected_structures"] == {"C": {"bits": 200, "avf": 1.0}}
    assert s["fit"]["by_structure"]["C"] == pytest.approx(2000.0)
    assert s["fit"]["nominal"] == pytest.approx(3250.0 + 2000.0)


def test_summary_rejects_bad_sites():
    """Rows of an unlisted structure, missing or bad bit counts are user errors."""
    with pytest.raises(SiftqualError, match="missing from the site list"):
        summary(_campaign(), SITES[:1], 2.4e-7)
    with pytest.raises(SiftqualError, match="'bits'"):
        summary(_campaign(), [{"structure": "A", "site_class": "ff"}], 2.4e-7)
    with pytest.raises(SiftqualError, match="whole number"):
        summary(_campaign(), [{"structure": "A", "site_class": "ff", "bits": -3}], 2.4e-7)


@dataclass(frozen=True)
class _Site:
    """A site record with bits as a property, like sites.py's Site."""

    structure: str
    site_class: str
    width: int
    depth: int

    @property
    def bits(self) -> int:
        return self.width * self.depth


def test_summary_sums_bits_over_sites_and_takes_objects():
    """A structure's bits are the sum over its sites; site and row objects work like dicts."""
    per_site = [_Site("A", "ff", 10, 1)] * 100 + [_Site("B", "bram", 25, 20)]
    by_dict = summary(_campaign(), SITES, 2.4e-7)
    by_object = summary(_campaign(), per_site, 2.4e-7)
    assert by_object["avf"]["A"]["bits"] == 1000 and by_object["avf"]["B"]["bits"] == 500
    assert by_object["fit"] == by_dict["fit"]
    rows = [SimpleNamespace(**r) for r in _campaign()]
    assert summary(rows, SITES, 2.4e-7) == by_dict
