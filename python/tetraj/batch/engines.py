"""Where a batch runs: local threads, local processes, Dask distributed or Ray.

Each engine gets the jobs as they are (plain dicts, see :mod:`tetraj.batch.spec`) and a module-level
task (``tetraj.batch.run_job``); tetraj schedules nothing itself. :func:`run` calls ``done(outcome)`` on
the calling thread as each job finishes, in completion order, and returns ``True`` when a Ctrl-C
stopped the batch: pending jobs are cancelled, running ones stopped (threads: at the next PSO
iteration; processes, Dask, Ray: cancelled or left to finish on their worker) and not reported.

Dask and Ray are optional (``pip install "tetraj[dask]"`` / ``"tetraj[ray]"``); they are imported
only when chosen. A Dask scheduler or Ray cluster address must answer within ``timeout`` seconds
(:data:`DEFAULT_CONNECT_TIMEOUT`, at most :data:`MAX_CONNECT_TIMEOUT`): its host and port are tried with
a plain TCP connection first, so an unreachable address fails in one line (ConfigError naming it) instead
of the engine's own retries.
"""

from __future__ import annotations

import os
import signal
import threading
import uuid
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # (concurrent.futures and multiprocessing are imported by the engines that use them)
    from concurrent.futures import Future, ProcessPoolExecutor

from ..config.errors import ConfigError
from ..install_hint import install_hint
from ..interrupts import held_signals, settle, sigint_blocked
from .stops import stop as stop_plans

__all__ = [
    "ENGINES",
    "DEFAULT_CONNECT_TIMEOUT",
    "MAX_CONNECT_TIMEOUT",
    "run",
    "check_engine",
    "default_workers",
]

#: The engines, the first the default.
ENGINES = ("threads", "processes", "dask", "ray")

#: Seconds a Dask scheduler or Ray cluster address has to answer (``--connect-timeout``), and the most
#: one may be given.
DEFAULT_CONNECT_TIMEOUT = 10.0
MAX_CONNECT_TIMEOUT = 600.0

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
    timeout: float = DEFAULT_CONNECT_TIMEOUT,
) -> bool:
    """Run ``task(job)`` for every job on ``engine``; see the module docstring. Returns ``interrupted``."""
    check_engine(engine, address, timeout)
    if not jobs:
        return False
    if address is not None:
        _probe(engine, address, timeout)
    if engine in ("threads", "processes"):
        runner = _threads if engine == "threads" else _processes
        return runner(list(jobs), task, done, workers)
    runner = _dask if engine == "dask" else _ray
    return runner(list(jobs), task, done, workers, threads_per_plan, address, timeout)


def check_engine(engine: str, address: str | None, timeout: float) -> None:
    """The engine's name, address and connection timeout, or ConfigError naming the wrong one."""
    if engine not in ENGINES:
        raise ConfigError(f"engine: expected one of {', '.join(ENGINES)}, got {engine!r}")
    if address is not None and engine not in ("dask", "ray"):
        raise ConfigError(f"address: only the dask and ray engines take one, not {engine!r}")
    ok = isinstance(timeout, (int, float)) and not isinstance(timeout, bool)
    if not (ok and 0 < timeout <= MAX_CONNECT_TIMEOUT):
        raise ConfigError(
            f"connect_timeout (--connect-timeout): expected a time > 0 and <= {MAX_CONNECT_TIMEOUT:g} s, "
            f"got {timeout!r}"
        )


def _host_port(address: str) -> tuple[str, int] | None:
    """(host, port) of ``[scheme://]host:port``; None for what names no TCP endpoint (``auto``, ...)."""
    rest = address.split("://", 1)[-1].split("/", 1)[0]
    host, sep, port = rest.rpartition(":")
    if not sep or not port.isdigit() or not host:
        return None
    return host.strip("[]"), int(port)


