"""Statistics of an SEU fault-injection campaign.

A campaign is a list of rows, one per injection, each a mapping (or an
object with these attributes) with at least ``site``, ``site_class``,
``structure``, ``bits``, ``cycle`` and ``outcome`` (an ``Outcome`` of
siftqual/ground/outcomes.py or its string value).  Only ``site_class``,
``structure`` and ``outcome`` enter the statistics; ``bits`` and ``cycle``
of a row (what was flipped, when) are the fault list's business.

What this module computes, and from which source (the README's
"Statistics" section explains each in more words):

* :func:`sample_size`, :func:`margin_of_error`: Leveugle, Calvez,
  Maistri, Vanhauwaert, "Statistical fault injection: quantified error and
  confidence", DATE 2009.
* :func:`clopper_pearson`, :func:`wilson`, :func:`rate`: binomial
  confidence intervals of a proportion (Clopper & Pearson 1934, exact;
  Wilson 1927, score).  Two-sided everywhere, except
  :func:`one_sided_upper` and :func:`upper_bound_zero`, which are the
  one-sided upper bounds a "no more than" claim needs.
* :func:`outcome_table`: counts and rates of every outcome class, overall
  or per site class or structure.
* :func:`avf_by_structure`: failures / injections per structure, the
  statistical-fault-injection estimate of the architectural vulnerability
  factor (the AVF itself is defined by Mukherjee, Weaver, Emer, Reinhardt,
  Austin, "A systematic methodology to compute the architectural
  vulnerability factors for a high-performance microprocessor",
  MICRO 2003).
* :func:`design_fit`, :func:`fit_per_bit`, :func:`mtbf_hours`:
  FIT = sum over structures of bits x FIT_bit x AVF, MTBF = 1e9 / FIT.
* :func:`summary`: all of it as one JSON-serialisable dict.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy import stats as sps

from siftqual.ground.errors import SiftqualError
from siftqual.ground.outcomes import FAILURES, Outcome, parse_outcome

FIT_HOURS = 1e9
"""Device-hours per FIT unit: 1 FIT is one failure in 1e9 device-hours."""

HOURS_PER_DAY = 24.0

METHODS = ("clopper-pearson", "wilson")
"""The interval methods :func:`rate` knows."""

GROUP_KEYS = ("site_class", "structure")
"""The row fields :func:`outcome_table` can group by."""

OVERALL = "all"
"""The one group name of an ungrouped :func:`outcome_table`."""

Row = Any  # a mapping, or an object with the fields as attributes
FloatOrArray = float | np.ndarray

_CLASSES: tuple[Outcome, ...] = tuple(Outcome)
_FAILURE_INDEX = np.array([i for i, c in enumerate(_CLASSES) if c in FAILURES])


# -- arguments ----------------------------------------------------------------


def _check_open_unit(name: str, value: float) -> float:
    """``value`` if it lies strictly between 0 and 1, else a SiftqualError."""
    if not isinstance(value, int | float) or isinstance(value, bool) or not 0.0 < value < 1.0:
        raise SiftqualError(f"{name} must lie strictly between 0 and 1, got {value!r}")
    return float(value)


def _z(confidence: float) -> float:
    """The two-sided standard-normal quantile t for ``confidence`` (1.96 at 95 %)."""
    return float(sps.norm.ppf(1.0 - (1.0 - confidence) / 2.0))


def _counts(k: npt.ArrayLike, n: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """``k`` and ``n`` as integer arrays, checked: n >= 1 and 0 <= k <= n."""
    k_arr, n_arr = np.asarray(k), np.asarray(n)
    for name, arr in (("k", k_arr), ("n", n_arr)):
        if arr.dtype == bool or not np.all(np.isfinite(arr)) or np.any(arr != np.round(arr)):
            raise SiftqualError(f"{name} must be a whole number, got {arr.tolist()!r}")
    k_arr, n_arr = np.broadcast_arrays(k_arr.astype(np.int64), n_arr.astype(np.int64))
    if np.any(n_arr < 1):
        raise SiftqualError(f"n must be at least 1, got {n_arr.tolist()!r}")
    if np.any((k_arr < 0) | (k_arr > n_arr)):
        raise SiftqualError(f"k must lie in 0..n, got k={k_arr.tolist()!r}, n={n_arr.tolist()!r}")
    return k_arr, n_arr


def _out(x: np.ndarray) -> FloatOrArray:
    """A 0-d array as a float, any other array as it is."""
    return float(x) if np.ndim(x) == 0 else x


# -- sample size (Leveugle et al., DATE 2009) ---------------------------------


def sample_size(population: int | None, margin: float, confidence: float, p: float = 0.5) -> int:
    """Injections needed to estimate a proportion within ``margin`` at ``confidence``.

    Leveugle et al., DATE 2009, for a population of N possible faults:
    ``n = N / (1 + e^2 (N - 1) / (t^2 p (1 - p)))``, with e the margin, t
    the two-sided normal quantile of the confidence and p the proportion
    guessed beforehand (0.5, the default, is the worst case).
    ``population=None`` is an infinite population, ``n = t^2 p (1-p) / e^2``.
    Rounded up; never more than N.

    >>> sample_size(None, 0.01, 0.95)
    9604
    """
    e = _check_open_unit("margin", margin)
    c = _check_open_unit("confidence", confidence)
    p = _check_open_unit("p", p)
    t2pq = _z(c) ** 2 * p * (1.0 - p)
    if population is None:
        n = t2pq / e**2
    else:
        if (
            isinstance(population, bool)
            or not isinstance(population, int | np.integer)
            or population < 1
        ):
            raise SiftqualError(f"population must be a whole number >= 1, got {population!r}")
        n = population / (1.0 + e**2 * (population - 1) / t2pq)
    size = max(1, math.ceil(n - 1e-9))  # 1e-9: a float a hair above a whole number
    return size if population is None else min(size, population)


def margin_of_error(n: int, population: int | None, confidence: float, p: float = 0.5) -> float:
    """The margin e that ``n`` injections achieve: Leveugle's formula solved for e.

    ``e = t sqrt(p (1 - p) / n * (N - n) / (N - 1))``; the last factor is 1
    for an infinite population (``None``) and 0 when every fault was injected.
    """
    c = _check_open_unit("confidence", confidence)
    p = _check_open_unit("p", p)
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise SiftqualError(f"n must be a whole number >= 1, got {n!r}")
    fpc = 1.0
    if population is not None:
        if (
            isinstance(population, bool)
            or not isinstance(population, int | np.integer)
            or population < n
        ):
            raise SiftqualError(f"population must be a whole number >= n={n}, got {population!r}")
        fpc = 0.0 if population == 1 else (population - n) / (population - 1)
    return _z(c) * math.sqrt(p * (1.0 - p) / n * fpc)


# -- binomial confidence intervals --------------------------------------------


def clopper_pearson(
    k: npt.ArrayLike, n: npt.ArrayLike, confidence: float = 0.95
) -> tuple[FloatOrArray, FloatOrArray]:
    """The exact (Clopper-Pearson) two-sided interval of k successes in n trials.

    ``lo = Beta^-1(a/2; k, n-k+1)`` (0 when k = 0) and
    ``hi = Beta^-1(1-a/2; k+1, n-k)`` (1 when k = n), a = 1 - confidence.
    Its coverage is at least ``confidence`` for every true p (conservative).
    For k = 0 at 95 % the upper end is ``1 - 0.025^(1/n)``, about 3.69 / n.
    Vectorised: k and n broadcast; scalars give floats.
    """
    c = _check_open_unit("confidence", confidence)
    k_arr, n_arr = _counts(k, n)
    a = 1.0 - c
    with np.errstate(invalid="ignore", divide="ignore"):
        lo = np.where(k_arr > 0, sps.beta.ppf(a / 2, k_arr, n_arr - k_arr + 1), 0.0)
        hi = np.where(k_arr < n_arr, sps.beta.ppf(1 - a / 2, k_arr + 1, n_arr - k_arr), 1.0)
    return _out(lo), _out(hi)


def wilson(
    k: npt.ArrayLike, n: npt.ArrayLike, confidence: float = 0.95
) -> tuple[FloatOrArray, FloatOrArray]:
    """The Wilson score two-sided interval of k successes in n trials.

    ``(p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)``, p = k/n.
    Closer to nominal coverage on average than Clopper-Pearson, but it can
    fall below it for some p; never outside [0, 1].  Vectorised like
    :func:`clopper_pearson`.
    """
    c = _check_open_unit("confidence", confidence)
    k_arr, n_arr = _counts(k, n)
    z = _z(c)
    p = k_arr / n_arr
    denom = 1.0 + z**2 / n_arr
    centre = (p + z**2 / (2 * n_arr)) / denom
    half = z * np.sqrt(p * (1 - p) / n_arr + z**2 / (4 * n_arr**2)) / denom
    return _out(np.clip(centre - half, 0.0, 1.0)), _out(np.clip(centre + half, 0.0, 1.0))


def one_sided_upper(k: npt.ArrayLike, n: npt.ArrayLike, confidence: float = 0.95) -> FloatOrArray:
    """The exact one-sided upper bound: the true rate is below it with ``confidence``.

    ``Beta^-1(confidence; k+1, n-k)``, 1 when k = n.  This is the bound for
    a claim "the failure rate is at most ...".  For k = 0 it equals
    :func:`upper_bound_zero`.
    """
    c = _check_open_unit("confidence", confidence)
    k_arr, n_arr = _counts(k, n)
    with np.errstate(invalid="ignore", divide="ignore"):
        hi = np.where(k_arr < n_arr, sps.beta.ppf(c, k_arr + 1, n_arr - k_arr), 1.0)
    return _out(hi)


def upper_bound_zero(n: int, confidence: float = 0.95) -> float:
    """One-sided upper bound on a rate after 0 failures in ``n`` trials: 1 - (1-c)^(1/n).

    At 95 % this is about 3 / n (the "rule of three"): 3,000 clean
    injections bound the rate below 0.1 %.
    """
    c = _check_open_unit("confidence", confidence)
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise SiftqualError(f"n must be a whole number >= 1, got {n!r}")
    return -math.expm1(math.log1p(-c) / n)


def _interval(
    k: npt.ArrayLike, n: npt.ArrayLike, confidence: float, method: str
) -> tuple[FloatOrArray, FloatOrArray]:
    """The two-sided interval of ``method``."""
    if method == "clopper-pearson":
        return clopper_pearson(k, n, confidence)
    if method == "wilson":
        return wilson(k, n, confidence)
    raise SiftqualError(f"unknown interval method {method!r} (known: {', '.join(METHODS)})")


@dataclass(frozen=True)
class Rate:
    """k events in n trials: the estimate p = k/n and its two-sided interval [lo, hi]."""

    k: int
    n: int
    p: float
    lo: float
    hi: float
    confidence: float
    method: str

    def to_dict(self) -> dict[str, Any]:
        """The fields as a JSON-serialisable dict."""
        return asdict(self)


def rate(k: int, n: int, confidence: float = 0.95, method: str = "clopper-pearson") -> Rate:
    """k events in n trials as a :class:`Rate` with a two-sided ``method`` interval."""
    lo, hi = _interval(k, n, confidence, method)
    return Rate(int(k), int(n), int(k) / int(n), float(lo), float(hi), confidence, method)


# -- campaign rows -------------------------------------------------------------


def _field(item: Any, key: str) -> Any:
    """``item[key]`` of a mapping, else attribute ``key`` of an object; None if absent."""
    if isinstance(item, Mapping):
        return item.get(key)
    return getattr(item, key, None)


def _values(items: Sequence[Any], key: str, what: str) -> list[Any]:
    """Field ``key`` of every item; a SiftqualError names the first item without it."""
    values = [_field(item, key) for item in items]
    if any(v is None for v in values):
        bad = next(i for i, v in enumerate(values) if v is None)
        raise SiftqualError(f"{what} {bad} has no {key!r}: {items[bad]!r}")
    return values


def _column(rows: Sequence[Row], key: str) -> np.ndarray:
    """Field ``key`` of every row, as strings."""
    return np.array([str(v) for v in _values(rows, key, "campaign row")])


def _outcome_index(rows: Sequence[Row]) -> np.ndarray:
    """The index in ``Outcome`` order of every row's outcome."""
    index = {c: i for i, c in enumerate(_CLASSES)}
    outcomes = _values(rows, "outcome", "campaign row")
    return np.array([index[parse_outcome(o)] for o in outcomes], dtype=np.int64)


