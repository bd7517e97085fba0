"""Run a job's commands as steps, a few at once, each with its log and its time.

``make qualify`` is a list of independent commands (regressions, campaigns,
syntheses, tests) and a few that need others' outputs (the coverage merge,
the report).  Run one after another, each command's serial parts (a
Verilator front end, a Yosys run, a campaign's golden run) leave the second
core idle; :func:`run_steps` keeps ``slots`` commands running, taking the
first ready one of the list (list the longest first), and starts a command
only when the commands it names in ``after`` have ended (whatever their exit
status: a failed step does not stop the job, the report shows what failed).
"""

from __future__ import annotations

import contextlib
import os
import shlex
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from siftqual.ground.errors import SiftqualError
from siftqual.ground.lifeline import die_with_parent


@dataclass
class Command:
    """One step to run: its name, argv, log file and the steps it waits for."""

    name: str
    argv: list[str]
    log: Path
    env: dict[str, str] = field(default_factory=dict)
    shown: str = ""  #: the command as the report lists it ('' : argv joined)
    after: tuple[str, ...] = ()


@dataclass
class Step:
    """A step that ran: what, how long, its exit status and when it started."""

    step: str
    command: str
    seconds: float
    status: int
    start: float = 0.0  #: seconds from the job's start


class StepLog:
    """Prints whole lines from any thread, with the seconds since the job started."""

    def __init__(self, t0: float | None = None) -> None:
        self.t0 = time.perf_counter() if t0 is None else t0
        self._lock = threading.Lock()

    def now(self) -> float:
        return time.perf_counter() - self.t0

    def say(self, text: str) -> None:
        with self._lock:
            sys.stdout.write(text if text.endswith("\n") else text + "\n")
            sys.stdout.flush()


def run_steps(
    commands: list[Command],
    slots: int,
    log: StepLog,
    cwd: Path | None = None,
    stop: threading.Event | None = None,
) -> list[Step]:
    """Run ``commands``, at most ``slots`` at once; the steps in the order they started.

    Each step runs in a process group of its own, killed whole (its simulators and
    Yosys runs too) when ``stop`` is set or this function is left by an exception;
    a step also dies when the thread running this function does (the job killed).
    """
    names = {c.name for c in commands}
    unknown = sorted({a for c in commands for a in c.after} - names)
    if unknown or len(names) != len(commands):
        raise SiftqualError(f"steps: unknown or repeated step names {unknown or sorted(names)}")
    pending = list(commands)
    running: dict[str, tuple[Command, subprocess.Popen[bytes], float, object]] = {}
    ended: dict[str, Step] = {}
    started: list[str] = []
    try:
        while pending or running:
            if stop is not None and stop.is_set():
                log.say(f"qualify: stopped; {len(running)} running step(s) killed")
                break
            while len(running) < max(1, slots):
                ready = next((c for c in pending if all(a in ended for a in c.after)), None)
                if ready is None:
                    break
                pending.remove(ready)
                running[ready.name] = _start(ready, log, cwd)
                started.append(ready.name)
            if not running:
                raise SiftqualError(f"steps: {[c.name for c in pending]} wait on each other")
            time.sleep(0.2)
            for name, (cmd, proc, t0, f) in list(running.items()):
                if proc.poll() is None:
                    continue
                f.close()  # type: ignore[attr-defined]
                del running[name]
                dt = log.now() - t0
                ended[name] = Step(name, _shown(cmd), round(dt, 1), proc.returncode, round(t0, 1))
                log.say(
                    f"qualify: {name}: exit {proc.returncode} in {dt:.0f} s, "
                    f"at {log.now():.0f} s (log {cmd.log})"
                )
    finally:
        for _, proc, _, f in running.values():  # interrupted: take the running steps down
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            f.close()  # type: ignore[attr-defined]
    return [ended[n] for n in started]


def _shown(cmd: Command) -> str:
    return cmd.shown or shlex.join(cmd.argv)


def _start(
    cmd: Command, log: StepLog, cwd: Path | None
) -> tuple[Command, subprocess.Popen[bytes], float, object]:
    cmd.log.parent.mkdir(parents=True, exist_ok=True)
    f = open(cmd.log, "wb")  # noqa: SIM115 - closed when the step ends
    t0 = log.now()
    log.say(f"qualify: {cmd.name}: {_shown(cmd)} (started at {t0:.0f} s)")
    proc = subprocess.Popen(
        cmd.argv,
        stdout=f,
        stderr=subprocess.STDOUT,
        cwd=cwd,
        env={**os.environ, **cmd.env},
        start_new_session=True,
        preexec_fn=die_with_parent,  # a prctl only: safe between fork and exec
    )
    return cmd, proc, t0, f