def _probe(engine: str, address: str, timeout: float) -> None:
    """A TCP connection to the address within ``timeout`` s, or ConfigError in one line."""
    endpoint = _host_port(address)
    if endpoint is None:
        return
    what = "Dask scheduler (--scheduler)" if engine == "dask" else "Ray cluster (--address)"
    try:
        import socket  # (the engines import what they use: `import tetraj` stays light)

        socket.create_connection(endpoint, timeout=timeout).close()
    except OSError as e:
        reason = "no answer" if isinstance(e, TimeoutError) else (e.strerror or type(e).__name__)
        raise ConfigError(
            f"address: the {what} {address!r} did not answer within {timeout:g} s ({reason}); "
            "is it running? (raise --connect-timeout for a slow network)"
        ) from None


def _collect(futures: Sequence[Future], done: Done) -> bool:
    """``done`` of each future as it completes; True when a Ctrl-C stopped the wait."""
    from concurrent.futures import as_completed

    try:
        for f in as_completed(futures):
            done(f.result())
    except KeyboardInterrupt:
        return True
    return False


def _cancel(futures: Sequence[Any]) -> Callable[[], None]:
    return lambda: [f.cancel() for f in futures]


def _threads(jobs: list, task: Task, done: Done, workers: int) -> bool:
    from concurrent.futures import ThreadPoolExecutor

    stop = threading.Event()  # set by a Ctrl-C: each running PSO stops at its next iteration
    pool = ThreadPoolExecutor(max_workers=min(workers, len(jobs)))
    futures: list[Future] = []
    interrupted = True
    try:
        futures = [pool.submit(task, job, stop) for job in jobs]
        interrupted = _collect(futures, done)
    finally:  # a Ctrl-C at any point (even a second one during this) ends here, the pool joined
        steps = (stop.set, _cancel(futures)) if interrupted else ()
        settle(*steps, lambda: pool.shutdown(wait=True, cancel_futures=interrupted))
    return interrupted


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


def _processes(jobs: list, task: Task, done: Done, workers: int) -> bool:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    # spawn: a fresh interpreter per worker, safe whatever threads the parent runs
    pool = ProcessPoolExecutor(
        max_workers=min(workers, len(jobs)),
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_ignore_sigint,
    )
    futures: list[Future] = []
    interrupted = True
    try:
        with sigint_blocked():  # the workers start (at the submits) with SIGINT blocked, inherited
            futures = [pool.submit(task, job) for job in jobs]
        interrupted = _collect(futures, done)
    finally:  # the running plans are stopped, unreported
        steps = (_cancel(futures), lambda: _terminate_workers(pool)) if interrupted else ()
        settle(*steps, lambda: pool.shutdown(wait=True, cancel_futures=interrupted))
    return interrupted


def _dask(
    jobs: list, task: Task, done: Done, workers: int, tpp: int, address: str | None, timeout: float
) -> bool:
    import logging

    try:
        from dask.distributed import Client, LocalCluster
        from dask.distributed import as_completed as dask_completed
    except ImportError as e:
        raise ConfigError(f'engine "dask" needs dask.distributed: {install_hint("dask")} ({e})') from e
    cluster = None
    if address is None:  # its processes inherit SIGINT ignored: a Ctrl-C is the client's to handle
        with held_signals():  # (else a worker can print its own KeyboardInterrupt traceback)
            cluster = LocalCluster(
                n_workers=min(workers, len(jobs)),
                threads_per_worker=tpp,
                processes=True,
                dashboard_address=None,
                # the scheduler's HTTP server (health, metrics) on a free port: on its default, 8787,
                # a second local batch warned "Port 8787 is already in use" on stderr
                scheduler_kwargs={"dashboard_address": ":0"},
                # CRITICAL: a worker whose heartbeat is in flight while the cluster closes logs an ERROR
                # with two tracebacks ("Failed to communicate with scheduler during heartbeat", an open
                # Dask race: dask/distributed#7105); a task's own errors are its row, not Dask's logs
                silence_logs=logging.CRITICAL,
            )
    try:
        client = (
            Client(cluster, timeout=timeout)
            if cluster is not None
            else _dask_client(Client, address, timeout)
        )
    except OSError as e:
        if cluster is not None:
            cluster.close()
        raise ConfigError(f"address: the Dask scheduler {address!r}: {str(e).splitlines()[0]}") from None
    futures: list = []
    interrupted = True
    token = uuid.uuid4().hex  # this batch's plans on the workers (tetraj.batch.stops)
    try:
        futures = [client.submit(task, job, token=token, pure=False) for job in jobs]
        # with_results: each result fetched on the client's event-loop thread; this thread waits on a
        # queue only, never in Dask's sync(), which a Ctrl-C there breaks (a tornado traceback from its
        # cancel callback, distributed 2026.11)
        for _, outcome in dask_completed(futures, with_results=True):
            done(outcome)
        interrupted = False
    except KeyboardInterrupt:
        pass
    finally:  # stopped: the pending jobs cancelled, the running plans stopped before the workers end
        steps = (
            [lambda: client.cancel(futures), lambda: _dask_stop_plans(client, token)] if interrupted else []
        )
        settle(*steps, client.close, *([cluster.close] if cluster is not None else []))
    return interrupted