def _rows(rows: Iterable[Row]) -> list[Row]:
    """``rows`` as a list; a SiftqualError when there are none."""
    listed = list(rows)
    if not listed:
        raise SiftqualError("the campaign has no rows")
    return listed


def _groups(rows: Sequence[Row], by: str | None) -> tuple[list[str], np.ndarray]:
    """Group names (sorted) and every row's group index, for ``by`` (None: one group)."""
    if by is None:
        return [OVERALL], np.zeros(len(rows), dtype=np.int64)
    if by not in GROUP_KEYS:
        raise SiftqualError(f"cannot group by {by!r} (choose from {', '.join(GROUP_KEYS)})")
    names, index = np.unique(_column(rows, by), return_inverse=True)
    return [str(s) for s in names], index


def outcome_table(
    rows: Iterable[Row],
    by: str | None = None,
    confidence: float = 0.95,
    method: str = "clopper-pearson",
) -> dict[str, dict[Outcome, Rate]]:
    """Count and rate (with interval) of every outcome class, per group.

    ``by=None`` gives one group, :data:`OVERALL`; ``"site_class"`` or
    ``"structure"`` one group per value of that field.  Every group lists
    all seven classes, zeros included, in :class:`Outcome` order; each
    rate's n is the group's number of injections.
    """
    listed = _rows(rows)
    names, group = _groups(listed, by)
    counts = np.zeros((len(names), len(_CLASSES)), dtype=np.int64)
    np.add.at(counts, (group, _outcome_index(listed)), 1)
    totals = np.broadcast_to(counts.sum(axis=1, keepdims=True), counts.shape)
    lo, hi = (np.asarray(b) for b in _interval(counts, totals, confidence, method))
    return {
        name: {
            cls: Rate(
                int(counts[g, c]),
                int(totals[g, c]),
                float(counts[g, c] / totals[g, c]),
                float(lo[g, c]),
                float(hi[g, c]),
                confidence,
                method,
            )
            for c, cls in enumerate(_CLASSES)
        }
        for g, name in enumerate(names)
    }


