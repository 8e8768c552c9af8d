"""A sosmc study split into shards over a ``dask.distributed`` cluster.

    from dask.distributed import Client
    import sosmc.dask
    client = Client(...)                      # a LocalCluster, dask-jobqueue's SLURMCluster, dask-kubernetes, ...
    study = sosmc.dask.montecarlo(client, runs=10_000, spread=20, presets=["reference", "s33"])

The same keyword arguments as ``sosmc.montecarlo``, ``sosmc.sweep`` and
``sosmc.batch`` (except ``shard``, which this module chooses). The study is
built and validated here (a bad argument raises before anything is sent),
sent once to the workers, and run as ``shards`` interleaved slices (the core's
``Shard``, ``--shard I/N``), one task each; the parts come back and are joined
in index order by the core's ``merge``, which checks that every shard is there
once and whole. Every run's row depends only on the study and its index, so
the result equals the local call's, row for row and byte for byte
(``to_csv()``).

Needs ``pip install sosmc[dask]`` (dask[distributed]); every worker needs the
``sosmc`` package too.
"""

from __future__ import annotations

from typing import Any, List, Optional

from . import Spec, Study, _sosmc, batch_spec, montecarlo_spec, sweep_spec

__all__ = ["batch", "montecarlo", "run_spec", "sweep"]


def _run_shard(spec: Spec, index: int, count: int, threads: int) -> Any:
    """One task on a worker: shard index/count of the study (the GIL released while it runs)."""
    return spec.run(shard=(index, count), threads=threads)


def _cluster_threads(client: Any) -> int:
    workers = client.scheduler_info().get("workers", {})
    return max(1, sum(int(w.get("nthreads", 1)) for w in workers.values()))


def run_spec(client: Any, spec: Spec, shards: Optional[int] = None, threads: int = 1) -> Study:
    """Runs a built study (``sosmc.montecarlo_spec(...)`` etc.) over ``client``.

    ``shards`` (default: the cluster's worker threads, so each thread flies one
    slice) is the number of tasks; ``threads`` is the pool size each task uses
    on its worker (1: one task per worker thread, dask's own model; 0: every
    core of the worker). Returns the whole study, rows in index order.
    """
    if not isinstance(spec, Spec):
        raise TypeError(f"spec: expected a sosmc.Spec, not {type(spec).__name__}")
    n = _cluster_threads(client) if shards is None else int(shards)
    if n < 1:
        raise ValueError("shards: must be at least 1")
    n = max(1, min(n, len(spec)))
    # Sent once to every worker, not once per task (a sweep's or batch's scenarios are
    # not small); broadcast, or the scheduler would run every task where the one copy is;
    # unhashed, so that a second call does not meet the first's copy as it is released.
    [remote] = client.scatter([spec], broadcast=True, hash=False)
    futures = client.map(
        _run_shard,
        [remote] * n,
        range(1, n + 1),
        [n] * n,
        [int(threads)] * n,
        pure=False,
        key=[f"sosmc-{spec.kind}-{spec.fingerprint}-shard-{i}-of-{n}" for i in range(1, n + 1)],
    )
    parts: List[Any] = client.gather(futures)
    return Study(_sosmc.merge(parts))


def montecarlo(client: Any, *, shards: Optional[int] = None, threads: int = 1, **kwargs: Any) -> Study:
    """``sosmc.montecarlo(**kwargs)`` over ``client``: equal to the local call."""
    if "shard" in kwargs:
        raise TypeError("sosmc.dask chooses the shards itself: give shards=N, not shard=")
    return run_spec(client, montecarlo_spec(**kwargs), shards, threads)


def sweep(client: Any, *args: Any, shards: Optional[int] = None, threads: int = 1, **kwargs: Any) -> Study:
    """``sosmc.sweep(x, y, **kwargs)`` over ``client``: equal to the local call."""
    if "shard" in kwargs:
        raise TypeError("sosmc.dask chooses the shards itself: give shards=N, not shard=")
    return run_spec(client, sweep_spec(*args, **kwargs), shards, threads)


def batch(client: Any, *args: Any, shards: Optional[int] = None, threads: int = 1, **kwargs: Any) -> Study:
    """``sosmc.batch(scenarios or patches=..., **kwargs)`` over ``client``: equal to the local call."""
    if "shard" in kwargs:
        raise TypeError("sosmc.dask chooses the shards itself: give shards=N, not shard=")
    return run_spec(client, batch_spec(*args, **kwargs), shards, threads)
