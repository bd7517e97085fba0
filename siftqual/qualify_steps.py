"""The steps of `make qualify`, each a command a user can run alone.

Every step is a ``siftqual`` (or pytest) command line run as a subprocess,
its output under one folder, its command, duration and exit status recorded
in ``commands.json`` (the report's configuration identification lists
them).  A failing step does not stop the job: the report shows what failed.
The exit status is 0 only when every step succeeded and the report's verdict
is a pass.
"""

from __future__ import annotations

import json
import os
import shlex
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from siftqual.ground.paths import REPO_ROOT

#: The campaign shape of the qualify job: small frames so that both variants'
#: builds and a few hundred injections fit the 20-minute budget.  `make bench`
#: and the evidence in fault_injection/README.md use the full 2048x1088 shape.
CAMPAIGN_SHAPE = ["--size", "512x384", "--feature-limit", "60", "--limit-max", "64"]
#: The campaigns: (database name, variant, injections, extra options).  3,000 clean
#: hardened injections are what a one-sided 95 % upper bound below 0.1 % needs
#: (REQ-FI-6, the hardened zero-claim).  The base campaign samples sites by bit, so
#: 97 % of it lands in the ring buffer; the control and configuration campaigns give
#: those few flops a sample of their own (their crash, hang and latent outcomes), and
#: the double-bit campaign shows the hardened RAMs (ring buffer and match FIFO) flag
#: what SECDED cannot correct.
CAMPAIGNS: list[tuple[str, str, int, list[str]]] = [
    ("base", "base", 600, []),
    ("base-control", "base", 600, ["--sites", "control"]),
    ("base-configuration", "base", 300, ["--sites", "configuration"]),
    ("hardened", "hardened", 3000, ["--protection", "tmr", "ecc"]),
    (
        "hardened-mbu",
        "hardened",
        300,
        [
            *("--sites", "memory", "descriptor", "--protection", "ecc"),
            *("--model", "mbu", "--mbu-width", "2"),
        ],
    ),
]
#: Variants the smoke regression runs.  They are the two flight candidates; the
#: tmr-only and ecc-only builds are design-space points whose equivalence and upset
#: tests run in make test (test_match_top_harness) and the nightly profile
#: (`siftqual regress --profile nightly --variant tmr|ecc`): leaving them out keeps
#: the job within its 20 minutes on two cores.
SMOKE_VARIANTS = ("base", "hardened")
#: The synthesis runs (quick, LimitMax 64): the Kintex-7 base build against the
#: paper's Table 3, and the NG-Ultra flight target with its hardening overhead.  The
#: longest run first, so two Yosys processes finish together.  The XC7 hardened run
#: (abc9 alone takes about 4 minutes on it) is in the README's full table.
SYNTH_RUNS = ("ng-ultra:hardened", "xc7k410t:base", "ng-ultra:base")
#: Block-level testlist entries (nightly profile, one seed) run for their code
#: coverage: they drive each block's inputs beyond what match_top's streams reach
#: (32-bit counter carries and saturation, the adder tree's widest sums, a full FIFO,
#: eth_udp_tx's length-mismatch and padding paths).  The blocks' RTL is the same in
#: every variant but for its TMR copies, so they run on the base build.
BLOCK_ENTRIES = (
    "regs",
    "tx",
    "eth_udp_tx",
    "l1_dist",
    "fifo",
    "bank_ram",
    "ecc_ram",
    "secded_enc",
    "secded_dec",
    "engine_all",
)


def qualification_pytests() -> list[str]:
    """The pytest node IDs the testplan's ``tests`` name (the qualification evidence)."""
    from siftqual.coverage.testplan import TESTPLAN, load_testplan

    ids: list[str] = []
    for e in load_testplan(TESTPLAN):
        for t in e.tests:
            if t.startswith("pytest:"):
                ids.append(t.removeprefix("pytest:"))
    return list(dict.fromkeys(ids))


@dataclass
class Step:
    step: str
    command: str
    seconds: float
    status: int


def _siftqual(*args: str) -> list[str]:
    return [sys.executable, "-m", "siftqual.cli", *args]


def _run(
    steps: list[Step],
    name: str,
    argv: list[str],
    log: Path,
    env: dict | None = None,
    shown: str | None = None,
) -> int:
    log.parent.mkdir(parents=True, exist_ok=True)
    if shown is None:
        shown = shlex.join(["siftqual", *argv[3:]] if argv[:3] == _siftqual() else argv)
    print(f"qualify: {name}: {shown}", flush=True)
    t0 = time.perf_counter()
    with open(log, "w") as f:
        r = subprocess.run(
            argv,
            stdout=f,
            stderr=subprocess.STDOUT,
            cwd=REPO_ROOT,
            env={**os.environ, **(env or {})},
        )
    dt = time.perf_counter() - t0
    steps.append(Step(name, shown, round(dt, 1), r.returncode))
    print(f"qualify: {name}: exit {r.returncode} in {dt:.0f} s (log {log})", flush=True)
    return r.returncode


