"""Functional coverage of the matching core, the sampling side (cocotb-coverage).

Covergroups (``siftqual.<group>`` in cocotb-coverage's ``coverage_db``), each
citing the requirements of dut/SPEC.md it measures:

* ``features``   keypoints per frame: 0, 1, between, limit-1, limit, over the limit (REQ-MATCH-3)
* ``suppression`` frames with no, one, several suppressed keypoints (REQ-MATCH-2)
* ``threshold``  best distance d1 against match_threshold: below, at-1, at, at+1,
  above (REQ-MATCH-6)
* ``ties``       d2 == d1 (a tie) or not, per searched keypoint (REQ-MATCH-5)
* ``banks``      which bank a frame is written to, and the swap after the first (REQ-MATCH-1)
* ``transport``  output backpressure and input waits seen or not (REQ-TX-1)
* ``config``     match_threshold, feature_limit, suppress_radius, ratio on/off
  (REQ-REG-1, REQ-SYS-3)
* ``hardened``   HW_VARIANT and the REQ-HARD-7 counters, sampled on hardened builds only
* ``campaign``   fault site class x outcome of SEU campaigns (REQ-FI-4)

Every group is defined in every run, so a merged database always has all of
them; a group no run sampled shows as holes.  Bin names are
``<coverpoint>.<label>`` (crosses: ``<cross>.<a>/<b>``); the testplan names
them ``<group>.<coverpoint>.<label>``, or a whole ``<group>.<coverpoint>`` or
``<group>``.

A test writes its run's database with :func:`export_run` (cocotb-coverage
XML) into ``$SIFTQUAL_COVERAGE_DIR``.  Reading, merging and closing the
databases is siftqual/coverage/functional.py's: it sits above
fault_injection (campaign databases), and the tests that sample here sit
below it.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import cocotb_coverage
from cocotb_coverage import coverage as cc

from siftqual.ground.cocotb_build import PARAMS_ENV
from siftqual.ground.outcomes import Outcome
from siftqual.ground.regmap import RESETS

#: Root of every siftqual coverage item in cocotb-coverage's coverage_db.
ROOT = "siftqual"
#: Environment variable: the folder a run writes its coverage database into.
COVERAGE_DIR_ENV = "SIFTQUAL_COVERAGE_DIR"
TOOL = f"cocotb-coverage {cocotb_coverage.__version__}"

#: Site classes of fault_injection/sites.py CLASSES (kept here because sites.py pulls in
#: the Yosys front end; a test checks the two agree) and the outcomes of outcomes.py.
SITE_CLASSES = ("memory", "descriptor", "configuration", "control")
OUTCOMES = tuple(o.value for o in Outcome)

#: Group -> (requirements, {coverpoint: bin labels}); crosses are listed in CROSSES.
GROUPS: dict[str, tuple[tuple[str, ...], dict[str, tuple[str, ...]]]] = {
    "features": (
        ("REQ-MATCH-3",),
        {"count": ("zero", "one", "between", "limit_minus_1", "limit", "over_limit")},
    ),
    "suppression": (("REQ-MATCH-2",), {"frame": ("none", "one", "several")}),
    # A frame's budget decisions: every candidate had room; a held keypoint was
    # replaced (the victim); a candidate was dropped on arrival.
    "budget": (("REQ-MATCH-3",), {"decision": ("room", "replaced", "dropped")}),
    "threshold": (
        ("REQ-MATCH-6",),
        {"d1": ("below", "at_minus_1", "at", "at_plus_1", "above")},
    ),
    "ties": (("REQ-MATCH-5",), {"d2": ("tie", "no_tie")}),
    "banks": (("REQ-MATCH-1",), {"write": ("first_frame", "bank_0", "bank_1")}),
    "transport": (
        ("REQ-TX-1",),
        {"eth_stall": ("none", "some"), "kp_wait": ("none", "some")},
    ),
    "config": (
        ("REQ-REG-1", "REQ-SYS-3"),
        {
            "match_threshold": ("zero", "low", "default", "high", "max"),
            "feature_limit": ("one", "small", "limit_max"),
            "suppress_radius": ("zero", "default", "other", "max"),
            "ratio": ("off", "on"),
        },
    ),
    "hardened": (
        ("REQ-HARD-7",),
        {
            "variant": ("tmr", "ecc", "tmr_ecc"),
            "ecc_corrected": ("zero", "nonzero"),
            "tmr_mismatch": ("zero", "nonzero"),
            "scrub_passes": ("zero", "nonzero"),
        },
    ),
    "campaign": (("REQ-FI-4",), {"site_class": SITE_CLASSES, "outcome": OUTCOMES}),
}
#: Group -> {cross name: (coverpoint, coverpoint)}.
CROSSES: dict[str, dict[str, tuple[str, str]]] = {
    "config": {"threshold_x_ratio": ("match_threshold", "ratio")},
    "campaign": {"class_x_outcome": ("site_class", "outcome")},
}
#: Reset values of suppress_radius and match_threshold (REQ-SYS-3).
DEFAULT_SUPPRESS_RADIUS = RESETS["suppress_radius"]
DEFAULT_MATCH_THRESHOLD = RESETS["match_threshold"]
#: Largest values the registers hold (REQ-SYS-3: 18-bit match_threshold, radius 0..15).
MATCH_THRESHOLD_MAX = (1 << 18) - 1
SUPPRESS_RADIUS_MAX = 15


def requirements_of(group: str) -> list[str]:
    """The REQ IDs a covergroup measures."""
    return list(GROUPS[group][0])


# ---- classification of one sample: value -> bin label ---------------------------------------


def features_bin(n: int, limit: int) -> str:
    """REQ-MATCH-3: keypoints presented in a frame against the frame's feature_limit."""
    if n == 0:
        return "zero"
    if n > limit:
        return "over_limit"
    if n == limit:
        return "limit"
    if n == limit - 1:
        return "limit_minus_1"
    if n == 1:
        return "one"
    return "between"


