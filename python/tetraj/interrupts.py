"""Ctrl-C and SIGTERM: a command stops once, and its clean-up runs to its end whatever signals follow.

A first SIGINT (Ctrl-C) or, in the CLI, SIGTERM raises KeyboardInterrupt: the long phase stops and the
command winds down (a batch cancels its jobs and writes its table; exit 130). Further signals while it
winds down (Ctrl-C pressed twice, ``timeout -s INT``, which signals the process and its group) must not
raise a second KeyboardInterrupt in the middle of that clean-up: :func:`interrupt_once` (the CLI's
handlers) raises only on the first signal of a command, and :func:`settle` (every clean-up step, also
from the Python API) runs each step with the signals ignored. Both only on the main thread (elsewhere
Python receives no signals).
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

__all__ = ["interrupt_once", "held_signals", "sigint_blocked", "settle"]

_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


def _restore(saved: dict) -> None:
    for sig, handler in saved.items():
        signal.signal(sig, handler if handler is not None else signal.SIG_DFL)


@contextmanager
def interrupt_once(last: bool = False) -> Iterator[None]:
    """While a CLI command runs: the first SIGINT or SIGTERM raises KeyboardInterrupt, every later one
    is ignored (the command is already stopping). The handlers are restored after, except with
    ``last`` (the command is the process's: ``tetraj ...``) once a signal came: then the signals stay
    ignored, so that one arriving between the command's end and the process's (the third of three
    Ctrl-C) cannot turn exit 130 into a death by SIGINT."""
    if not _main_thread():
        yield
        return
    fired: list[int] = []

    def handler(signum: int, frame: Any) -> None:
        if not fired:
            fired.append(signum)
            raise KeyboardInterrupt

    saved = {sig: signal.signal(sig, handler) for sig in _SIGNALS}
    try:
        yield
    finally:
        _restore({sig: signal.SIG_IGN for sig in _SIGNALS} if last and fired else saved)


@contextmanager
def held_signals() -> Iterator[None]:
    """SIGINT and SIGTERM ignored while the body runs (a clean-up step), the handlers restored after."""
    if not _main_thread():
        yield
        return
    saved = {sig: signal.signal(sig, signal.SIG_IGN) for sig in _SIGNALS}
    try:
        yield
    finally:
        _restore(saved)


@contextmanager
def sigint_blocked() -> Iterator[None]:
    """SIGINT blocked in this thread while the body runs, then unblocked: a Ctrl-C meanwhile is delivered
    then, not lost. A worker process started meanwhile inherits the mask across exec, so a Ctrl-C sent to
    the process group while it starts (before its initializer ignores SIGINT) cannot raise a
    KeyboardInterrupt in its start-up and print a traceback; SIGTERM stays deliverable (terminate)."""
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGINT])
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)


def settle(*steps: Callable[[], Any]) -> None:
    """Run each clean-up step to its end with :func:`held_signals`; a KeyboardInterrupt raised before
    the handlers were swapped (a second signal microseconds after the first) repeats the step (every
    step is idempotent: set a flag, cancel, shut down, write a file, print a line)."""
    pending = list(steps)
    while True:
        try:
            with held_signals():
                while pending:
                    _to_its_end(pending[0])
                    pending.pop(0)
            return
        except KeyboardInterrupt:  # landed while the handlers were being swapped
            continue


def _to_its_end(step: Callable[[], Any]) -> None:
    while True:
        try:
            step()
            return
        except KeyboardInterrupt:
            continue