def run_all(out: Path, quick: bool = False) -> int:
    """Run every step into ``out``; print the report's path."""
    from siftqual.qualify import model_path

    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    logs = out / "logs"
    steps: list[Step] = []
    t_all = time.perf_counter()

    t0 = time.perf_counter()
    print("qualify: model path on real images", flush=True)
    status = model_path(out / "model", quick)
    steps.append(
        Step(
            "model path",
            "siftqual qualify (model path)",
            round(time.perf_counter() - t0, 1),
            status,
        )
    )

    # After the campaigns: the fault-injection tests reuse their builds.
    pytests = qualification_pytests()
    func_runs = out / "coverage" / "functional-runs"
    for variant in SMOKE_VARIANTS:
        _run(
            steps,
            f"smoke regression ({variant})",
            _siftqual(
                "regress",
                "--profile",
                "smoke",
                "-j",
                "2",
                "--coverage",
                "--variant",
                variant,
                "--no-rerun",
                "--out",
                str(out / "regress" / variant),
            ),
            logs / f"regress-{variant}.log",
            env={"SIFTQUAL_COVERAGE_DIR": str(func_runs / variant)},
        )
    _run(
        steps,
        "block regression (base)",
        _siftqual(
            "regress",
            *(a for e in BLOCK_ENTRIES for a in ("--test", e)),
            "--seeds",
            "1",
            "-j",
            "2",
            "--coverage",
            "--no-rerun",
            "--out",
            str(out / "regress" / "blocks"),
        ),
        logs / "regress-blocks.log",
    )
    regress_dirs = [out / "regress" / v for v in (*SMOKE_VARIANTS, "blocks")]
    camp = out / "campaigns"
    dbs: list[Path] = []
    for name, variant, n, extra in CAMPAIGNS:
        db = camp / f"{name}.sqlite"
        for p in camp.glob(f"{name}.*"):
            p.unlink()
        _run(
            steps,
            f"SEU campaign ({name})",
            _siftqual(
                "campaign",
                "--variant",
                variant,
                *extra,
                "--n",
                str(n),
                "--seed",
                str(len(dbs) + 1),
                *CAMPAIGN_SHAPE,
                "--db",
                str(db),
                "-j",
                "2",
                "--quiet",
            ),
            logs / f"campaign-{name}.log",
        )
        dbs.append(db)
    _run(
        steps,
        f"qualification tests ({len(pytests)} pytest tests of the testplan)",
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-n",
            "2",
            "--dist",
            "loadgroup",
            "-p",
            "no:cacheprovider",
            f"--junitxml={out / 'pytest' / 'junit.xml'}",
            *pytests,
        ],
        logs / "pytest.log",
        shown=f"pytest -q -n 2 --dist loadgroup --junitxml={out / 'pytest' / 'junit.xml'} "
        f"<the {len(pytests)} pytest tests under 'tests:' in coverage/testplan.yaml>",
    )
    _run(
        steps,
        "campaigns side by side",
        _siftqual("campaign-report", *map(str, dbs), "-o", str(camp)),
        logs / "campaign-report.log",
    )
    _run(
        steps,
        "synthesis (quick)",
        _siftqual(
            "synth",
            "--quick",
            *(a for r in SYNTH_RUNS for a in ("--run", r)),
            "--json",
            str(out / "synth" / "synth.json"),
        ),
        logs / "synth.log",
    )
    cov = out / "coverage"
    _run(
        steps,
        "functional coverage merge",
        _siftqual(
            "coverage",
            "merge",
            str(func_runs),
            "-o",
            str(cov),
            *(a for db in dbs for a in ("--campaign", str(db))),
        ),
        logs / "coverage-merge.log",
    )
    _run(
        steps,
        "code coverage merge",
        _siftqual(
            "coverage",
            "code",
            *(str(d / "coverage") for d in regress_dirs),
            "-o",
            str(cov / "code"),
        ),
        logs / "coverage-code.log",
    )
    closure = _run(
        steps,
        "coverage closure",
        _siftqual(
            "coverage",
            "closure",
            "--testplan",
            str(REPO_ROOT / "coverage" / "testplan.yaml"),
            "--junit",
            *(str(d / "junit.xml") for d in regress_dirs),
            str(out / "pytest" / "junit.xml"),
            "--functional",
            str(cov / "functional.json"),
            "--code",
            str(cov / "code" / "summary.json"),
            "--waivers",
            str(REPO_ROOT / "coverage" / "waivers.yaml"),
            "-o",
            str(cov / "closure.json"),
        ),
        logs / "coverage-closure.log",
    )
    steps.append(Step("total so far", "", round(time.perf_counter() - t_all, 1), 0))
    (out / "commands.json").write_text(json.dumps([asdict(s) for s in steps[:-1]], indent=1) + "\n")
    report = _run(
        steps,
        "certification report",
        _siftqual("report", "-o", str(out / "report"), "--from", str(out)),
        logs / "report.log",
    )
    (out / "commands.json").write_text(
        json.dumps([asdict(s) for s in steps if s.step != "total so far"], indent=1) + "\n"
    )
    total = time.perf_counter() - t_all
    print()
    print(f"{'step':36} {'exit':>4} {'s':>7}")
    for s in steps:
        if s.step != "total so far":
            print(f"{s.step:36} {s.status:4d} {s.seconds:7.1f}")
    print(f"{'total':36} {'':4} {total:7.1f}")
    verdict = None
    summary = out / "report" / "summary.json"
    if summary.is_file():
        verdict = json.loads(summary.read_text()).get("verdict")
    print(f"verdict: {verdict}; closure exit {closure}")
    print(f"report: {out / 'report' / 'report.html'}")
    print(f"report: {out / 'report' / 'report.pdf'}")
    ok = all(s.status == 0 for s in steps) and report == 0 and verdict == "pass"
    return 0 if ok else 1