def suppression_bin(count: int) -> str:
    """REQ-MATCH-2: suppressed keypoints of one frame."""
    return "none" if count == 0 else "one" if count == 1 else "several"


def threshold_bin(d1: int, threshold: int) -> str:
    """REQ-MATCH-6: a searched keypoint's best distance against match_threshold."""
    delta = d1 - threshold
    return {-1: "at_minus_1", 0: "at", 1: "at_plus_1"}.get(delta, "below" if delta < 0 else "above")


def match_threshold_bin(v: int) -> str:
    """REQ-REG-1/REQ-SYS-3: the match_threshold a frame ran with (18 bits, around its reset)."""
    if v == 0:
        return "zero"
    if v >= MATCH_THRESHOLD_MAX:
        return "max"
    if v == DEFAULT_MATCH_THRESHOLD:
        return "default"
    return "low" if v < DEFAULT_MATCH_THRESHOLD else "high"


def feature_limit_bin(v: int, limit_max: int) -> str:
    """REQ-REG-1: the feature_limit a frame ran with, against the build's LimitMax."""
    if v >= limit_max:
        return "limit_max"
    return "one" if v <= 1 else "small"


def radius_bin(v: int) -> str:
    """REQ-SYS-3: suppress_radius 0 (off), its reset value 3, its largest 15, or another."""
    if v >= SUPPRESS_RADIUS_MAX:
        return "max"
    return "zero" if v == 0 else "default" if v == DEFAULT_SUPPRESS_RADIUS else "other"


def variant_bin(hw_variant: int) -> str | None:
    """REQ-HARD-7: HW_VARIANT bit 0 Tmr, bit 1 Ecc; None for the base build."""
    return {1: "tmr", 2: "ecc", 3: "tmr_ecc"}.get(hw_variant & 3)


def _nz(v: int) -> str:
    return "nonzero" if v else "zero"


# ---- the covergroups --------------------------------------------------------------------------


def _check_name(name: str) -> None:
    # cocotb-coverage's XML merge takes every element whose tag contains "bin" for a bin.
    if "bin" in name or not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        raise ValueError(f"coverage item name {name!r} unusable in cocotb-coverage XML")


def reset_db() -> None:
    """Forget every siftqual item of cocotb-coverage's (process-wide) coverage_db."""
    for key in [k for k in cc.coverage_db if k == ROOT or k.startswith(ROOT + ".")]:
        del cc.coverage_db[key]


