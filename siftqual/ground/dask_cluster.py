"""Where ``--dask`` runs a regression's jobs or a campaign's chunks.

``--dask`` takes one of three things:

* ``local``: a ``distributed.LocalCluster`` of N single-threaded worker
  processes on this machine;
* a scheduler address (``tcp://host:8786``): a running ``dask.distributed``
  cluster;
* a cluster spec file (``*.yaml``): a cluster that ``dask-jobqueue`` starts on a
  batch scheduler (Slurm, PBS, LSF, SGE, HTCondor, Moab, OAR), sized and torn
  down with the run.  Its keys::

      scheduler: slurm          # slurm pbs lsf sge htcondor moab oar, or jobqueue-local
      jobs: 4                   # batch jobs to submit; each starts `processes` workers
      wait: 600                 # seconds to wait for the first worker to join
      cluster:                  # keyword arguments of the dask_jobqueue cluster class
        cores: 2
        processes: 2
        memory: 8GB
        walltime: "01:00:00"
        job_script_prologue: ["source /shared/siftqual/.venv/bin/activate"]

  ``jobqueue-local`` is dask-jobqueue's own stand-in that runs each "batch
  job" as a local process through the same job-script machinery: the tests
  use it, a user can dry-run a spec with it.

Workers run the simulator and harness binaries of this checkout: they must
see its files at the same path (a shared file system) and its virtualenv.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import yaml

from siftqual.ground.errors import SiftqualError

#: ``scheduler:`` of a cluster spec -> the dask_jobqueue class that runs it.
SCHEDULERS = {
    "slurm": "SLURMCluster",
    "pbs": "PBSCluster",
    "lsf": "LSFCluster",
    "sge": "SGECluster",
    "htcondor": "HTCondorCluster",
    "moab": "MoabCluster",
    "oar": "OARCluster",
    "jobqueue-local": "LocalCluster",
}
_SPEC_KEYS = {"scheduler", "jobs", "wait", "cluster"}


def is_cluster_spec(value: str) -> bool:
    """True for a ``--dask`` value that names a cluster spec file."""
    return value.endswith((".yaml", ".yml"))


def read_spec(path: Path) -> dict[str, Any]:
    """A validated cluster spec (one-line errors naming the file and key)."""
    try:
        doc = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise SiftqualError(
            f"--dask {path}: cannot read the cluster spec ({exc.strerror})"
        ) from None
    except yaml.YAMLError:
        raise SiftqualError(f"--dask {path}: the cluster spec is not valid YAML") from None
    if not isinstance(doc, dict):
        raise SiftqualError(f"--dask {path}: a cluster spec is a mapping")
    unknown = set(doc) - _SPEC_KEYS
    if unknown:
        raise SiftqualError(f"--dask {path}: unknown keys {sorted(unknown)}")
    if doc.get("scheduler") not in SCHEDULERS:
        raise SiftqualError(f"--dask {path}: scheduler must be one of {', '.join(SCHEDULERS)}")
    for key, default in (("jobs", 1), ("wait", 600)):
        v = doc.setdefault(key, default)
        if not isinstance(v, int) or isinstance(v, bool) or v < 1:
            raise SiftqualError(f"--dask {path}: {key} must be a whole number of at least 1")
    cluster = doc.setdefault("cluster", {})
    if not isinstance(cluster, dict):
        raise SiftqualError(f"--dask {path}: cluster must map keyword arguments to values")
    return doc


def _jobqueue_cluster(spec: dict[str, Any]) -> Any:
    if spec["scheduler"] == "jobqueue-local":
        from dask_jobqueue import local as module
    else:
        import dask_jobqueue as module
    cls = getattr(module, SCHEDULERS[spec["scheduler"]])
    kwargs = {"cores": 1, "memory": "2GB", "processes": 1, **spec["cluster"]}
    try:
        return cls(**kwargs)
    except (TypeError, ValueError) as exc:
        raise SiftqualError(f"--dask: cluster {spec['scheduler']}: {exc}") from None


@contextlib.contextmanager
def client(value: str, workers: int = 1) -> Iterator[Any]:
    """A ``distributed.Client`` for a ``--dask`` value, and the cluster behind it
    closed afterwards when this call started it (``local``, a cluster spec)."""
    from distributed import Client, LocalCluster

    cluster: Any = None
    try:
        if value == "local":
            cluster = LocalCluster(
                n_workers=max(1, workers),
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
            )
            c = Client(cluster)
        elif is_cluster_spec(value):
            spec = read_spec(Path(value))
            cluster = _jobqueue_cluster(spec)
            cluster.scale(jobs=spec["jobs"])
            c = Client(cluster)
            try:
                c.wait_for_workers(1, timeout=spec["wait"])
            except TimeoutError:
                raise SiftqualError(
                    f"--dask {value}: no worker joined in {spec['wait']} s "
                    f"(see the batch scheduler's queue and the job's log)"
                ) from None
        else:
            try:
                c = Client(value, timeout="10s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise SiftqualError(f"--dask {value}: cannot connect ({exc})") from None
        try:
            yield c
        finally:
            c.close()
    finally:
        if cluster is not None:
            cluster.close()
