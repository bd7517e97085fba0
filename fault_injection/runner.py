"""The workers of a campaign: chunks of faults on threads or a Dask cluster, judged as they come.

A chunk is one harness process (simulator.inject): it replays the workload
once and forks a child per fault.  Each result is judged by the block's
plugin where it is read, in the worker (the pyramid's keypoint level needs the
faulty DoG values the harness leaves in the work folder beside the database,
and the model's detector is the costly part), and handed to the caller, whose
thread writes it to the database.  Locally ``jobs`` chunks run at once, each
in a thread; on Dask each chunk is a task, its whole input a :class:`Chunk`
(workers must see this checkout's files: a LocalCluster or workers on a shared
file system) and its judged results the task's value.
"""

from __future__ import annotations

import functools
import queue
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from siftqual.fault_injection import simulator
from siftqual.fault_injection.plugin import Golden, plugin
from siftqual.fault_injection.simulator import Binary, FaultLine
from siftqual.fault_injection.store import ResultRow
from siftqual.ground import dask_cluster


@dataclass(frozen=True)
class Chunk:
    """One harness process's faults and what it needs (a Dask task's whole input)."""

    block: str  #: the block (plugin) name
    binary: Binary
    stimulus: Path
    golden_file: Path
    lines: tuple[FaultLine, ...]
    max_cycles: int
    converge: bool
    work: Path


Judged = tuple[ResultRow, Any]  #: a result and its effect (None for a block without)


@functools.lru_cache(maxsize=8)
def _golden(block: str, path: Path, stamp: float) -> Golden:
    """A golden file, read once per process (``stamp``: its mtime, part of the key)."""
    del stamp
    return plugin(block).read_golden(path)


def run_chunk(c: Chunk) -> Iterator[Judged]:
    """The chunk's harness process, each result judged by the block's plugin as it comes."""
    plug = plugin(c.block)
    golden = _golden(c.block, c.golden_file, c.golden_file.stat().st_mtime)
    site = {x.fault_id: c.binary.table.sites[x.site] for x in c.lines}
    t = time.perf_counter()
    inject = simulator.inject(
        plug, c.binary, c.stimulus, c.golden_file, c.lines, c.work, c.max_cycles, c.converge
    )
    for raw in inject:
        now = time.perf_counter()
        outcome, effect = plug.judge(raw, site[raw.fault_id], golden)
        flags = (raw.out_eq, raw.regs_eq, raw.state_eq, raw.early)
        yield (
            ResultRow(
                raw.fault_id, str(outcome), raw.status, raw.cycles, *flags, raw.registers, now - t
            ),
            effect,
        )
        t = now


def run_threads(chunks: list[Chunk], jobs: int) -> Iterator[Judged]:
    """The chunks on ``jobs`` threads, each result as it is judged."""
    q: queue.Queue[Judged | Exception | None] = queue.Queue()
    todo: queue.Queue[Chunk] = queue.Queue()
    for c in chunks:
        todo.put(c)

    def worker() -> None:
        try:
            while True:
                try:
                    c = todo.get_nowait()
                except queue.Empty:
                    return
                for judged in run_chunk(c):
                    q.put(judged)
        except Exception as exc:  # handed to the main thread, which raises it
            q.put(exc)
        finally:
            q.put(None)

    threads = [threading.Thread(target=worker, daemon=True) for _ in range(min(jobs, len(chunks)))]
    for t in threads:
        t.start()
    live = len(threads)
    while live:
        item = q.get()
        if item is None:
            live -= 1
        elif isinstance(item, Exception):
            raise item
        else:
            yield item


def chunk_results(c: Chunk) -> list[Judged]:
    """:func:`run_chunk` as one Dask task's result."""
    return list(run_chunk(c))


def run_dask(chunks: list[Chunk], address: str, jobs: int) -> Iterator[Judged]:
    """Every chunk as a Dask task, each chunk's results as its task returns: on
    ``local`` (a LocalCluster of ``jobs`` workers), a scheduler's address or a
    dask-jobqueue cluster spec (siftqual/ground/dask_cluster.py)."""
    from distributed import as_completed

    with dask_cluster.client(address, jobs) as client:
        futures = [client.submit(chunk_results, c, pure=False) for c in chunks]
        for fut in as_completed(futures):
            yield from fut.result()
