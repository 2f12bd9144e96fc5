"""Stopping the plans running in an engine's worker process (Dask), before the process ends.

A Dask worker runs each task on a daemon thread of its executor. If the worker process ends while one of
our plans is still running there (a cancelled batch: Dask's cancel does not stop a running task), the
interpreter finalises under it, and when the plan returns from C++ and takes the GIL back, Python 3.11
ends the thread with ``pthread_exit``, unwinding through pybind11's ``gil_scoped_release`` destructor:
``std::terminate`` ("terminate called without an active exception", the worker aborts, and the batch
prints the worker's and its scheduler's tracebacks). So every plan run by :func:`tetraj.batch.run_job` in
a worker is registered here under its batch's token and polls an event at every PSO iteration:

- :func:`stop` (run on every worker by the Dask engine on a Ctrl-C, ``Client.run``) sets the event of one
  batch and waits, at most :data:`STOP_WAIT` seconds, until its plans have returned (the PSO stops at its
  next iteration; a problem's set-up, its IK grid, is not interruptible and is waited for);
- :func:`stop_all` (``atexit``, registered with the first plan) does the same for every batch before the
  interpreter finalises: a worker closed some other way (its nanny, a cluster shut down) also ends cleanly.

Other batches on a shared cluster keep running: only the token's plans stop.
"""

from __future__ import annotations

import atexit
import threading
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["STOP_WAIT", "running", "running_plans", "stop", "stop_all"]

#: The most seconds :func:`stop` and :func:`stop_all` wait for the plans to return.
STOP_WAIT = 10.0

_lock = threading.Condition()
_events: dict[str, threading.Event] = {}  # per batch token: set when the batch is stopped
_running: dict[str, int] = {}  # per batch token: plans running in this process
_state = {"atexit": False, "closing": False}


@contextmanager
def running(token: str) -> Iterator[threading.Event]:
    """While the body plans a job of batch ``token``: the event that says stop (already set when the
    batch, or this process, is stopping)."""
    with _lock:
        if not _state["atexit"]:
            atexit.register(stop_all)
            _state["atexit"] = True
        event = _events.setdefault(token, threading.Event())
        if _state["closing"]:
            event.set()
        _running[token] = _running.get(token, 0) + 1
    try:
        yield event
    finally:
        with _lock:
            _running[token] -= 1
            if not _running[token]:
                del _running[token]
                if not event.is_set():  # (a stopped batch's event stays: its late jobs return at once)
                    del _events[token]
            _lock.notify_all()


def stop(token: str, wait: float = STOP_WAIT) -> int:
    """Stop the plans of batch ``token`` in this process; the number still running after ``wait`` s."""
    with _lock:
        _events.setdefault(token, threading.Event()).set()
        _lock.wait_for(lambda: token not in _running, timeout=wait)
        return _running.get(token, 0)


def stop_all(wait: float = STOP_WAIT) -> int:
    """Stop every plan in this process (its exit); the number still running after ``wait`` s."""
    with _lock:
        _state["closing"] = True
        for event in _events.values():
            event.set()
        _lock.wait_for(lambda: not _running, timeout=wait)
        return sum(_running.values())


def running_plans(token: str | None = None) -> int:
    """The plans registered in this process (of batch ``token``, or of all)."""
    with _lock:
        return _running.get(token, 0) if token is not None else sum(_running.values())
