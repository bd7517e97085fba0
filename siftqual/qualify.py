"""`make qualify`: the main job on bundled real images, ending in the report.

First the model path (:func:`model_path`), as a user would run it: the
camera simulator writes GVSP captures of real photographs, the model runs on
those pcap files and writes its output files, and the matches read back from
``matches.jsonl`` are judged against ground truth next to OpenCV SIFT on the
same frames; a capture with malformed packets shows the receiver's counters
and flags.

Then the steps (:func:`qualify`), each a ``siftqual`` (or pytest) command a
user can run alone, as a subprocess, its output under one folder, its
command, duration and exit status recorded in ``commands.json`` (the
report's configuration identification lists them): the smoke regression on
both flight variants with coverage, the block regression, the SEU campaigns,
the qualification tests, the quick synthesis, the coverage merge and
closure, and the certification report.  A failing step does not stop the
job: the report shows what failed.  The exit status is 0 only when every
step succeeded and the report's verdict is a pass.  Each step's time and the
total are printed as the job goes and in a table at its end.
"""

from __future__ import annotations

import json
import shlex
import signal
import sys
import threading
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

from siftqual.bench import datasets, quality, speed
from siftqual.camera.capture import images_to_pcap
from siftqual.ground.paths import REPO_ROOT
from siftqual.ground.step_pool import Command, Step, StepLog, run_steps
from siftqual.model.config import PipelineConfig
from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey
from siftqual.model.run import run_capture

QUICK_PHOTOS = ("astronaut", "chelsea", "camera")
#: Faults shown in the robustness capture: frame index -> classes.
ROBUSTNESS_FAULTS = {1: ["packet_id_gap"], 2: ["bad_ip_checksum", "wrong_port"], 3: ["truncated"]}


def _matches_of(out_dir: Path, frame: int) -> np.ndarray:
    """x, y, prev_x, prev_y of one frame's matches, read back from matches.jsonl."""
    rows = []
    with open(out_dir / "matches.jsonl") as f:
        for line in f:
            m = json.loads(line)
            if m["frame"] == frame:
                rows.append((m["x"], m["y"], m["prev_x"], m["prev_y"]))
    return np.array(rows, np.float64).reshape(-1, 4)


def _grey(rgb: np.ndarray) -> np.ndarray:
    return rgb_to_grey(demosaic_rggb(datasets.mosaic_rggb(rgb)))


def _pair(
    root: Path, dataset: str, name: str, f0: np.ndarray, f1: np.ndarray, judge: quality.Judge
) -> dict:
    """Camera -> pcap -> model -> matches.jsonl -> judged, next to OpenCV."""
    h, w = f0.shape[:2]
    cfg = PipelineConfig(width=w, height=h)
    d = root / f"{dataset}_{name}"
    d.mkdir(parents=True, exist_ok=True)
    images_to_pcap([f0, f1], d / "cam.pcap", cfg)
    t0 = time.perf_counter()
    run = run_capture(d / "cam.pcap", d / "model", cfg)
    seconds = time.perf_counter() - t0
    model = quality.score(*judge(_matches_of(d / "model", 1)))
    cv_xy, _, cv_kp = quality.opencv_xy(_grey(f0), _grey(f1))
    cv = quality.score(*judge(cv_xy))
    return {
        "dataset": dataset,
        "name": name,
        "size": [w, h],
        "model": model.to_dict(),
        "opencv": cv.to_dict(),
        "model_keypoints": run.frames[1]["kp_in"],
        "model_stored": run.frames[1]["kp_stored"],
        "opencv_keypoints": cv_kp,
        "model_seconds": round(seconds, 3),
    }


