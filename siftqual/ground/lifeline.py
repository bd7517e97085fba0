"""Child processes that end with their parent.

A regression job runs its simulator in a session of its own, so that a
timeout can kill the whole process group (the Python launcher and the
Verilator binary it starts).  A session of its own also means that nothing
ends it when the regression itself is killed: its simulators would run on
until someone killed them by hand.  :func:`bind_to_parent`, called first
thing in such a child, asks Linux to send it SIGTERM when its parent dies
(``prctl(PR_SET_PDEATHSIG)``), and turns that SIGTERM into a SIGKILL of its
whole process group, grandchildren included.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import signal
import sys
from types import FrameType

#: Environment variable carrying the parent's pid to the child.
PARENT_ENV = "SIFTQUAL_PARENT_PID"
_PR_SET_PDEATHSIG = 1


def _kill_own_group(signum: int, frame: FrameType | None) -> None:
    del signum, frame
    os.killpg(os.getpgrp(), signal.SIGKILL)


def bind_to_parent(parent_pid: int | None = None) -> bool:
    """End this process and its process group when the parent dies.

    ``parent_pid`` (default: :data:`PARENT_ENV`) closes the race in which the
    parent died before the request was made.  Returns False where the
    platform has no ``prctl`` (the process then lives as before).
    """
    if parent_pid is None and os.environ.get(PARENT_ENV, "").isdigit():
        parent_pid = int(os.environ[PARENT_ENV])
    libc_name = ctypes.util.find_library("c")
    if not sys.platform.startswith("linux") or libc_name is None:
        return False
    libc = ctypes.CDLL(libc_name, use_errno=True)
    if libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0) != 0:
        return False
    signal.signal(signal.SIGTERM, _kill_own_group)
    if parent_pid is not None and os.getppid() != parent_pid:
        _kill_own_group(signal.SIGTERM, None)  # the parent is already gone
    return True


def die_with_parent() -> None:
    """``preexec_fn`` of a child that must not outlive the thread that starts it.

    Linux sends the child SIGKILL when its creating thread ends (process crash,
    kill, or that thread's normal exit); the flag survives the child's exec.
    Nothing happens where the platform has no ``prctl``.
    """
    libc_name = ctypes.util.find_library("c")
    if sys.platform.startswith("linux") and libc_name is not None:
        ctypes.CDLL(libc_name).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
