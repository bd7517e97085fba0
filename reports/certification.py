"""The certification report: inputs -> one :class:`Document` -> HTML, PDF, JSON, JUnit.

Structured like a space project's verification report (ECSS-Q-ST-60-02C /
ECSS-Q-ST-60-03C: verification control and traceability):

1. Document identification and scope
2. Configuration identification
3. Requirements traceability matrix (verification control document)
4. Regression results
5. Functional and code coverage
6. Fault-injection campaigns (dut/SPEC.md REQ-FI-6)
7. Synthesis resources
8. Performance
9. Waivers, open items and non-conformances

The verdict is "pass" only when there is no non-conformance (a failed
test or requirement, a violated zero-claim, a closure problem) and no open
item (a requirement not covered, a hole without waiver, an input not run).
"""

from __future__ import annotations

import datetime as _dt
import fnmatch
import re
from pathlib import Path
from typing import Any

from siftqual.ground.paths import REPO_ROOT
from siftqual.reports import plots
from siftqual.reports.collect import Inputs
from siftqual.reports.document import Document, Figure, Para, Section, Table

#: The build variants (siftqual/variants.py); a regression folder of another name
#: (regress/blocks) is block-level evidence, not a variant.
_VARIANTS = ("base", "tmr", "ecc", "hardened")


def _zero_claim_campaign(identity: dict[str, Any]) -> bool:
    """A campaign the zero-claims apply to: hardened, single-bit upsets, only sites the
    variant protects (REQ-HARD-1..6 promise nothing for a double-bit upset in one SECDED
    word or for the unprotected datapath of REQ-HARD-2)."""
    prot = set(identity.get("protections") or [])
    return (
        identity.get("variant") == "hardened"
        and identity.get("model", "sbu") == "sbu"
        and bool(prot)
        and prot <= {"tmr", "ecc"}
    )


#: The zero-claims of the hardened variant: one-sided 95 % upper bounds below this.
ZERO_CLAIM_LIMIT = 0.001
ZERO_CLAIM_CLASSES = ("sdc", "detected_uncorrectable")
#: Rows of a long list (code holes) shown before "... N more".
MAX_ROWS = 400
NOT_RUN = "not run"
NOT_RECORDED = "not recorded"
STATUS_WORD = {"pass": "pass", "fail": "fail", "not_covered": "not covered", "waived": "waived"}

SPEC = REPO_ROOT / "dut" / "SPEC.md"


def spec_requirements(spec: Path = SPEC) -> list[tuple[str, str]]:
    """(ID, short title) of every numbered requirement, in SPEC order."""
    text = spec.read_text()
    out: list[tuple[str, str]] = []
    for m in re.finditer(r"\*\*(REQ-[A-Z]+-\d+)\*\*\s*(.*?)(?:\n\n|$)", text, re.S):
        body = " ".join(m.group(2).split())
        t = re.match(r"\*([^*]+?)\*", body)
        title = t.group(1) if t else body.split(". ")[0]
        title = title.rstrip(".:, ")
        out.append((m.group(1), title if len(title) <= 90 else title[:89] + "..."))
    return out


def _method(req: dict[str, Any]) -> str:
    """The verification method (ECSS: test, analysis, review of design, inspection)."""
    if req.get("method"):
        return str(req["method"])
    rid = req["id"]
    methods = []
    if req.get("tests") or req.get("coverpoints"):
        methods.append("test")
    if rid.startswith(("REQ-FI-", "REQ-HARD-")) or rid == "REQ-SYS-2":
        methods.append("analysis")
    return ", ".join(methods) or "review of design"


def _f(x: float | None, fmt: str = ".2f", unit: str = "") -> str:
    return "-" if x is None else f"{x:{fmt}}{unit}"


def _ci(r: dict[str, Any]) -> str:
    return f"{100 * r['p']:.2f} % [{100 * r['lo']:.2f}, {100 * r['hi']:.2f}]"


