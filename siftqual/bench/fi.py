"""Fault-injection throughput: injections per hour on this machine.

The issue-5 workload: the matching core at LimitMax 512 on three 2048x1088
real-image frames with 490 features stored each, single-bit upsets drawn
uniformly over every bit of the variant, ``jobs`` harness processes.  The
base and hardened variants run one after the other in the same call, so
their figures share the machine's load.  Builds and golden runs are made
before the clock starts (they are once per variant, not per injection).
"""

from __future__ import annotations

import time
from collections import Counter
from pathlib import Path

from siftqual.fault_injection.campaign import CampaignSpec, execute, prepare
from siftqual.ground.paths import REPO_ROOT

#: The campaign throughput target on a 2-core machine.
TARGET_PER_HOUR = 10_000


def measure(variant: str = "base", n: int = 400, jobs: int = 2, seed: int = 1) -> dict:
    """Run ``n`` injections of a fresh campaign; its throughput and outcome mix."""
    db = REPO_ROOT / "build" / "bench" / f"fi-{variant}.sqlite"
    for p in db.parent.glob(f"{db.name}*"):
        p.unlink()
    spec = CampaignSpec(variant=variant, n=n, seed=seed)
    prep = prepare(spec, db, resume=False)
    t0 = time.perf_counter()
    ran = execute(prep, jobs=jobs)
    seconds = time.perf_counter() - t0
    rows = prep.store.rows()
    prep.store.close()
    early = sum(r["early"] for r in rows)
    return {
        "variant": variant,
        "injections": ran,
        "jobs": jobs,
        "seconds": seconds,
        "per_hour": 3600.0 * ran / seconds,
        "target_per_hour": TARGET_PER_HOUR,
        "ratio_to_target": 3600.0 * ran / seconds / TARGET_PER_HOUR,
        "golden_cycles": prep.golden.cycles,
        "decided_early": early / max(1, len(rows)),
        "outcomes": dict(Counter(r["outcome"] for r in rows)),
        "database": str(Path(db)),
    }


def format_table(figs: list[dict]) -> str:
    lines = [
        f"{'variant':10} {'inj':>5} {'s':>7} {'per hour':>10} {'/target':>8} {'early':>6}  outcomes"
    ]
    for f in figs:
        mix = ", ".join(f"{k} {v}" for k, v in sorted(f["outcomes"].items()))
        lines.append(
            f"{f['variant']:10} {f['injections']:5d} {f['seconds']:7.1f} {f['per_hour']:10,.0f} "
            f"{f['ratio_to_target']:8.2f} {100 * f['decided_early']:5.0f}%  {mix}"
        )
    return "\n".join(lines)