def define(
    groups: dict[str, tuple[tuple[str, ...], dict[str, tuple[str, ...]]]] = GROUPS,
    crosses: dict[str, dict[str, tuple[str, str]]] = CROSSES,
) -> dict[str, Callable[..., None]]:
    """Create every coverpoint and cross of ``groups`` and ``crosses`` (these, or a
    block's own in the same form: dut/sift/dv/sift_fcov.py); one sampling function per
    group.

    A group's sampler takes one label per coverpoint, in the order of ``groups``
    (``None`` for a coverpoint not sampled this time).
    """
    samplers: dict[str, Callable[..., None]] = {}
    for group, (_, points) in groups.items():
        _check_name(group)
        names = list(points)

        def sample(*labels: str | None) -> None:
            del labels

        points_ = []
        for i, (cp, labels) in enumerate(points.items()):
            _check_name(cp)
            points_.append(
                cc.CoverPoint(f"{ROOT}.{group}.{cp}", xf=lambda *a, i=i: a[i], bins=list(labels))
            )
        # A cross wraps innermost: a wrapper runs before the function it wraps, and
        # the cross reads the hits its coverpoints made in this same call.
        for cross, items in crosses.get(group, {}).items():
            _check_name(cross)
            assert all(it in names for it in items)
            sample = cc.CoverCross(
                f"{ROOT}.{group}.{cross}", items=[f"{ROOT}.{group}.{it}" for it in items]
            )(sample)
        for point in points_:
            sample = point(sample)
        samplers[group] = sample
    return samplers


class FunctionalCoverage:
    """The covergroups of one run (the process-wide coverage_db is reset first).

    Sampling calls take plain values; the env's subscriber
    (uvm_env/env/match_coverage.py) feeds them from the predictor's frames, the
    transports and the register monitor.
    """

    def __init__(self) -> None:
        reset_db()
        self._s = define()

    def _sample(self, group: str, **labels: str | None) -> None:
        order = list(GROUPS[group][1])
        unknown = set(labels) - set(order)
        if unknown:
            raise ValueError(f"{group}: no coverpoint {sorted(unknown)}")
        points = GROUPS[group][1]
        for cp, label in labels.items():
            if label is not None and label not in points[cp]:
                raise ValueError(f"{group}.{cp}: no bin {label!r}")
        self._s[group](*(labels.get(cp) for cp in order))

    def sample_frame(
        self,
        frame_index: int,
        kp_in: int,
        suppressed: int,
        d1: Iterable[int],
        d2: Iterable[int],
        *,
        feature_limit: int,
        match_threshold: int,
        suppress_radius: int,
        ratio_enable: bool,
        limit_max: int,
        replaced: int,
        dropped: int,
    ) -> None:
        """One closed frame: its keypoint count, suppressions, budget decisions (held
        keypoints ``replaced``, candidates ``dropped`` on arrival), searches and
        configuration.

        ``d1``/``d2`` are the best and second-best distances of the keypoints
        that were searched (REQ-MATCH-5/6); ``frame_index`` counts frames since reset
        (REQ-MATCH-1: frame n goes to bank n mod 2, and searches bank (n-1) mod 2).
        """
        self._sample("features", count=features_bin(int(kp_in), int(feature_limit)))
        self._sample("suppression", frame=suppression_bin(int(suppressed)))
        if not replaced and not dropped:
            self._sample("budget", decision="room")
        if replaced:
            self._sample("budget", decision="replaced")
        if dropped:
            self._sample("budget", decision="dropped")
        bank = "first_frame" if frame_index == 0 else f"bank_{frame_index % 2}"
        self._sample("banks", write=bank)
        for a, b in zip(d1, d2, strict=True):
            self._sample("threshold", d1=threshold_bin(int(a), int(match_threshold)))
            self._sample("ties", d2="tie" if int(a) == int(b) else "no_tie")
        self._sample(
            "config",
            match_threshold=match_threshold_bin(int(match_threshold)),
            feature_limit=feature_limit_bin(int(feature_limit), int(limit_max)),
            suppress_radius=radius_bin(int(suppress_radius)),
            ratio="on" if ratio_enable else "off",
        )

    def sample_transport(self, eth_stall_cycles: int, kp_wait_cycles: int) -> None:
        """REQ-TX-1: whether the output saw backpressure and the input waited, this run."""
        self._sample(
            "transport",
            eth_stall="some" if eth_stall_cycles else "none",
            kp_wait="some" if kp_wait_cycles else "none",
        )

    def sample_hardened(
        self,
        hw_variant: int,
        ecc_corrected: int | None,
        tmr_mismatch: int | None,
        scrub_passes: int | None,
    ) -> bool:
        """REQ-HARD-7 registers as last read (None: never read, not sampled); nothing is
        sampled on the base build (HW_VARIANT 0)."""
        v = variant_bin(int(hw_variant))
        if v is None:
            return False

        def nz(x: int | None) -> str | None:
            return None if x is None else _nz(int(x))

        self._sample(
            "hardened",
            variant=v,
            ecc_corrected=nz(ecc_corrected),
            tmr_mismatch=nz(tmr_mismatch),
            scrub_passes=nz(scrub_passes),
        )
        return True

    def sample_campaign(self, rows: Iterable[dict[str, Any]]) -> int:
        """REQ-FI-4: one sample per injection (site_class, outcome); the rows sampled."""
        n = 0
        for r in rows:
            self._sample("campaign", site_class=str(r["site_class"]), outcome=str(r["outcome"]))
            n += 1
        return n

    def hits(self) -> dict[str, dict[str, int]]:
        """Group -> bin name -> hits, of this run so far."""
        return {g: {b["name"]: b["hits"] for b in cg["bins"]} for g, cg in groups_from_db()}

    def export(self, path: Path) -> Path:
        """Write this run's database (cocotb-coverage XML)."""
        path.parent.mkdir(parents=True, exist_ok=True)
        cc.coverage_db.export_to_xml(str(path))
        return path