class Builder:
    """Builds the document and gathers the figures of summary.json."""

    def __init__(self, inp: Inputs, config: dict[str, Any], out: Path) -> None:
        self.inp = inp
        self.config = config
        self.out = out
        self.figures_dir = out / "figures"
        self.ncr: list[dict[str, str]] = []  #: non-conformances
        self.open: list[dict[str, str]] = []  #: open items
        self.not_run: list[str] = []
        self.summary: dict[str, Any] = {"sections": {}}
        self.requirements: list[dict[str, Any]] = []
        self.junit: dict[str, list[dict[str, str]]] = {}  #: suite -> testcases
        self.plots: list[str] = []
        self.throughput: list[list[str]] = []

    # -- helpers --------------------------------------------------------
    def _missing(self, sec: Section, what: str, command: str) -> None:
        self.not_run.append(what)
        self.open.append({"kind": "input not run", "what": what, "detail": command})
        sec.add(Para(f"{what}: {NOT_RUN}. Produce it with: {command}", "notrun"))
        self.junit.setdefault("inputs", []).append(
            {"name": what, "status": "skipped", "message": NOT_RUN}
        )

    def _have(self, what: str) -> None:
        self.junit.setdefault("inputs", []).append({"name": what, "status": "pass", "message": ""})

    def _fig(self, sec: Section, path: Path | None, caption: str) -> None:
        if path is not None:
            sec.add(Figure(path, caption))
            self.plots.append(str(path.relative_to(self.out)))

    # -- sections -------------------------------------------------------
    def build(self) -> Document:
        cfg = self.config
        now = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
        rev = cfg["git"]["short"] or "no-git"
        doc = Document(
            title="siftqual verification report",
            subtitle="FPGA keypoint-matching core: verification control and traceability",
            doc_id=f"SIFTQUAL-VR-{rev}",
            revision=f"{rev}{' (work tree modified)' if cfg['git']['dirty'] else ''}, {now}",
            date=now,
            config_id=cfg["id"],
            verdict="",
            identity=[],
        )
        self.doc = doc
        s1 = doc.section("Document identification and scope")
        s2 = doc.section("Configuration identification")
        s3 = doc.section("Requirements traceability matrix")
        s4 = doc.section("Regression results")
        s5 = doc.section("Functional and code coverage")
        s6 = doc.section("Fault-injection campaigns")
        s7 = doc.section("Synthesis resources")
        s8 = doc.section("Performance")
        s9 = doc.section("Waivers, open items and non-conformances")
        self._configuration(s2)
        self._regression(s4)  # before the matrix: failed tests are NCRs either way
        self._requirements(s3)
        self._coverage(s5)
        self._campaigns(s6)
        self._synthesis(s7)
        self._performance(s8)
        self._waivers(s9)
        verdict = "fail" if self.ncr or self.open else "pass"
        doc.verdict = verdict
        self._scope(s1, verdict)
        doc.identity = [
            ("Document", doc.doc_id),
            ("Revision", doc.revision),
            ("Configuration", doc.config_id),
            ("Design under test", "match_top (dut/match), variants base and hardened"),
            ("Verdict", verdict),
            ("Non-conformances", str(len(self.ncr))),
            ("Open items", str(len(self.open))),
        ]
        return doc

    def _hole_waived(self, name: str) -> bool:
        """Whether the closure accepted hole ``name`` under a waiver."""
        holes = (self.inp.closure or {}).get("holes") or []
        return any(h.get("what") == name and h.get("waived") for h in holes)

    def _module_waived(self, module: str) -> bool:
        """Whether the closure names holes of ``module`` and accepted every one."""
        holes = [
            h
            for h in (self.inp.closure or {}).get("holes") or []
            if str(h.get("what", "")).startswith(f"code:{module}:")
        ]
        return bool(holes) and all(h.get("waived") for h in holes)

    def _scope(self, sec: Section, verdict: str) -> None:
        inp = self.inp
        variants = sorted(
            {r.variant for r in inp.regressions if r.variant in _VARIANTS}
            | {c["identity"]["variant"] for c in (inp.campaigns or {}).get("campaigns", [])}
            | {r["variant"] for r in (inp.synth or {}).get("results", [])}
        )
        sec.add(
            Para(
                "This report records the verification of the siftqual FPGA keypoint-matching "
                "core (match_top, dut/match) against its bit-level specification dut/SPEC.md: "
                "which requirement is verified by which method and evidence, the results of "
                "the regressions, coverage, single-event-upset campaigns and synthesis, and "
                "what remains open. It follows the structure of a space project's verification "
                "report (ECSS-Q-ST-60-02C / ECSS-Q-ST-60-03C: verification control, "
                "traceability, non-conformances)."
            ),
            Table(
                ["item", "value"],
                [
                    ["document", self.doc.doc_id],
                    ["revision of this report", self.doc.revision],
                    ["design under test", "match_top (two-bank nearest-neighbour matcher, TX)"],
                    ["specification", "dut/SPEC.md"],
                    ["variants in the evidence", ", ".join(variants) or NOT_RUN],
                    ["evidence folder", str(inp.root)],
                    ["inputs read", ", ".join(inp.found)],
                    ["inputs not run", ", ".join(self.not_run) or "none"],
                    ["verdict", verdict],
                ],
                widths=[1, 3],
            ),
        )
        rows = []
        for suite, cases in self.junit.items():
            n = {
                st: sum(1 for c in cases if c["status"] == st) for st in ("pass", "fail", "skipped")
            }
            waived = sum(1 for c in cases if c["status"] == "skipped" and c.get("waived"))
            if n["fail"]:
                word = "fail"
            elif n["skipped"] > waived:
                word = "open"
            else:
                word = "waived" if waived else "pass"
            rows.append(
                [suite, str(len(cases)), str(n["pass"]), str(n["fail"]), str(n["skipped"]), word]
            )
        sec.add(
            Table(
                ["evidence (junit.xml suite)", "checks", "pass", "fail", "skipped", "status"],
                rows,
                caption="Verification summary: skipped are requirements not covered or waived, "
                "holes, and inputs not run; a suite whose every skipped check is waived is "
                "'waived'; section 9 lists each.",
                status=5,
                widths=[3, 1, 1, 1, 1, 1],
            )
        )
        self.summary["sections"]["scope"] = {"variants": variants, "inputs": inp.found}

    def _configuration(self, sec: Section) -> None:
        cfg, inp = self.config, self.inp
        g = cfg["git"]
        s = sec.sub("Revision")
        s.add(
            Table(
                ["item", "value"],
                [
                    ["git revision", g["revision"] or NOT_RECORDED],
                    ["branch", g["branch"] or NOT_RECORDED],
                    [
                        "work tree modified (dirty)",
                        {None: "unknown", True: "yes", False: "no"}[g["dirty"]],
                    ],
                    ["configuration id", cfg["id"]],
                    ["host", cfg["host"]["platform"]],
                ],
                widths=[1, 3],
            )
        )
        if g["changed_files"]:
            s.add(Para("Modified tracked files: " + ", ".join(g["changed_files"]), "note"))
        sec.sub("Tool versions").add(
            Table(
                ["tool", "version", "role"],
                [[t["tool"], t["version"], t["role"]] for t in cfg["tools"]],
                widths=[2, 2, 3],
            )
        )
        sec.sub("RTL files (SHA-256)").add(
            Para(f"{len(cfg['rtl'])} files of the matching core (match.core); id {cfg['rtl_id']}."),
            Table(
                ["file", "SHA-256"], [[r["file"], r["sha256"]] for r in cfg["rtl"]], widths=[2, 4]
            ),
        )
        # Commands and seeds of every input.
        rows: list[list[str]] = []
        for r in inp.regressions:
            cmd = r.command or inp.command_of(f"regress/{r.variant}", ("regression", r.variant))
            seeds = sorted({x.get("seed") for x in (r.summary or {}).get("results", [])} - {None})
            rows.append([f"regress/{r.variant}", cmd or NOT_RECORDED, _seeds(seeds)])
        for c in (inp.campaigns or {}).get("campaigns", []):
            v = c["identity"]["variant"]
            cmd = inp.command_of("campaigns", ("campaign", v)) if inp.commands else None
            rows.append([f"campaign {c['label']}", cmd or NOT_RECORDED, str(c["identity"]["seed"])])
        if inp.campaigns is not None:
            cmd = inp.campaigns.get("command") or inp.command_of("campaigns", ("side by side",))
            rows.append(["campaigns/campaigns.json", cmd or NOT_RECORDED, "-"])
        for name, attr, folder, words in (
            ("synth/synth.json", "synth", "synth", ("synthesis",)),
            ("coverage/functional.json", "functional", "coverage", ("functional",)),
            ("coverage/code/summary.json", "code", "coverage/code", ("code coverage",)),
            ("coverage/closure.json", "closure", "coverage", ("closure",)),
            ("model/summary.json", "model", "model", ("model path",)),
            ("pytest/junit.xml", "pytest", "pytest", ("tests",)),
        ):
            if name in inp.found:
                data = getattr(inp, attr)
                cmd = data.get("command") if isinstance(data, dict) else None
                cmd = cmd or inp.command_of(folder, words)
                rows.append([name, str(cmd) if cmd else NOT_RECORDED, "-"])
        c = sec.sub("Commands and seeds of the evidence")
        c.add(Table(["input", "command", "seeds"], rows, widths=[2, 6, 1]))
        if inp.commands:
            c.add(
                Table(
                    ["step", "command", "seconds", "exit"],
                    [
                        [
                            str(s.get("step")),
                            str(s.get("command")),
                            _f(s.get("seconds"), ".1f"),
                            "pass" if s.get("status") == 0 else f"fail: {s.get('status')}",
                        ]
                        for s in inp.commands
                    ],
                    caption="The qualify job's steps (commands.json).",
                    status=3,
                    widths=[2, 6, 1, 1],
                )
            )
            for s in inp.commands:
                step = str(s.get("step"))
                if s.get("status") not in (0, None) and "report" not in step:
                    # Closure exits non-zero while holes remain: open, not non-conforming.
                    (self.open if "closure" in step else self.ncr).append(
                        {
                            "kind": "qualify step failed",
                            "what": str(s.get("step")),
                            "detail": f"exit {s.get('status')}: {s.get('command')}",
                        }
                    )
        else:
            c.add(Para(f"commands.json: {NOT_RECORDED} (the qualify job writes it).", "note"))
        self.summary["sections"]["configuration"] = {
            "git": g,
            "config_id": cfg["id"],
            "rtl_files": len(cfg["rtl"]),
            "tools": {t["tool"]: t["version"] for t in cfg["tools"]},
            "commands_recorded": sum(1 for r in rows if r[1] != NOT_RECORDED),
            "commands_not_recorded": sum(1 for r in rows if r[1] == NOT_RECORDED),
        }

    def _requirements(self, sec: Section) -> None:
        inp = self.inp
        spec = spec_requirements()
        titles = dict(spec)
        if inp.closure is not None:
            self._have("coverage/closure.json")
            reqs = list(inp.closure.get("requirements", []))
            known = {r["id"] for r in reqs}
            for rid, title in spec:  # the SPEC is the contract: none may be left out
                if rid not in known:
                    reqs.append(
                        {
                            "id": rid,
                            "title": title,
                            "tests": [],
                            "coverpoints": [],
                            "status": "not_covered",
                            "waiver": None,
                            "note": "absent from closure.json",
                        }
                    )
            source = "coverage/closure.json"
        else:
            self._missing(
                sec,
                "requirement closure (coverage/closure.json)",
                "siftqual coverage closure ... -o coverage/closure.json",
            )
            reqs = [
                {
                    "id": rid,
                    "title": t,
                    "tests": [],
                    "coverpoints": [],
                    "status": "not_covered",
                    "waiver": None,
                }
                for rid, t in spec
            ]
            source = "dut/SPEC.md only (no closure.json): every requirement not covered"
        rows = []
        counts = {"pass": 0, "fail": 0, "not_covered": 0, "waived": 0}
        for r in reqs:
            status = str(r.get("status", "not_covered"))
            counts[status] = counts.get(status, 0) + 1
            tests = r.get("tests") or []
            cps = r.get("coverpoints") or []
            ev = [f"{t.get('id')} ({t.get('status')})" for t in tests]
            ev += [f"cp {c.get('name')} {_f(c.get('percent'), '.0f', ' %')}" for c in cps]
            word = STATUS_WORD.get(status, status)
            title = r.get("title") or titles.get(r["id"], "")
            rows.append([r["id"], title, _method(r), "; ".join(ev) or "-", word])
            self.requirements.append(
                {"id": r["id"], "status": status, "method": _method(r), "waiver": r.get("waiver")}
            )
            msg = r.get("waiver") or r.get("note") or ""
            self.junit.setdefault("requirements", []).append(
                {
                    "name": r["id"],
                    "status": {"pass": "pass", "fail": "fail"}.get(status, "skipped"),
                    "message": f"{word}: {msg}" if msg else word,
                    "waived": status == "waived",
                }
            )
            if status == "fail":
                self.ncr.append(
                    {"kind": "requirement failed", "what": r["id"], "detail": "; ".join(ev)}
                )
            elif status == "not_covered":
                self.open.append(
                    {"kind": "requirement not covered", "what": r["id"], "detail": title}
                )
        sec.add(
            Para(
                f"Source: {source}. Every requirement of dut/SPEC.md with its verification "
                "method (ECSS: test, analysis, review of design, inspection), the evidence "
                "(regression tests and coverpoints) and its status."
            ),
            Para(
                "Status counts: "
                + ", ".join(f"{STATUS_WORD.get(k, k)} {v}" for k, v in counts.items())
                + "."
            ),
            Table(
                ["requirement", "title", "method", "evidence", "status"],
                rows,
                status=4,
                widths=[1.3, 3, 1.1, 3.6, 1],
            ),
        )
        if inp.closure is not None:
            for p in inp.closure.get("problems") or []:
                if "has no waiver" in str(p):
                    continue  # listed once per hole from closure.json's holes (section 9)
                self.open.append({"kind": "closure problem", "what": str(p), "detail": ""})
            if inp.closure.get("closed") is False:
                sec.add(
                    Para("closure.json: coverage closure is not reached (closed: false).", "note")
                )
        self.summary["sections"]["requirements"] = {"source": source, "total": len(reqs), **counts}

    def _regression(self, sec: Section) -> None:
        inp = self.inp
        per_variant = {}
        if not inp.regressions:
            self._missing(
                sec,
                "regression (regress/<variant>/)",
                "siftqual regress --profile smoke --variant base --out regress/base",
            )
        for r in inp.regressions:
            self._have(f"regress/{r.variant}")
            known = r.variant in _VARIANTS
            s = sec.sub(f"Variant {r.variant}" if known else f"Regression {r.variant}")
            summ = r.summary or {}
            counts = dict(summ.get("counts") or {})
            if not counts and r.junit:
                j = r.junit
                counts = {
                    "pass": j["tests"] - j["failures"] - j["errors"] - j["skipped"],
                    "fail": j["failures"],
                    "error": j["errors"],
                }
            results = summ.get("results") or []
            total = sum(counts.values())
            dur = summ.get("duration_s", r.junit["time"] if r.junit else None)
            s.add(
                Table(
                    ["item", "value"],
                    [
                        ["folder", str(r.folder)],
                        ["profile", str(summ.get("profile", NOT_RECORDED))],
                        ["executor", str(summ.get("executor", NOT_RECORDED))],
                        ["tests", str(total)],
                        *[[k, str(v)] for k, v in counts.items()],
                        ["wall time", _f(dur, ".1f", " s")],
                        ["junit.xml", "present" if r.junit else NOT_RUN],
                    ],
                    widths=[1, 3],
                )
            )
            by_test: dict[str, list[dict[str, Any]]] = {}
            for x in results:
                by_test.setdefault(str(x.get("test")), []).append(x)
            s.add(
                Table(
                    ["test", "runs", "passed", "time (s)"],
                    [
                        [
                            t,
                            str(len(xs)),
                            str(sum(x.get("status") == "pass" for x in xs)),
                            _f(sum(float(x.get("duration") or 0) for x in xs), ".1f"),
                        ]
                        for t, xs in sorted(by_test.items())
                    ],
                    caption="Runs per test module.",
                    widths=[3, 1, 1, 1],
                )
            )
            failed = [x for x in results if x.get("status") != "pass"]
            if not results and r.junit:
                failed = [
                    {
                        "id": c["name"],
                        "status": c["status"],
                        "message": c["message"],
                        "reproduce": None,
                    }
                    for c in r.junit["failed"]
                ]
            if failed:
                s.add(
                    Table(
                        ["run", "status", "message", "reproduce"],
                        [
                            [
                                str(x.get("id")),
                                str(x.get("status")),
                                str(x.get("message") or ""),
                                str(x.get("reproduce") or NOT_RECORDED),
                            ]
                            for x in failed
                        ],
                        caption="Failed runs and the commands that reproduce them.",
                        status=1,
                        widths=[3, 1, 3, 4],
                    )
                )
            else:
                s.add(Para("No failed run."))
            for x in failed:
                self.ncr.append(
                    {
                        "kind": "test failed",
                        "what": f"{r.variant}: {x.get('id')}",
                        "detail": str(x.get("reproduce") or x.get("message") or ""),
                    }
                )
            suite = self.junit.setdefault(f"regression-{r.variant}", [])
            for x in results:
                st = str(x.get("status"))
                suite.append(
                    {
                        "name": str(x.get("id")),
                        "status": "pass" if st == "pass" else "fail",
                        "message": str(x.get("message") or st),
                        "time": x.get("duration"),
                    }
                )
            per_variant[r.variant] = {
                "tests": total,
                **counts,
                "duration_s": dur,
                "failed": [str(x.get("id")) for x in failed],
            }
        if inp.pytest is not None:
            self._have("pytest/junit.xml")
            j = inp.pytest
            s = sec.sub("Model and classification tests (pytest)")
            s.add(
                Table(
                    ["tests", "failures", "errors", "skipped", "time (s)"],
                    [
                        [
                            str(j["tests"]),
                            str(j["failures"]),
                            str(j["errors"]),
                            str(j["skipped"]),
                            _f(j["time"], ".1f"),
                        ]
                    ],
                )
            )
            if j["failed"]:
                s.add(
                    Table(
                        ["test", "status", "message"],
                        [[c["name"], c["status"], c["message"]] for c in j["failed"]],
                        status=1,
                        widths=[3, 1, 4],
                    )
                )
            for c in j["failed"]:
                self.ncr.append(
                    {"kind": "test failed", "what": f"pytest: {c['name']}", "detail": c["message"]}
                )
            self.junit["model-tests"] = [
                {
                    "name": c["name"],
                    "status": {"error": "fail"}.get(c["status"], c["status"]),
                    "message": c["message"],
                    "time": c["time"],
                }
                for c in j["cases"]
            ]
            per_variant["pytest"] = {
                k: j[k] for k in ("tests", "failures", "errors", "skipped", "time")
            }
        self.summary["sections"]["regression"] = per_variant

    def _coverage(self, sec: Section) -> None:
        inp = self.inp
        f = sec.sub("Functional coverage")
        fsum: dict[str, Any] = {}
        if inp.functional is None:
            self._missing(
                f,
                "functional coverage (coverage/functional.json)",
                "siftqual coverage merge RUNS -o coverage",
            )
        else:
            self._have("coverage/functional.json")
            fj = inp.functional
            tot = fj.get("total") or {}
            f.add(
                Para(
                    f"Tool {fj.get('tool', NOT_RECORDED)}, {fj.get('runs', '?')} runs; "
                    f"{tot.get('covered', '?')} of {tot.get('bins', '?')} bins covered "
                    f"({_f(tot.get('percent'), '.1f', ' %')})."
                )
            )
            rows = []
            for g in fj.get("covergroups") or []:
                bins = g.get("bins") or []
                rows.append(
                    [
                        str(g.get("name")),
                        ", ".join(g.get("requirements") or []) or "-",
                        f"{100 * float(g.get('coverage', 0)):.1f} %",
                        f"{sum(bool(b.get('covered')) for b in bins)} / {len(bins)}",
                        ", ".join(g.get("holes") or []) or "none",
                    ]
                )
                cg = str(g.get("name"))
                holes = g.get("holes") or []
                self.junit.setdefault("functional-coverage", []).append(
                    {
                        "name": cg,
                        "status": "pass" if not holes else "skipped",
                        "message": ("holes: " + ", ".join(holes)) if holes else "",
                        "waived": bool(holes)
                        and all(self._hole_waived(f"{cg}.{b}") for b in holes),
                    }
                )
            f.add(
                Table(
                    ["covergroup", "requirements", "coverage", "bins", "holes"],
                    rows,
                    widths=[2, 2, 1, 1, 4],
                )
            )
            self._fig(
                f,
                plots.functional_coverage(fj, self.figures_dir / "functional.png"),
                "Functional coverage per covergroup.",
            )
            fsum = {
                "total": tot,
                "covergroups": len(rows),
                "holes": sum(len(g.get("holes") or []) for g in fj.get("covergroups") or []),
            }
        c = sec.sub("Code coverage")
        csum: dict[str, Any] = {}
        if inp.code is None:
            self._missing(
                c,
                "code coverage (coverage/code/summary.json)",
                "siftqual coverage code regress/*/coverage -o coverage/code",
            )
        else:
            self._have("coverage/code/summary.json")
            cj = inp.code
            types = [str(t) for t in cj.get("types") or ("line", "toggle", "branch", "user")]

            def n_holes(m: dict[str, Any]) -> int:  # uncovered points (a toggle hole has many)
                return sum(int(h.get("points", 1)) for h in m.get("holes") or []) + int(
                    m.get("holes_more") or 0
                )

            def cell(d: dict[str, Any] | None) -> str:
                if not d or not d.get("total"):
                    return "-"
                return f"{d['covered']}/{d['total']} ({100 * d['covered'] / d['total']:.1f} %)"

            rows = [
                [
                    str(m.get("module")),
                    *[cell(m.get(t)) for t in types],
                    str(n_holes(m)),
                ]
                for m in cj.get("modules") or []
            ]
            tot = cj.get("total") or {}
            rows.append(["total", *[cell(tot.get(t)) for t in types], "-"])
            c.add(
                Para(
                    f"Tool {cj.get('tool', NOT_RECORDED)}, {cj.get('runs', '?')} runs; "
                    f"merged data {cj.get('merged', NOT_RECORDED)}, "
                    f"LCOV {cj.get('lcov', NOT_RECORDED)}."
                ),
                Table(["module", *types, "holes"], rows, widths=[2, *[1.5] * len(types), 0.7]),
            )
            self._fig(
                c,
                plots.code_coverage(cj, self.figures_dir / "code.png"),
                "Code coverage per module.",
            )
            holes = [
                (m.get("module"), h) for m in cj.get("modules") or [] for h in m.get("holes") or []
            ]
            total_holes = sum(n_holes(m) for m in cj.get("modules") or [])
            if holes:
                hrows = [
                    [
                        str(mod),
                        str(h.get("type")),
                        f"{h.get('file')}:{h.get('line')}",
                        str(h.get("what"))
                        + (f" ({h['points']} transitions)" if h.get("type") == "toggle" else ""),
                    ]
                    for mod, h in holes[:MAX_ROWS]
                ]
                c.add(
                    Table(
                        ["module", "type", "where", "what"],
                        hrows,
                        caption=f"Code coverage holes: {total_holes}, {len(hrows)} listed "
                        "(the rest in coverage/code/summary.json and the LCOV file).",
                        widths=[1.5, 1, 3, 3],
                    )
                )
            for m in cj.get("modules") or []:
                n = n_holes(m)
                mod = str(m.get("module"))
                self.junit.setdefault("code-coverage", []).append(
                    {
                        "name": mod,
                        "status": "pass" if not n else "skipped",
                        "message": f"{n} holes" if n else "",
                        "waived": bool(n) and self._module_waived(mod),
                    }
                )
            csum = {"total": tot, "modules": len(cj.get("modules") or []), "holes": total_holes}
        self.summary["sections"]["coverage"] = {
            "functional": fsum or NOT_RUN,
            "code": csum or NOT_RUN,
        }

    def _campaigns(self, sec: Section) -> None:
        inp = self.inp
        sec.add(
            Para(
                "Single-event-upset campaigns per variant (dut/SPEC.md REQ-FI-6): outcome "
                "rates with two-sided 95 % Clopper-Pearson intervals, the failure rate with "
                "its one-sided upper bound, AVF per structure, FIT and MTBF per orbit."
            )
        )
        camps = [c for c in (inp.campaigns or {}).get("campaigns", [])]
        if inp.campaigns is None or not camps:
            self._missing(
                sec,
                "fault campaigns (campaigns/campaigns.json)",
                "siftqual campaign-report base.sqlite hardened.sqlite -o campaigns",
            )
            self._zero_claims_missing("no campaign")
            self.summary["sections"]["campaigns"] = NOT_RUN
            return
        self._have("campaigns/campaigns.json")
        cs = [c for c in camps if "statistics" in c]
        for c in camps:
            if "statistics" not in c:
                self.open.append(
                    {
                        "kind": "campaign without results",
                        "what": c["label"],
                        "detail": f"{c.get('injections_done', 0)} injections done",
                    }
                )
        o = sec.sub("Campaigns side by side")
        head = ["", *[c["label"] for c in cs]]
        rows = [
            ["variant", *[c["identity"]["variant"] for c in cs]],
            [
                "fault model",
                *[f"{c['identity'].get('model')} seed {c['identity'].get('seed')}" for c in cs],
            ],
            ["workload", *[_workload(c["identity"].get("workload") or {}) for c in cs]],
            ["injections", *[f"{c['injections_done']} / {c['injections_planned']}" for c in cs]],
            ["bits in scope", *[f"{c['selected_bits']:,}" for c in cs]],
        ]
        classes = list(cs[0]["statistics"]["rates"]["overall"]) if cs else []
        for k in classes:
            rows.append([k, *[_ci(c["statistics"]["rates"]["overall"][k]) for c in cs]])
        rows.append(["failure", *[_ci(c["statistics"]["failure"]) for c in cs]])
        rows.append(
            [
                "failure, one-sided 95 % upper",
                *[f"{100 * c['statistics']['failure']['one_sided_upper']:.3f} %" for c in cs],
            ]
        )
        ss = [c["statistics"].get("sample_size") or {} for c in cs]
        rows.append(["sample size for +-1 % (Leveugle)", *[_sample(s) for s in ss]])
        o.add(Table(head, rows, widths=[2, *[3] * len(cs)]))
        self._fig(
            o,
            plots.campaign_rates(cs, self.figures_dir / "campaign_rates.png"),
            "Outcome rates per campaign with 95 % intervals (REQ-FI-6).",
        )
        a = sec.sub("AVF per structure")
        for c in cs:
            avf = c["statistics"].get("avf", {})
            un = c["statistics"].get("uninjected_structures", {})
            arow = [
                [n, str(r.get("bits", "-")), str(r["n"]), _ci(r)] for n, r in sorted(avf.items())
            ]
            arow += [
                [n, str(r.get("bits", "-")), "0", f"{100 * r.get('avf', 1):.0f} % (assumed)"]
                for n, r in sorted(un.items())
            ]
            a.add(
                Table(
                    ["structure", "bits", "injections", "AVF [95 % CI]"],
                    arow,
                    caption=f"{c['label']}: AVF per structure (uninjected structures "
                    "assumed AVF 1).",
                    widths=[2.5, 1, 1, 3],
                )
            )
        self._fig(
            a,
            plots.campaign_avf(cs, self.figures_dir / "campaign_avf.png"),
            "AVF per injected structure, campaigns side by side.",
        )
        fsec = sec.sub("FIT and MTBF per orbit")
        orbits = sorted({k for c in cs for k, v in (c.get("fit") or {}).items() if v})
        frows = []
        fit_summary: dict[str, Any] = {}
        for orbit in orbits:
            for c in cs:
                fit = (c.get("fit") or {}).get(orbit)
                if not fit:
                    continue
                mt = [
                    1e9 / x if x else float("inf") for x in (fit["nominal"], fit["hi"], fit["lo"])
                ]
                frows.append(
                    [
                        orbit,
                        c["label"],
                        f"{fit['nominal']:.3g} [{fit['lo']:.3g}, {fit['hi']:.3g}]",
                        f"{mt[0]:.3g} [{mt[1]:.3g}, {mt[2]:.3g}]",
                        f"{mt[0] / 8766:.3g}",
                    ]
                )
                fit_summary.setdefault(c["label"], {})[orbit] = {
                    "fit": fit["nominal"],
                    "fit_lo": fit["lo"],
                    "fit_hi": fit["hi"],
                    "mtbf_hours": mt[0],
                }
        fsec.add(
            Table(
                ["orbit", "campaign", "FIT [95 % CI]", "MTBF h [95 % CI]", "MTBF years"],
                frows,
                caption="FIT = sum of bits x FIT/bit x AVF; MTBF = 1e9 / FIT "
                "(fault_injection/orbits.py upset rates).",
                widths=[1.2, 2, 2.5, 2.5, 1],
            )
        )
        self._fig(
            fsec,
            plots.campaign_fit(cs, self.figures_dir / "campaign_fit.png"),
            "FIT per orbit with 95 % intervals.",
        )
        z = sec.sub("Zero-claims of the hardened variant")
        zrows = []
        hardened = [c for c in cs if _zero_claim_campaign(c["identity"])]
        for c in hardened:
            for k in ZERO_CLAIM_CLASSES:
                zc = c.get("zero_claims", {}).get(k) or {"count": None, "one_sided_upper": 1.0}
                ub = float(zc["one_sided_upper"])
                ok = ub < ZERO_CLAIM_LIMIT
                zrows.append(
                    [
                        c["label"],
                        k,
                        str(zc["count"]),
                        f"{100 * ub:.3f} %",
                        f"< {100 * ZERO_CLAIM_LIMIT:.1f} %",
                        "pass" if ok else "violated",
                    ]
                )
                name = f"{c['label']}: {k} upper bound < {100 * ZERO_CLAIM_LIMIT:.1f} %"
                self.junit.setdefault("fault-campaigns", []).append(
                    {
                        "name": name,
                        "status": "pass" if ok else "fail",
                        "message": f"{zc['count']} events, one-sided 95 % upper {100 * ub:.3f} %",
                    }
                )
                if not ok:
                    self.ncr.append(
                        {
                            "kind": "zero-claim violated",
                            "what": name,
                            "detail": f"{zc['count']} events in "
                            f"{c['injections_done']} injections, upper bound "
                            f"{100 * ub:.3f} %",
                        }
                    )
        if not hardened:
            self._zero_claims_missing(
                "no hardened campaign of single-bit upsets in protected sites"
            )
            z.add(
                Para(
                    f"Zero-claims: {NOT_RUN} (no hardened campaign of single-bit upsets in "
                    "protected sites).",
                    "notrun",
                )
            )
        else:
            z.add(
                Para(
                    "The hardened variant claims no silent data corruption and no "
                    "uncorrectable error for a single-bit upset in a site it protects (the "
                    "hardened campaigns of the single-bit model restricted to TMR and ECC "
                    "sites; a double-bit campaign's uncorrectable events are the SECDED "
                    "detections it exists to show): each class's one-sided 95 % upper bound "
                    "must be "
                    f"below {100 * ZERO_CLAIM_LIMIT:.1f} % (about 3,000 injections without "
                    "such an event are needed)."
                ),
                Table(
                    ["campaign", "class", "events", "upper bound", "limit", "status"],
                    zrows,
                    status=5,
                    widths=[2, 2, 1, 1, 1, 1],
                ),
            )
        trows = []
        for c in cs:
            v = c["identity"]["variant"]
            secs = next(
                (
                    s.get("seconds")
                    for s in inp.commands or []
                    if "campaign" in str(s.get("step")).lower() and v in str(s.get("step"))
                ),
                None,
            )
            rate = c["injections_done"] / secs * 3600 if secs else None
            trows.append(
                [c["label"], str(c["injections_done"]), _f(secs, ".0f", " s"), _f(rate, ".0f")]
            )
        self.throughput = trows  # shown under Performance
        self.summary["sections"]["campaigns"] = {
            "campaigns": [
                {
                    "label": c["label"],
                    "variant": c["identity"]["variant"],
                    "injections": c["injections_done"],
                    "counts": c["statistics"]["counts"],
                    "failure": c["statistics"]["failure"],
                    "zero_claims": c.get("zero_claims"),
                    "avf": {k: v["p"] for k, v in c["statistics"].get("avf", {}).items()},
                }
                for c in cs
            ],
            "fit": fit_summary,
            "zero_claim_limit": ZERO_CLAIM_LIMIT,
            "throughput": [
                {"campaign": r[0], "injections": r[1], "wall_time": r[2], "per_hour": r[3]}
                for r in trows
            ],
        }

    def _zero_claims_missing(self, why: str) -> None:
        self.open.append(
            {
                "kind": "zero-claim not demonstrated",
                "what": "hardened SDC and uncorrectable upper bounds",
                "detail": why,
            }
        )
        self.junit.setdefault("fault-campaigns", []).append(
            {"name": "hardened zero-claims", "status": "skipped", "message": f"{NOT_RUN}: {why}"}
        )

    def _synthesis(self, sec: Section) -> None:
        inp = self.inp
        if inp.synth is None:
            self._missing(
                sec,
                "synthesis (synth/synth.json)",
                "siftqual synth --quick --target all --variant base --variant hardened "
                "--json synth/synth.json",
            )
            self.summary["sections"]["synthesis"] = NOT_RUN
            return
        self._have("synth/synth.json")
        sj = inp.synth
        results = sj.get("results") or []
        rows = []
        for r in results:
            p = r.get("percent", {})
            rows.append(
                [
                    r["target"],
                    r["variant"],
                    ", ".join(f"{k}={v}" for k, v in r.get("parameters", {}).items()),
                    f"{r['lut']:,} ({p.get('lut', 0):.2f} %)",
                    f"{r['ff']:,} ({p.get('ff', 0):.2f} %)",
                    f"{r['bram']:,} ({p.get('bram', 0):.2f} %)",
                    str(r["dsp"]),
                    f"{r.get('tmr', {}).get('registers', 0)} / "
                    f"{r.get('tmr', {}).get('voted_bits', 0)}",
                    str(r.get("tmr", {}).get("kept_ff", 0)),
                ]
            )
            self.junit.setdefault("synthesis", []).append(
                {
                    "name": f"{r['target']} {r['variant']}",
                    "status": "pass",
                    "message": f"LUT {r['lut']}, FF {r['ff']}, BRAM {r['bram']}, DSP {r['dsp']}",
                }
            )
        sec.add(
            Table(
                [
                    "target",
                    "variant",
                    "shape",
                    "LUT",
                    "FF",
                    "BRAM",
                    "DSP",
                    "voters / voted bits",
                    "kept FF",
                ],
                rows,
                widths=[1.3, 1.1, 2.2, 1.5, 1.5, 1.3, 0.6, 1.3, 0.9],
            )
        )
        self._fig(
            sec,
            plots.synthesis(sj, self.figures_dir / "synthesis.png"),
            "Device utilisation per target and variant.",
        )
        orow = []
        for target, e in (sj.get("overhead") or {}).items():
            for v, ov in (e.get("variants") or {}).items():
                q = ov.get("ratio", {})
                orow.append(
                    [
                        target,
                        f"{v} / base",
                        *[_f(q.get(k), ".2f", "x") for k in ("lut", "ff", "bram", "dsp")],
                        _f(ov.get("ff_per_voted_bit"), ".2f"),
                    ]
                )
        if orow:
            sec.add(
                Table(
                    ["target", "ratio", "LUT", "FF", "BRAM", "DSP", "extra FF / voted bit"],
                    orow,
                    caption="Hardening overhead (same target and shape).",
                )
            )
        paper = (sj.get("paper") or {}).get("matching_kintex7_410t")
        if paper:
            ours = next(
                (r for r in results if r["target"] == "xc7k410t" and r["variant"] == "base"), None
            )
            prow = [
                [
                    "LUT (% of XC7K410T)",
                    f"{paper['lut_percent']:.1f} %",
                    f"{ours['percent']['lut']:.2f} %" if ours else NOT_RUN,
                ],
                ["FF", f"{paper['ff']:,}", f"{ours['ff']:,}" if ours else NOT_RUN],
                [
                    "BRAM (% of RAMB18)",
                    f"{paper['bram18_percent']:.1f} %",
                    f"{ours['percent']['bram']:.2f} %" if ours else NOT_RUN,
                ],
                [
                    "features / LimitMax",
                    str(paper["features"]),
                    str(ours["parameters"].get("LimitMax")) if ours else NOT_RUN,
                ],
            ]
            sec.add(
                Table(
                    [
                        "resource",
                        "paper Table 3 (matching, Kintex-7 410T)",
                        "this build (xc7k410t, base)",
                    ],
                    prow,
                    caption=_paper_caption(sj, ours),
                    widths=[2, 2, 2],
                )
            )
        self.summary["sections"]["synthesis"] = {
            "results": [
                {
                    k: r.get(k)
                    for k in (
                        "target",
                        "variant",
                        "lut",
                        "ff",
                        "bram",
                        "dsp",
                        "percent",
                        "parameters",
                    )
                }
                for r in results
            ],
            "overhead": sj.get("overhead"),
        }

    def _performance(self, sec: Section) -> None:
        inp = self.inp
        m = inp.model
        if m is None:
            self._missing(
                sec, "model path figures (model/summary.json)", "siftqual qualify --out QUALIFY_DIR"
            )
            self.summary["sections"]["performance"] = NOT_RUN
            self._throughput(sec)
            return
        self._have("model/summary.json")
        perf: dict[str, Any] = {}
        pairs = m.get("pairs") or []
        if pairs:
            rows = []
            for p in pairs:
                mm, cv = p.get("model", {}), p.get("opencv", {})
                rows.append(
                    [
                        f"{p.get('dataset')}:{p.get('name')}",
                        "x".join(str(v) for v in p.get("size", [])),
                        str(mm.get("matches")),
                        _f(mm.get("precision"), ".3f"),
                        str(cv.get("matches")),
                        _f(cv.get("precision"), ".3f"),
                        _f(p.get("model_seconds"), ".2f"),
                    ]
                )
            sec.sub("Matching quality on real images").add(
                Table(
                    [
                        "pair",
                        "size",
                        "model matches",
                        "precision",
                        "OpenCV matches",
                        "precision",
                        "model s",
                    ],
                    rows,
                    widths=[3, 1.2, 1, 1, 1, 1, 1],
                )
            )
            perf["pairs"] = len(pairs)
            n = sum(p["model"]["matches"] for p in pairs if p.get("model"))
            k = sum(p["model"]["correct"] for p in pairs if p.get("model"))
            perf["model_precision"] = k / n if n else None
        sp = m.get("speed")
        if sp:
            rows = [
                [k, _f(t.get("median_s"), ".3f"), _f(t.get("min_s"), ".3f")]
                for k, t in {**sp.get("timings", {}), **sp.get("stages", {})}.items()
            ]
            tgt = sp.get("target") or {}
            s = sec.sub("Model speed")
            fr = sp.get("frame", {})
            s.add(
                Para(
                    f"Frame {fr.get('width')}x{fr.get('height')} ({fr.get('photo')}), "
                    f"{sp.get('repetitions')} repetitions, {sp.get('cpu_count')} CPUs."
                ),
                Table(["contender / stage", "median s", "min s"], rows),
                Table(
                    ["target", "value", "status"],
                    [
                        [
                            str(tgt.get("name")),
                            _f(tgt.get("value"), ".3f"),
                            "pass" if tgt.get("pass") else "fail",
                        ]
                    ],
                    status=2,
                ),
            )
            perf["speed_ratio_model_over_opencv"] = sp.get("ratio_model_over_opencv")
            perf["speed_target_pass"] = tgt.get("pass")
        rb = m.get("robustness")
        if rb:
            sec.sub("Receiver robustness").add(
                Para(
                    f"{rb.get('frames_in')} frames in, {rb.get('frames_out')} out; flags "
                    f"{rb.get('frame_flags')}; counters {rb.get('counters')}."
                )
            )
        self.summary["sections"]["performance"] = perf
        self._throughput(sec)

    def _throughput(self, sec: Section) -> None:
        """Injections per hour of each campaign (wall time of its qualify step)."""
        t = sec.sub("Campaign throughput")
        if not self.throughput:
            t.add(Para(f"Campaign throughput: {NOT_RUN} (no campaign results).", "notrun"))
            return
        t.add(
            Table(
                ["campaign", "injections", "wall time", "injections / hour"],
                self.throughput,
                caption="Wall time from commands.json (golden run and builds included); "
                "'-' where commands.json does not record the campaign's step.",
            )
        )

    def _waivers(self, sec: Section) -> None:
        """9.1 the waiver register (one row per waivers.yaml entry, the holes it
        accepts counted), 9.2 each waived requirement with its waivers, 9.3 each waived
        hole with its waiver: the rationale is written once, in the register."""
        inp = self.inp
        w = sec.sub("Waivers")
        holes = (inp.closure or {}).get("holes") or []
        for h in holes:
            if not h.get("waived"):
                self.open.append(
                    {
                        "kind": f"{h.get('kind')} hole without waiver",
                        "what": str(h.get("what")),
                        "detail": "",
                    }
                )
        register = []  # (id, patterns, waiver)
        for k, x in enumerate(inp.waivers or []):
            what = x.get("what") or x.get("id") or x.get("name") or str(x)
            pats = [str(p) for p in what] if isinstance(what, list) else [str(what)]
            register.append((f"W-{k + 1:02d}", pats, x))

        def waiver_of(hole: str) -> str:
            for wid, pats, _ in register:
                if any(fnmatch.fnmatchcase(hole, p) for p in pats):
                    return wid
            return "-"

        waived = [h for h in holes if h.get("waived")]
        by_hole = {str(h.get("what")): waiver_of(str(h.get("what"))) for h in waived}
        wrows = [
            [
                wid,
                " ".join(pats),
                str(sum(1 for v in by_hole.values() if v == wid)),
                str(x.get("requirement") or "any"),
                str(x.get("rationale") or "-"),
                str(x.get("approved_by") or NOT_RECORDED),
            ]
            for wid, pats, x in register
        ]
        if wrows:
            w.add(
                Table(
                    [
                        "waiver",
                        "holes named (patterns)",
                        "holes",
                        "requirement",
                        "rationale",
                        "approved by",
                    ],
                    wrows,
                    caption="Waiver register (coverage/waivers.yaml): each waiver once, "
                    "with the number of holes of this run it accepts.",
                    widths=[0.8, 3.2, 0.6, 1.1, 4.6, 1.1],
                )
            )
        else:
            w.add(Para("No waiver."))
        if inp.waivers_file:
            w.add(Para(f"Waiver file: {inp.waivers_file}.", "note"))
        unused = (inp.closure or {}).get("unused_waivers") or []
        if unused:
            w.add(Para("Waivers that match no hole: " + ", ".join(map(str, unused)) + ".", "note"))
        ids_by_rationale = {str(x.get("rationale") or "").strip(): wid for wid, _, x in register}
        rrows = []
        for r in self.requirements:
            if r["status"] == "waived" or r.get("waiver"):
                text = str(r.get("waiver") or "")
                ids = [wid for rat, wid in ids_by_rationale.items() if rat and rat in text]
                rrows.append([r["id"], ", ".join(sorted(ids)) or text or "-"])
        if rrows:
            sec.sub("Waived requirements").add(
                Table(
                    ["requirement", "waivers applied"],
                    rrows,
                    caption="Requirements whose every hole is covered by a waiver (status "
                    "waived in the traceability matrix).",
                    widths=[2, 8],
                )
            )
        if waived:
            hrows = [
                [str(h.get("kind")), str(h.get("what")), by_hole[str(h.get("what"))]]
                for h in waived[:MAX_ROWS]
            ]
            sec.sub("Waived holes").add(
                Table(
                    ["kind", "hole", "waiver"],
                    hrows,
                    caption=f"{len(waived)} waived holes, {len(hrows)} listed (all in "
                    "coverage/closure.json); a toggle hole is one signal, every bit.",
                    widths=[1.2, 7.6, 1.2],
                )
            )
        n = sec.sub("Non-conformances")
        if self.ncr:
            n.add(
                Table(
                    ["NCR", "kind", "what", "detail"],
                    [
                        [f"NCR-{i + 1:03d}", x["kind"], x["what"], x["detail"]]
                        for i, x in enumerate(self.ncr)
                    ],
                    widths=[1, 1.5, 3, 4],
                )
            )
        else:
            n.add(Para("No non-conformance."))
        o = sec.sub("Open items")
        if self.open:
            o.add(
                Table(
                    ["item", "kind", "what", "detail"],
                    [
                        [f"OI-{i + 1:03d}", x["kind"], x["what"], x["detail"]]
                        for i, x in enumerate(self.open)
                    ],
                    widths=[1, 1.5, 3, 4],
                )
            )
        else:
            o.add(Para("No open item."))
        self.summary["sections"]["waivers"] = {
            "waivers": len(wrows),
            "nonconformances": len(self.ncr),
            "open_items": len(self.open),
        }