def _robustness(root: Path) -> dict:
    """A short capture with malformed packets: counters, flags, frames kept."""
    cfg = PipelineConfig(width=320, height=240)
    photos = [datasets.fit(datasets.load_photo(n), 320, 240) for n in ("astronaut",) * 5]
    d = root / "robustness"
    d.mkdir(parents=True, exist_ok=True)
    images_to_pcap(photos, d / "cam.pcap", cfg, faults=ROBUSTNESS_FAULTS)
    run = run_capture(d / "cam.pcap", d / "model", cfg)
    errors = {k: v for k, v in run.status.items() if k.startswith("rx_") and v}
    return {
        "faults": {str(k): v for k, v in ROBUSTNESS_FAULTS.items()},
        "frames_in": len(photos),
        "frames_out": len(run.frames),
        "frame_flags": [f["flag_names"] for f in run.frames],
        "counters": errors,
    }


def model_path(out: Path, quick: bool = False, log: StepLog | None = None) -> int:
    """The model path on real images; print the summary; 0 when every stage ran.

    The summary is printed in one piece (``log``: beside other steps' lines).
    """
    out.mkdir(parents=True, exist_ok=True)
    photos = QUICK_PHOTOS if quick else datasets.HOMOGRAPHY_PHOTOS
    pairs = []
    for name in photos:
        p = datasets.make_homography_pair(name)
        pairs.append(
            _pair(out, "homography", name, p.frame0, p.frame1, quality.homography_judge(p.hs))
        )
    for name in () if quick else datasets.HELD_OUT_PHOTOS:
        p = datasets.make_homography_pair(name)
        pairs.append(
            _pair(out, "held-out", name, p.frame0, p.frame1, quality.homography_judge(p.hs))
        )
    sp = datasets.make_stereo_pair()
    pairs.append(
        _pair(out, "stereo", sp.name, sp.left, sp.right, quality.stereo_judge(sp.disparity))
    )
    robust = _robustness(out)
    timing = speed.measure(repetitions=3)
    lines: list[str] = []
    summary = {"pairs": pairs, "robustness": robust, "speed": timing.to_dict()}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")

    lines.append(
        "siftqual qualify: camera simulator -> GVSP pcap -> reference model -> matches.jsonl"
    )
    hdr = f"{'pair':28s} {'size':>8s} {'kp':>5s} {'model matches':>13s} {'prec':>6s}"
    lines.append(hdr + f" {'OpenCV matches':>14s} {'prec':>6s} {'model s':>8s}")
    for dataset in ("homography", "held-out", "stereo"):
        rows = [p for p in pairs if p["dataset"] == dataset]
        if not rows:
            continue
        for p in rows:
            m, c = p["model"], p["opencv"]
            lines.append(
                f"{dataset + ':' + p['name']:28s} {p['size'][0]:>4d}x{p['size'][1]:<3d} "
                f"{p['model_keypoints']:>5d} {m['matches']:>13d} {_f(m['precision'])} "
                f"{c['matches']:>14d} {_f(c['precision'])} {p['model_seconds']:>8.2f}"
            )
        agg_m = _agg(rows, "model")
        agg_c = _agg(rows, "opencv")
        lines.append(
            f"{dataset + ' (all)':28s} {'':8s} {'':5s} {agg_m[1]:>13d} {_f(agg_m[2])} "
            f"{agg_c[1]:>14d} {_f(agg_c[2])}"
        )
    lines.append(
        f"robustness: {robust['frames_in']} frames in, {robust['frames_out']} out; "
        f"flags {robust['frame_flags']}; counters {robust['counters']}"
    )
    lines.append(speed.format_table(timing))
    lines.append(f"summary: {out / 'summary.json'}")
    (log or StepLog()).say("\n".join(lines))
    return 0


def _agg(rows: list[dict], method: str) -> tuple[int, int, float | None]:
    correct = sum(r[method]["correct"] for r in rows)
    n = sum(r[method]["matches"] for r in rows)
    return correct, n, (correct / n if n else None)


def _f(v: float | None) -> str:
    return f"{v:6.3f}" if v is not None else "     -"


