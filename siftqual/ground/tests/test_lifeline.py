"""A job's simulator ends when the regression that started it is killed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

from siftqual.ground.lifeline import PARENT_ENV

# The parent starts the child in a session of its own (as run_job does), the
# child binds itself and starts a grandchild (as cocotb starts the simulator);
# both print their pids and wait.
CHILD = textwrap.dedent(
    """
    import subprocess, sys, time
    from siftqual.ground.lifeline import bind_to_parent
    assert bind_to_parent()
    g = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    print(g.pid, flush=True)
    time.sleep(60)
    """
)
PARENT = textwrap.dedent(
    f"""
    import os, subprocess, sys, time
    env = dict(os.environ, {PARENT_ENV}=str(os.getpid()))
    c = subprocess.Popen([sys.executable, "-c", {CHILD!r}], env=env,
                         start_new_session=True, stdout=subprocess.PIPE, text=True)
    print(c.pid, c.stdout.readline().strip(), flush=True)
    time.sleep(60)
    """
)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie (killed, not yet reaped by init) counts as gone.
    with open(f"/proc/{pid}/stat") as f:
        return f.read().split()[2] != "Z"


def test_killed_parent_takes_its_simulators_along() -> None:
    parent = subprocess.Popen([sys.executable, "-c", PARENT], stdout=subprocess.PIPE, text=True)
    child, grandchild = map(int, parent.stdout.readline().split())
    assert _alive(child) and _alive(grandchild)
    os.kill(parent.pid, signal.SIGKILL)  # as when a regression is killed
    parent.wait()
    deadline = time.monotonic() + 10
    while (_alive(child) or _alive(grandchild)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive(child), "the job's launcher outlived the regression"
    assert not _alive(grandchild), "the simulator outlived the regression"