def _paper_caption(sj: dict[str, Any], ours: dict[str, Any] | None) -> str:
    """What the Table 3 comparison means for this build's shape."""
    note = str((sj.get("paper") or {}).get("note", "")).rstrip(".")
    text = "Against the paper's Table 3" + (f" ({note})." if note else ".")
    lm = (ours or {}).get("parameters", {}).get("LimitMax")
    if lm is not None and lm < 490:
        text += (
            f" This build has LimitMax {lm} (siftqual synth --quick), fewer slots than the "
            "paper's 490 features, so its BRAM is not comparable; run without --quick for "
            "LimitMax 512."
        )
    return text


def _sample(s: dict[str, Any]) -> str:
    """Required injections, whether reached, and the margin achieved."""
    if not s:
        return NOT_RECORDED
    reached = "sufficient" if s.get("sufficient") else "not reached"
    m = s.get("achieved_margin")
    margin = _f(100 * m if m is not None else None, ".1f", " %")
    return f"{s.get('required', '?')} ({reached}; margin achieved {margin})"


def _seeds(seeds: list[Any]) -> str:
    return ", ".join(str(s) for s in seeds) if seeds else NOT_RECORDED


def _workload(w: dict[str, Any]) -> str:
    if not w:
        return NOT_RECORDED
    return (
        f"{w.get('photo')} {w.get('width')}x{w.get('height')}, {w.get('frames')} frames, "
        f"feature limit {w.get('feature_limit')}"
    )