#: The campaign shape of the qualify job: small frames so that both variants'
#: builds and a few hundred injections fit the 20-minute budget.  `make bench`
#: and the evidence in fault_injection/README.md use the full 2048x1088 shape.
CAMPAIGN_SHAPE = ["--size", "512x384", "--feature-limit", "60", "--limit-max", "64"]
#: The campaigns: (database name, variant, injections, extra options).  3,000 clean
#: hardened injections are what a one-sided 95 % upper bound below 0.1 % needs
#: (REQ-FI-6, the hardened zero-claim).  The base campaign samples sites by bit, so
#: 97 % of it lands in the ring buffer; the control and configuration campaigns give
#: those few flops a sample of their own (their crash, hang and latent outcomes: the
#: FSM state bits that crash are a few of the control state's bits, so the control
#: campaign needs some thousands to meet them, 6 crashes in 3,000 at seed 2), and
#: the double-bit campaign shows the hardened RAMs (ring buffer and match FIFO) flag
#: what SECDED cannot correct.
CAMPAIGNS: list[tuple[str, str, int, list[str]]] = [
    ("base", "base", 600, []),
    ("base-control", "base", 3000, ["--sites", "control"]),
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
#: The synthesis runs (quick: LimitMax 64, ABC's area LUT mapper on NG-Ultra): the
#: Kintex-7 base build against the paper's Table 3, and the NG-Ultra flight target
#: with its hardening overhead.  The XC7 hardened run (abc9 alone takes about 4
#: minutes on it) is in the README's full table.  The NG-Ultra hardened run is a step
#: of its own (6 minutes), the two base runs another, and the table step after them
#: finds both in Yosys's result cache (build/synth) and only writes synth.json.
SYNTH_RUNS = ("ng-ultra:hardened", "xc7k410t:base", "ng-ultra:base")
SYNTH_SPLIT = (SYNTH_RUNS[:1], SYNTH_RUNS[1:])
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


def _siftqual(*args: str) -> list[str]:
    return [sys.executable, "-m", "siftqual.cli", *args]


def _cmd(name: str, argv: list[str], log: Path, **kw: object) -> Command:
    shown = kw.pop("shown", None) or shlex.join(
        ["siftqual", *argv[3:]] if argv[:3] == _siftqual() else argv
    )
    return Command(name, argv, log, shown=str(shown), **kw)  # type: ignore[arg-type]


#: The order the step pool takes ready steps in: about the longest first (seconds
#: of a clean-clone run on two cores), so that the two slots end together.
LONGEST_FIRST = (
    "synthesis (ng-ultra:hardened)",  # 247 (ABC's area mapper; YoWASP's first compile in it)
    "smoke regression (hardened)",  # 217
    "block regression (base)",  # 203 (14 coverage builds)
    "smoke regression (base)",  # 135
    "synthesis (xc7k410t:base, ng-ultra:base)",  # 156
    "qualification tests",  # 200 (the fault-injection harness builds in it)
    "SEU campaign",  # 298 in all, two chains (base, control, configuration: 212)
    "synthesis (quick)",  # the table from the cache
    "campaigns side by side",
)


def _longest_first(cmd: Command) -> int:
    return next(i for i, p in enumerate(LONGEST_FIRST) if cmd.name.startswith(p))


#: Steps run two at once on the two cores, each with one worker: a step's serial
#: parts (Verilator front ends, Yosys, golden runs) no longer leave a core idle.
SLOTS = 2


def _campaign_dbs(out: Path) -> list[Path]:
    return [out / "campaigns" / f"{name}.sqlite" for name, *_ in CAMPAIGNS]


def plan(out: Path, pytests: list[str]) -> list[Command]:
    """The job's independent steps into ``out``, in the order the pool takes them."""
    logs = out / "logs"
    func_runs = out / "coverage" / "functional-runs"
    camp = out / "campaigns"
    dbs = _campaign_dbs(out)
    synth_parts = [f"synthesis ({', '.join(runs)})" for runs in SYNTH_SPLIT]
    work: list[Command] = [
        _cmd(
            synth_parts[0],
            _siftqual("synth", "--quick", *(a for r in SYNTH_SPLIT[0] for a in ("--run", r))),
            logs / "synth-hardened.log",
        )
    ]
    for variant in SMOKE_VARIANTS[::-1]:
        work.append(
            _cmd(
                f"smoke regression ({variant})",
                _siftqual(
                    *("regress", "--profile", "smoke", "-j", "1", "--coverage"),
                    *("--variant", variant, "--no-rerun", "--batch"),
                    *("--out", str(out / "regress" / variant)),
                ),
                logs / f"regress-{variant}.log",
                env={"SIFTQUAL_COVERAGE_DIR": str(func_runs / variant)},
            )
        )
    work.append(
        _cmd(
            "block regression (base)",
            _siftqual(
                "regress",
                *(a for e in BLOCK_ENTRIES for a in ("--test", e)),
                *("--seeds", "1", "-j", "1", "--coverage", "--no-rerun", "--batch"),
                *("--out", str(out / "regress" / "blocks")),
            ),
            logs / "regress-blocks.log",
        )
    )
    for k, ((name, variant, n, extra), db) in enumerate(zip(CAMPAIGNS, dbs, strict=True)):
        work.append(
            _cmd(
                f"SEU campaign ({name})",
                _siftqual(
                    *("campaign", "--variant", variant, *extra, "--n", str(n)),
                    *("--seed", str(k + 1), *CAMPAIGN_SHAPE, "--db", str(db), "-j", "1"),
                    "--quiet",
                ),
                logs / f"campaign-{name}.log",
                # A variant's campaigns one after another: the first builds its harness.
                after=tuple(f"SEU campaign ({c[0]})" for c in CAMPAIGNS[:k] if c[1] == variant),
            )
        )
    work.append(
        _cmd(
            synth_parts[1],
            _siftqual(
                *("synth", "--quick", "--jobs", "1"),
                *(a for r in SYNTH_SPLIT[1] for a in ("--run", r)),
            ),
            logs / "synth-base.log",
        )
    )
    work.append(
        _cmd(
            "synthesis (quick)",
            _siftqual(
                "synth",
                "--quick",
                *(a for r in SYNTH_RUNS for a in ("--run", r)),
                *("--jobs", "1", "--json", str(out / "synth" / "synth.json")),
            ),
            logs / "synth.log",
            after=tuple(synth_parts),
        )
    )
    junit = out / "pytest" / "junit.xml"
    work.append(
        _cmd(
            f"qualification tests ({len(pytests)} pytest tests of the testplan)",
            [
                *(sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"),
                *(f"--junitxml={junit}", *pytests),
            ],
            logs / "pytest.log",
            shown=f"pytest -q --junitxml={junit} "
            f"<the {len(pytests)} pytest tests under 'tests:' in coverage/testplan.yaml>",
        )
    )
    work.append(
        _cmd(
            "campaigns side by side",
            _siftqual("campaign-report", *map(str, dbs), "-o", str(camp)),
            logs / "campaign-report.log",
            after=tuple(f"SEU campaign ({c[0]})" for c in CAMPAIGNS),
        )
    )
    return sorted(work, key=_longest_first)


def qualify(out: Path, quick: bool = False) -> int:
    """Run the model path and every step into ``out``; print the report's path."""
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    logs = out / "logs"
    log = StepLog()
    pytests = qualification_pytests()
    func_runs = out / "coverage" / "functional-runs"
    regress_dirs = [out / "regress" / v for v in (*SMOKE_VARIANTS, "blocks")]
    camp = out / "campaigns"
    dbs = _campaign_dbs(out)
    for name, *_ in CAMPAIGNS:
        for p in camp.glob(f"{name}.*"):
            p.unlink()
    junit = out / "pytest" / "junit.xml"
    work = plan(out, pytests)
    steps: list[Step] = []
    stop = threading.Event()
    # SIGTERM (a CI timeout, `kill`) unwinds like Ctrl-C, through the finally below.
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))
    pool = threading.Thread(
        target=lambda: steps.extend(run_steps(work, SLOTS, log, REPO_ROOT, stop)), daemon=True
    )
    pool.start()
    try:
        # The model path beside the first two steps (numpy and OpenCV, in this process).
        t0 = log.now()
        log.say("qualify: model path on real images")
        try:
            status = model_path(out / "model", quick, log)
        except Exception as exc:  # a failed step: recorded, shown, the job goes on
            log.say(f"qualify: model path failed: {type(exc).__name__}: {exc}")
            status = 1
        model = Step(
            "model path", "siftqual qualify (model path)", round(log.now() - t0, 1), status
        )
        log.say(f"qualify: model path: exit {status} in {model.seconds:.0f} s")
        pool.join()
    finally:  # interrupted (Ctrl-C, SIGTERM): the running steps are killed, not orphaned
        stop.set()
        pool.join()
    steps.insert(0, model)

    cov = out / "coverage"
    closure_step = "coverage closure"
    merges = [
        _cmd(
            "functional coverage merge",
            _siftqual(
                *("coverage", "merge", str(func_runs), "-o", str(cov)),
                *(a for db in dbs for a in ("--campaign", str(db))),
            ),
            logs / "coverage-merge.log",
        ),
        _cmd(
            "code coverage merge",
            _siftqual(
                *("coverage", "code", *(str(d / "coverage") for d in regress_dirs)),
                *("-o", str(cov / "code")),
            ),
            logs / "coverage-code.log",
        ),
        _cmd(
            closure_step,
            _siftqual(
                *("coverage", "closure"),
                *("--testplan", str(REPO_ROOT / "coverage" / "testplan.yaml")),
                *("--junit", *(str(d / "junit.xml") for d in regress_dirs), str(junit)),
                *("--functional", str(cov / "functional.json")),
                *("--code", str(cov / "code" / "summary.json")),
                *("--waivers", str(REPO_ROOT / "coverage" / "waivers.yaml")),
                *("-o", str(cov / "closure.json")),
            ),
            logs / "coverage-closure.log",
            after=("functional coverage merge", "code coverage merge"),
        ),
    ]
    steps += run_steps(merges, SLOTS, log, REPO_ROOT)
    closure = next(s.status for s in steps if s.step == closure_step)
    (out / "commands.json").write_text(json.dumps([asdict(s) for s in steps], indent=1) + "\n")
    report_cmd = _cmd(
        "certification report",
        _siftqual("report", "-o", str(out / "report"), "--from", str(out)),
        logs / "report.log",
    )
    steps += run_steps([report_cmd], 1, log, REPO_ROOT)
    report = steps[-1].status
    (out / "commands.json").write_text(json.dumps([asdict(s) for s in steps], indent=1) + "\n")
    total = log.now()
    print()
    print(f"{'step':44} {'exit':>4} {'start s':>8} {'s':>7}")
    for s in steps:
        print(f"{s.step[:44]:44} {s.status:4d} {s.start:8.0f} {s.seconds:7.1f}")
    busy = sum(s.seconds for s in steps)
    print(f"{'total (wall)':44} {'':4} {'':8} {total:7.1f}")
    print(f"{'sum of the steps (two at once)':44} {'':4} {'':8} {busy:7.1f}")
    verdict = None
    summary = out / "report" / "summary.json"
    if summary.is_file():
        verdict = json.loads(summary.read_text()).get("verdict")
    print(f"verdict: {verdict}; closure exit {closure}")
    print(f"report: {out / 'report' / 'report.html'}")
    print(f"report: {out / 'report' / 'report.pdf'}")
    ok = all(s.status == 0 for s in steps) and report == 0 and verdict == "pass"
    return 0 if ok else 1