def avf_by_structure(
    rows: Iterable[Row], confidence: float = 0.95, method: str = "clopper-pearson"
) -> dict[str, Rate]:
    """AVF of every structure: injections whose outcome is in FAILURES / injections there.

    This is the statistical-fault-injection estimate of the architectural
    vulnerability factor (Mukherjee et al., MICRO 2003, define the AVF as
    the probability that an upset in the structure becomes a visible
    error).  It assumes the injections are uniform over the structure's
    bits and over the workload's cycles.
    """
    listed = _rows(rows)
    names, group = _groups(listed, "structure")
    failed = np.isin(_outcome_index(listed), _FAILURE_INDEX)
    k = np.bincount(group, weights=failed, minlength=len(names)).astype(np.int64)
    n = np.bincount(group, minlength=len(names))
    lo, hi = (np.atleast_1d(b) for b in _interval(k, n, confidence, method))
    return {
        name: Rate(
            int(k[i]), int(n[i]), float(k[i] / n[i]), float(lo[i]), float(hi[i]), confidence, method
        )
        for i, name in enumerate(names)
    }


# -- FIT and MTBF --------------------------------------------------------------


def fit_per_bit(upset_rate_per_bit_day: float) -> float:
    """A per-bit upset rate in upsets/bit/day as FIT per bit (upsets per 1e9 bit-hours)."""
    if (
        not isinstance(upset_rate_per_bit_day, int | float)
        or isinstance(upset_rate_per_bit_day, bool)
        or not math.isfinite(upset_rate_per_bit_day)
        or upset_rate_per_bit_day < 0
    ):
        raise SiftqualError(
            "upset rate must be a finite number >= 0 per bit per day, "
            f"got {upset_rate_per_bit_day!r}"
        )
    return float(upset_rate_per_bit_day) * FIT_HOURS / HOURS_PER_DAY