def generate(
    out: Path,
    src: Path,
    config: dict[str, Any] | None = None,
    formats: tuple[str, ...] = ("html", "pdf"),
) -> dict[str, Any]:
    """Read ``src``, write report.html, report.pdf, summary.json, junit.xml to ``out``.

    ``config``: a configuration record of :func:`configuration.identify`
    (default: taken now).  ``formats``: which of the two renderings to write
    (both unless a caller, such as a test of the verdict, needs only one).
    """
    import json

    from siftqual.reports import html, junit, pdf
    from siftqual.reports.collect import collect
    from siftqual.reports.configuration import identify

    inp = collect(src)
    out.mkdir(parents=True, exist_ok=True)
    b = Builder(inp, config or identify(), out)
    doc = b.build()
    html_path = html.render(doc, out / "report.html") if "html" in formats else None
    pdf_path = pdf.render(doc, out / "report.pdf") if "pdf" in formats else None
    junit_path = junit.write(b.junit, out / "junit.xml")
    counts = {
        suite: {
            st: sum(1 for c in cases if c["status"] == st) for st in ("pass", "fail", "skipped")
        }
        for suite, cases in b.junit.items()
    }
    summary = {
        "verdict": doc.verdict,
        "document": doc.doc_id,
        "revision": doc.revision,
        "configuration": b.config["id"],
        "configuration_record": b.config,
        "source": str(src),
        "inputs": inp.found,
        "not_run": b.not_run,
        "counts": counts,
        "nonconformances": b.ncr,
        "open_items": b.open,
        "requirements": b.requirements,
        "sections": b.summary["sections"],
        "plots": b.plots,
        "files": {
            "html": str(html_path) if html_path else None,
            "pdf": str(pdf_path) if pdf_path else None,
            "junit": str(junit_path),
        },
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str) + "\n")
    return summary
