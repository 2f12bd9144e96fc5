"""Where a batch runs: local threads, local processes, Dask distributed or Ray.

Each engine gets the jobs as they are (plain dicts, see :mod:`tetraj.batch.spec`) and a module-level
task (``tetraj.batch.run_job``); tetraj schedules nothing itself. :func:`run` calls ``done(outcome)`` on
the calling thread as each job finishes, in completion order, and returns ``True`` when a Ctrl-C
stopped the batch: pending jobs are cancelled, running ones stopped (threads: at the next PSO
iteration; processes, Dask, Ray: cancelled or left to finish on their worker) and not reported.

Dask and Ray are optional (``pip install "tetraj[dask]"`` / ``"tetraj[ray]"``); they are imported
only when chosen.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import signal
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, ThreadPoolExecutor, as_completed
from typing import Any

from ..config.errors import ConfigError

__all__ = ["ENGINES", "run", "default_workers"]

#: The engines, the first the default.
ENGINES = ("threads", "processes", "dask", "ray")

Task = Callable[..., Any]
Done = Callable[[Any], None]


def default_workers(threads_per_plan: int) -> int:
    """Concurrent plans by default: the cores divided by the PSO threads of each plan, at least 1."""
    return max(1, (os.cpu_count() or 1) // threads_per_plan)


def run(
    engine: str,
    jobs: Sequence[dict],
    task: Task,
    done: Done,
    workers: int,
    threads_per_plan: int = 1,
    address: str | None = None,
) -> bool:
    """Run ``task(job)`` for every job on ``engine``; see the module docstring. Returns ``interrupted``."""
    if engine not in ENGINES:
        raise ConfigError(f"engine: expected one of {', '.join(ENGINES)}, got {engine!r}")
    if address is not None and engine not in ("dask", "ray"):
        raise ConfigError(f"address: only the dask and ray engines take one, not {engine!r}")
    if not jobs:
        return False
    runner = {"threads": _threads, "processes": _processes, "dask": _dask, "ray": _ray}[engine]
    return runner(list(jobs), task, done, workers, threads_per_plan, address)


def _collect(futures: Sequence[Future], done: Done) -> None:
    for f in as_completed(futures):
        done(f.result())


def _threads(jobs: list, task: Task, done: Done, workers: int, _tpp: int, _address: Any) -> bool:
    stop = threading.Event()  # set by a Ctrl-C: each running PSO stops at its next iteration
    with ThreadPoolExecutor(max_workers=min(workers, len(jobs))) as pool:
        futures = [pool.submit(task, job, stop) for job in jobs]
        try:
            _collect(futures, done)
        except KeyboardInterrupt:
            stop.set()
            for f in futures:
                f.cancel()
            return True
    return False


def _ignore_sigint() -> None:
    """Process-pool workers leave Ctrl-C to the parent, which cancels the batch."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _terminate_workers(pool: ProcessPoolExecutor) -> None:
    """Stop the pool's worker processes now (they ignore SIGINT): ``terminate_workers()`` of Python
    3.14, else each process of the pool."""
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        process.terminate()


def _processes(jobs: list, task: Task, done: Done, workers: int, _tpp: int, _address: Any) -> bool:
    # spawn: a fresh interpreter per worker, safe whatever threads the parent runs
    pool = ProcessPoolExecutor(
        max_workers=min(workers, len(jobs)),
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_ignore_sigint,
    )
    futures = [pool.submit(task, job) for job in jobs]
    try:
        _collect(futures, done)
    except KeyboardInterrupt:
        for f in futures:
            f.cancel()
        _terminate_workers(pool)  # the running plans are stopped, unreported
        pool.shutdown(wait=True, cancel_futures=True)
        return True
    pool.shutdown(wait=True)
    return False


def _dask(jobs: list, task: Task, done: Done, workers: int, tpp: int, address: str | None) -> bool:
    try:
        from dask.distributed import Client, LocalCluster
        from dask.distributed import as_completed as dask_completed
    except ImportError as e:
        raise ConfigError(f'engine "dask" needs dask.distributed: pip install "tetraj[dask]" ({e})') from e
    cluster = None
    if address is None:
        cluster = LocalCluster(
            n_workers=min(workers, len(jobs)),
            threads_per_worker=tpp,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
    client = Client(cluster if cluster is not None else address)
    try:
        futures = [client.submit(task, job, pure=False) for job in jobs]
        try:
            for f in dask_completed(futures):
                done(f.result())
        except KeyboardInterrupt:
            client.cancel(futures)
            return True
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return False


def _ray(jobs: list, task: Task, done: Done, workers: int, tpp: int, address: str | None) -> bool:
    try:
        import ray
    except ImportError as e:
        raise ConfigError(f'engine "ray" needs ray: pip install "tetraj[ray]" ({e})') from e
    started = not ray.is_initialized()
    if started:
        local = {"num_cpus": workers * tpp, "include_dashboard": False} if address is None else {}
        ray.init(address=address, logging_level=logging.ERROR, log_to_driver=False, **local)
    try:
        remote = ray.remote(num_cpus=tpp, max_retries=0)(task)
        pending = [remote.remote(job) for job in jobs]
        try:
            while pending:
                ready, pending = ray.wait(pending, num_returns=1)
                done(ray.get(ready[0]))
        except KeyboardInterrupt:
            for ref in pending:
                ray.cancel(ref, force=True)
            return True
    finally:
        if started:
            ray.shutdown()
    return False
