"""The engines of :func:`dynstab.study`: how a study's cases reach Dask, Ray or a
``concurrent.futures`` executor (docs/studies.md, "From Python").

A worker receives plain data only — the plan's document as JSON text (paths absolute) and a
chunk of case numbers — and calls :func:`run_chunk`, a module-level function, so it pickles by
reference (the worker imports ``dynstab``; nothing of the client's session travels). Each case
depends only on the plan and its number, so the rows are the same whatever the engine, the
chunking or the worker a retry lands on.
"""

from __future__ import annotations

import concurrent.futures
import json
import math
import os
import sys
from typing import Any, List, Sequence

from . import _native

# Retries of a chunk whose task raised (Dask `retries`); a chunk whose worker died is
# rescheduled by the engine itself (Dask's `distributed.scheduler.allowed-failures`, 3 by
# default; Ray's `max_retries`).
DASK_RETRIES = 2
RAY_MAX_RETRIES = 3

# Chunks per worker thread when chunk_size is not given: enough for the engine to even out
# slow cases and a lost worker, few enough that a chunk's call costs little beside its cases.
CHUNKS_PER_SLOT = 4


def run_chunk(plan_json: str, cases: Sequence[int]) -> str:
    """Runs cases ``cases`` of the plan (its document as JSON text, from
    ``_native.study_plan``) on one thread and returns their rows as JSON text: what each Dask
    or Ray task runs. A failing case is a row with its error."""
    return _native.study_cases(plan_json, json.dumps([int(c) for c in cases]))


class _Engine:
    """Runs chunks of cases somewhere and returns their rows (JSON texts) in chunk order."""

    name = "engine"

    def slots(self) -> int:
        raise NotImplementedError

    def run(self, plan_json: str, chunks: List[List[int]]) -> List[str]:
        raise NotImplementedError


class _Dask(_Engine):
    name = "dask"

    def __init__(self, client: Any):
        self.client = client

    def slots(self) -> int:
        # Worker threads known now (a cluster that scales later: give chunk_size).
        return sum(self.client.nthreads().values())

    def run(self, plan_json: str, chunks: List[List[int]]) -> List[str]:
        futures = self.client.map(
            run_chunk, [plan_json] * len(chunks), chunks, retries=DASK_RETRIES, pure=False
        )
        try:
            return self.client.gather(futures)
        finally:
            # Nothing left running on the cluster when the study ends (also on an error).
            self.client.cancel(futures)


_RAY_TASK = None


class _Ray(_Engine):
    name = "ray"

    def __init__(self, address: Any):
        import ray

        self.ray = ray
        if not ray.is_initialized():
            ray.init(address=address)

    def slots(self) -> int:
        return int(self.ray.cluster_resources().get("CPU", 0))

    def run(self, plan_json: str, chunks: List[List[int]]) -> List[str]:
        global _RAY_TASK
        ray = self.ray
        if _RAY_TASK is None:
            _RAY_TASK = ray.remote(num_cpus=1, max_retries=RAY_MAX_RETRIES)(run_chunk)
        plan = ray.put(plan_json)
        refs = [_RAY_TASK.remote(plan, chunk) for chunk in chunks]
        try:
            return ray.get(refs)
        except BaseException:
            for r in refs:
                ray.cancel(r)
            raise


class _Futures(_Engine):
    name = "futures"

    def __init__(self, executor: concurrent.futures.Executor):
        self.executor = executor

    def slots(self) -> int:
        return int(getattr(self.executor, "_max_workers", 0) or os.cpu_count() or 1)

    def run(self, plan_json: str, chunks: List[List[int]]) -> List[str]:
        futures = [self.executor.submit(run_chunk, plan_json, chunk) for chunk in chunks]
        try:
            return [f.result() for f in futures]
        finally:
            for f in futures:
                f.cancel()


def engine(executor: Any) -> _Engine:
    """The engine of ``executor``: a ``dask.distributed.Client``; ``"ray"`` (the Ray
    session of ``ray.init``, started with its defaults if there is none), a Ray address
    (``"auto"``, ``"ray://host:10001"``) or the ``ray`` module; or a
    ``concurrent.futures.Executor`` (a process or thread pool, mpi4py's ``MPIPoolExecutor``)."""
    module = type(executor).__module__.split(".")[0]
    if module == "distributed" and hasattr(executor, "map") and hasattr(executor, "gather"):
        return _Dask(executor)
    if executor is sys.modules.get("ray") or executor == "ray":
        return _Ray(None)
    if isinstance(executor, str) and (executor == "auto" or executor.startswith("ray://")):
        return _Ray(executor)
    if isinstance(executor, concurrent.futures.Executor):
        return _Futures(executor)
    raise TypeError(
        f"executor={executor!r}: expected None (local threads), a dask.distributed.Client, "
        "'ray' or a Ray address ('auto', 'ray://host:port'), or a concurrent.futures.Executor"
    )


def chunks_of(cases: range, slots: int, chunk_size: Any) -> List[List[int]]:
    """The run's cases in chunks of ``chunk_size`` (default: about CHUNKS_PER_SLOT chunks per
    worker thread, at least one case each), in case order."""
    if chunk_size is None:
        size = max(1, math.ceil(len(cases) / (CHUNKS_PER_SLOT * max(1, slots))))
    else:
        if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
            raise ValueError(f"chunk_size={chunk_size!r}: expected a whole number of cases ≥ 1")
        size = chunk_size
    return [list(cases[i:i + size]) for i in range(0, len(cases), size)]