def mtbf_hours(fit: float) -> float:
    """Mean time between failures in hours, 1e9 / FIT (infinite at 0 FIT)."""
    if fit < 0:
        raise SiftqualError(f"FIT must be >= 0, got {fit!r}")
    return math.inf if fit == 0 else FIT_HOURS / fit


@dataclass(frozen=True)
class Fit:
    """A design's failure rate in FIT, with the range its AVF intervals allow."""

    fit: float
    """Sum over structures of bits x FIT_bit x AVF."""
    lo: float
    """The same sum with every structure's AVF at its interval's lower end."""
    hi: float
    """The same sum with every structure's AVF at its interval's upper end."""
    fit_per_bit: float
    by_structure: dict[str, float]
    """Each structure's share of ``fit``."""

    @property
    def mtbf_hours(self) -> float:
        """1e9 / fit."""
        return mtbf_hours(self.fit)

    @property
    def mtbf_lo_hours(self) -> float:
        """The MTBF at the high end of the FIT range (the pessimistic MTBF)."""
        return mtbf_hours(self.hi)

    @property
    def mtbf_hi_hours(self) -> float:
        """The MTBF at the low end of the FIT range (the optimistic MTBF)."""
        return mtbf_hours(self.lo)


def design_fit(
    bits: Mapping[str, int], avf: Mapping[str, Rate | float], upset_rate_per_bit_day: float
) -> Fit:
    """FIT_design = sum over structures s of bits_s x FIT_bit x AVF_s.

    ``bits`` maps every structure to its number of bits, ``avf`` every
    structure to a :class:`Rate` (its p, lo and hi are used) or a plain
    float (a fixed AVF, the same for all three).  FIT_bit comes from
    ``upset_rate_per_bit_day`` (:func:`fit_per_bit`).  The range [lo, hi]
    sets every AVF to its interval end at once.  It holds the true FIT
    whenever every structure's interval holds its AVF, which by Bonferroni
    happens with probability at least 1 - S (1 - confidence) for S
    structures; it is a wide range, not an interval at the stated
    confidence.  The uncertainty of the upset rate itself is not in it.
    """
    if set(bits) != set(avf):
        raise SiftqualError(
            "bits and AVF must name the same structures; only in bits: "
            f"{sorted(set(bits) - set(avf))}, only in AVF: {sorted(set(avf) - set(bits))}"
        )
    names = sorted(bits)
    b = np.array([bits[s] for s in names], dtype=np.float64)
    if np.any(b < 0):
        raise SiftqualError(f"bit counts must be >= 0, got {dict(bits)!r}")
    triples = np.array(
        [(a.p, a.lo, a.hi) if isinstance(a, Rate) else (a, a, a) for a in (avf[s] for s in names)],
        dtype=np.float64,
    ).reshape(len(names), 3)
    if np.any((triples < 0) | (triples > 1)):
        raise SiftqualError(f"AVF values must lie in [0, 1], got {dict(avf)!r}")
    per_bit = fit_per_bit(upset_rate_per_bit_day)
    shares = per_bit * b[:, None] * triples
    fit, lo, hi = (float(x) for x in shares.sum(axis=0))
    return Fit(fit, lo, hi, per_bit, {s: float(shares[i, 0]) for i, s in enumerate(names)})