def run_file_name(env: dict[str, str] | None = None) -> str:
    """A file name unique to one cocotb job: testcase, parameters, seed, process."""
    e = os.environ if env is None else env
    test = e.get("COCOTB_TEST_FILTER", "") or e.get("TESTCASE", "") or "run"
    test = re.sub(r"[^A-Za-z0-9_]+", "", test.rsplit(".", 1)[-1]) or "run"
    params = json.loads(e.get(PARAMS_ENV, "{}") or "{}")
    shape = "_".join(f"{k}{v}" for k, v in sorted(params.items())) or "default"
    seed = e.get("COCOTB_RANDOM_SEED") or e.get("RANDOM_SEED") or "0"
    return f"{test}.{shape}.s{seed}.{os.getpid()}.xml"


def export_run(cov: FunctionalCoverage, name: str | None = None) -> Path | None:
    """Write the run's database into $SIFTQUAL_COVERAGE_DIR; None when it is not set.

    Never overwrites: a second export of one process under the same name (the
    testcases of one cocotb run share filter, parameters, seed and pid) gets
    ``<name>.2.xml``, ``<name>.3.xml``, ...
    """
    folder = os.environ.get(COVERAGE_DIR_ENV)
    if not folder:
        return None
    path = Path(folder) / (name or run_file_name())
    stem, n = path.name.removesuffix(".xml"), 2
    while path.exists():
        path = path.with_name(f"{stem}.{n}.xml")
        n += 1
    return cov.export(path)


# ---- the run's covergroups as documents ----------------------------------------------------


def group_entry(group: str, bins: list[dict[str, Any]]) -> dict[str, Any]:
    """One covergroup's document: its requirements, coverage fraction, bins and holes."""
    covered = sum(b["covered"] for b in bins)
    return {
        "name": group,
        "requirements": requirements_of(group) if group in GROUPS else [],
        "coverage": round(covered / len(bins), 4) if bins else 0.0,
        "bins": bins,
        "holes": [b["name"] for b in bins if not b["covered"]],
    }


def groups_from_db(
    groups: dict[str, tuple[tuple[str, ...], dict[str, tuple[str, ...]]]] = GROUPS,
    crosses: dict[str, dict[str, tuple[str, str]]] = CROSSES,
) -> list[tuple[str, dict[str, Any]]]:
    """Every covergroup of ``groups`` in this process's coverage_db, in their order."""
    out = []
    for group in groups:
        bins = []
        for item in [*groups[group][1], *crosses.get(group, {})]:
            obj = cc.coverage_db[f"{ROOT}.{group}.{item}"]
            for key, hits in obj.detailed_coverage.items():
                label = "/".join(key) if isinstance(key, tuple) else str(key)
                bins.append(
                    {
                        "name": f"{item}.{label}",
                        "hits": int(hits),
                        "at_least": int(obj.at_least),
                        "covered": int(hits) >= int(obj.at_least),
                    }
                )
        out.append((group, group_entry(group, bins)))
    return out
