"""Section 2, configuration identification: revision, tools, RTL checksums, and the
command and seeds behind every input."""

from __future__ import annotations

from siftqual.reports.context import NOT_RECORDED, Context, f
from siftqual.reports.document import Para, Section, Table

#: JSON inputs: (file, Inputs attribute, folder of its command.txt, step name words).
_RECORDED = (
    ("synth/synth.json", "synth", "synth", ("synthesis",)),
    ("coverage/functional.json", "functional", "coverage", ("functional",)),
    ("coverage/code/summary.json", "code", "coverage/code", ("code coverage",)),
    ("coverage/closure.json", "closure", "coverage", ("closure",)),
    ("model/summary.json", "model", "model", ("model path",)),
)


def _seeds(seeds: list[str]) -> str:
    return ", ".join(seeds) if seeds else NOT_RECORDED


def _commands(ctx: Context) -> list[list[str]]:
    inp = ctx.inp
    rows: list[list[str]] = []
    for r in inp.regressions:
        cmd = r.command or inp.command_of(f"regress/{r.variant}", ("regression", r.variant))
        seeds = sorted({x.seed for x in r.results if x.seed is not None}, key=_seed_key)
        rows.append([f"regress/{r.variant}", cmd or NOT_RECORDED, _seeds(seeds)])
    if inp.campaigns is not None:
        for c in inp.campaigns.campaigns:
            step = inp.step(f"SEU campaign ({c.name})") if c.database else None
            cmd = step.command if step else None
            rows.append([f"campaign {c.label}", cmd or NOT_RECORDED, c.identity.seed or "-"])
        cmd = inp.campaigns.command or inp.command_of("campaigns", ("side by side",))
        rows.append(["campaigns/campaigns.json", cmd or NOT_RECORDED, "-"])
    for name, attr, folder, words in _RECORDED:
        if name in inp.found:
            cmd = getattr(inp, attr).command or inp.command_of(folder, words)
            rows.append([name, cmd or NOT_RECORDED, "-"])
    if "pytest/junit.xml" in inp.found:
        cmd = inp.command_of("pytest", ("tests",))
        rows.append(["pytest/junit.xml", cmd or NOT_RECORDED, "-"])
    return rows


def _seed_key(s: str) -> tuple[int, str]:
    return (int(s), "") if s.isdigit() else (1 << 62, s)


def build(ctx: Context, sec: Section) -> None:
    """Fill section 2."""
    cfg, inp = ctx.config, ctx.inp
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
        Table(["file", "SHA-256"], [[r["file"], r["sha256"]] for r in cfg["rtl"]], widths=[2, 4]),
    )
    rows = _commands(ctx)
    c = sec.sub("Commands and seeds of the evidence")
    c.add(Table(["input", "command", "seeds"], rows, widths=[2, 6, 1]))
    if inp.commands:
        c.add(
            Table(
                ["step", "command", "start s", "seconds", "exit"],
                [
                    [
                        s.step,
                        s.command,
                        f(s.start, ".0f"),
                        f(s.seconds, ".1f"),
                        "pass" if s.status == 0 else f"fail: {s.status}",
                    ]
                    for s in inp.commands
                ],
                caption="The qualify job's steps (commands.json); two run at once, so "
                "the start times, not the sum of the seconds, give the job's wall time.",
                status=4,
                widths=[2, 6, 1, 1, 1],
            )
        )
    else:
        c.add(Para(f"commands.json: {NOT_RECORDED} (the qualify job writes it).", "note"))
    ctx.sections["configuration"] = {
        "git": g,
        "config_id": cfg["id"],
        "rtl_files": len(cfg["rtl"]),
        "tools": {t["tool"]: t["version"] for t in cfg["tools"]},
        "commands_recorded": sum(1 for r in rows if r[1] != NOT_RECORDED),
        "commands_not_recorded": sum(1 for r in rows if r[1] == NOT_RECORDED),
    }