# -- the report's summary ------------------------------------------------------


def _structure_bits(sites: Iterable[Any]) -> dict[str, int]:
    """Structure -> bits, summed over its sites; SiftqualError on a missing or bad field."""
    bits: dict[str, int] = {}
    for i, site in enumerate(sites):
        missing = [key for key in ("structure", "site_class", "bits") if _field(site, key) is None]
        if missing:
            raise SiftqualError(f"site {i} has no {', '.join(map(repr, missing))}: {site!r}")
        count = _field(site, "bits")
        if isinstance(count, bool) or not isinstance(count, int | np.integer) or count < 0:
            raise SiftqualError(f"site {i} bits must be a whole number >= 0, got {count!r}")
        name = str(_field(site, "structure"))
        bits[name] = bits.get(name, 0) + int(count)
    return bits


def _finite_or_none(x: float) -> float | None:
    """``x``, or None where it is infinite (JSON has no infinity)."""
    return None if math.isinf(x) else x


def summary(
    rows: Iterable[Row],
    sites: Iterable[Any],
    upset_rate_per_bit_day: float,
    *,
    confidence: float = 0.95,
    method: str = "clopper-pearson",
    margin: float = 0.01,
    population: int | None = None,
    p: float = 0.5,
    uninjected_avf: float | None = None,
) -> dict[str, Any]:
    """Everything a report needs about a campaign, as one JSON-serialisable dict.

    ``sites`` gives at least ``structure``, ``site_class`` and ``bits`` per
    entry, as mappings or as objects with those attributes (the
    ``Site`` records of ``sites.py`` qualify).  A structure's bits are the
    sum of its entries' bits, so one entry per structure carrying the
    structure's total works as well as one entry per site.  Every row's
    structure must be among them.  A structure
    with bits but no injections has no measured AVF: the call refuses it
    unless ``uninjected_avf`` gives one (1.0 is the pessimistic choice),
    and the summary lists it under ``uninjected_structures``.

    ``margin``, ``population`` and ``p`` state the sample-size basis
    (Leveugle et al.): the summary gives the injections needed, the
    injections made and the margin they achieve.  MTBFs are None where the
    FIT is 0 (infinite MTBF).
    """
    listed = _rows(rows)
    bits = _structure_bits(sites)
    avf = avf_by_structure(listed, confidence, method)
    unknown = sorted(set(avf) - set(bits))
    if unknown:
        raise SiftqualError(f"campaign structures missing from the site list: {unknown}")
    uninjected = sorted(s for s, b in bits.items() if s not in avf and b > 0)
    if uninjected and uninjected_avf is None:
        raise SiftqualError(
            f"structures with bits but no injections: {uninjected} "
            "(inject into them, or state an AVF for them with uninjected_avf)"
        )
    avf_for_fit: dict[str, Rate | float] = {s: a for s, a in avf.items()}
    avf_for_fit.update({s: float(uninjected_avf) for s in uninjected})
    fit = design_fit({s: bits[s] for s in avf_for_fit}, avf_for_fit, upset_rate_per_bit_day)

    def table(by: str | None) -> dict[str, dict[str, dict[str, Any]]]:
        groups = outcome_table(listed, by, confidence, method)
        return {g: {c.value: r.to_dict() for c, r in t.items()} for g, t in groups.items()}

    overall = outcome_table(listed, None, confidence, method)[OVERALL]
    n = len(listed)
    failures = sum(overall[c].k for c in FAILURES)
    return {
        "injections": n,
        "confidence": confidence,
        "method": method,
        "failure_classes": sorted(c.value for c in FAILURES),
        "counts": {c.value: r.k for c, r in overall.items()},
        "rates": {
            "overall": table(None)[OVERALL],
            "site_class": table("site_class"),
            "structure": table("structure"),
        },
        "failure": {
            **rate(failures, n, confidence, method).to_dict(),
            "one_sided_upper": float(one_sided_upper(failures, n, confidence)),
        },
        "avf": {s: {**a.to_dict(), "bits": bits[s]} for s, a in avf.items()},
        "uninjected_structures": {s: {"bits": bits[s], "avf": uninjected_avf} for s in uninjected},
        "upset_rate_per_bit_day": float(upset_rate_per_bit_day),
        "fit_per_bit": fit.fit_per_bit,
        "fit": {"nominal": fit.fit, "lo": fit.lo, "hi": fit.hi, "by_structure": fit.by_structure},
        "mtbf_hours": {
            "nominal": _finite_or_none(fit.mtbf_hours),
            "lo": _finite_or_none(fit.mtbf_lo_hours),
            "hi": _finite_or_none(fit.mtbf_hi_hours),
        },
        "sample_size": {
            "margin": margin,
            "confidence": confidence,
            "p": p,
            "population": population,
            "required": sample_size(population, margin, confidence, p),
            "injections": n,
            "sufficient": n >= sample_size(population, margin, confidence, p),
            "achieved_margin": margin_of_error(n, population, confidence, p),
        },
    }