def _dask_stop_plans(client: Any, token: str) -> None:
    """On every worker, the batch's running plans stopped and waited for (:func:`tetraj.batch.stops.stop`):
    Dask's cancel leaves a running task to finish, and a worker process that ends under a plan aborts
    ("terminate called without an active exception"). A worker that is gone has nothing to stop."""
    try:
        client.run(stop_plans, token)
    except Exception:  # noqa: BLE001 - the connection or a worker lost: nothing left running there
        pass


def _dask_client(Client: Any, address: str, timeout: float) -> Any:
    """``Client(address)`` within ``timeout`` s, or ConfigError: a port that accepts the connection but
    never answers Dask's handshake (not a scheduler) blocks ``Client`` whatever its ``timeout``, so it
    is made on a daemon thread that is given up on (left to the end of the process)."""
    box: dict[str, Any] = {}

    def connect() -> None:
        try:
            box["client"] = Client(address, timeout=timeout)
        except Exception as e:  # handed to the caller
            box["error"] = e

    thread = threading.Thread(target=connect, name="tetraj-dask-connect", daemon=True)
    thread.start()
    thread.join(timeout)
    if "error" in box:
        raise box["error"]
    if "client" not in box:
        raise ConfigError(
            f"address: the Dask scheduler (--scheduler) {address!r} did not answer within {timeout:g} s "
            "(it accepts connections but no Dask handshake came: is it a Dask scheduler?)"
        )
    return box["client"]


def _ray(
    jobs: list, task: Task, done: Done, workers: int, tpp: int, address: str | None, timeout: float
) -> bool:
    import logging

    try:
        import ray
    except ImportError as e:
        raise ConfigError(f'engine "ray" needs ray: {install_hint("ray")} ({e})') from e
    started = not ray.is_initialized()
    if started:
        local = {"num_cpus": workers * tpp, "include_dashboard": False} if address is None else {}
        on_term = signal.getsignal(signal.SIGTERM) if _main_thread() else None
        try:
            ray.init(address=address, logging_level=logging.ERROR, log_to_driver=False, **local)
        except ConnectionError as e:  # e.g. "auto" with no cluster running
            line = str(e).splitlines()[0] if str(e) else type(e).__name__
            raise ConfigError(f"address: the Ray cluster (--address) {address!r}: {line}") from None
        if on_term is not None:  # ray.init installs its own (sys.exit); ours stops the batch as Ctrl-C
            signal.signal(signal.SIGTERM, on_term)
    pending: list = []
    interrupted = True
    try:
        remote = ray.remote(num_cpus=tpp, max_retries=0)(task)
        pending = [remote.remote(job) for job in jobs]
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            done(ray.get(ready[0]))
        interrupted = False
    except KeyboardInterrupt:
        pass
    finally:
        steps = [lambda: [ray.cancel(ref, force=True) for ref in pending]] if interrupted else []
        settle(*steps, *([ray.shutdown] if started else []))
    return interrupted


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()
