"""A long optimisation runs without the GIL and still stops on Ctrl-C (SIGINT), without hanging.

A second Python thread records a timestamp every 5 ms. Only the ticks between two timestamps taken
around the optimize() call count: if the call held the GIL, that thread could not run while it
lasts (it would tick before the call and after it, never during it), so the test asks for ticks
all through the call, in each of its quarters."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

from sigint_child import SIGINT_AT_DEFAULT

PAPER = Path(__file__).resolve().parents[2] / "examples" / "paper.toml"

SCRIPT = (
    SIGINT_AT_DEFAULT
    + f"""
import sys, threading, time, tetraj
p = tetraj.load({str(PAPER)!r})
ticks = []
stop = threading.Event()


def tick():
    while not stop.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.005)


t = threading.Thread(target=tick, daemon=True)
t.start()
print("started", flush=True)
t0 = time.perf_counter()
try:
    p.optimize(seed=1, iterations=100000)
except KeyboardInterrupt:
    t1 = time.perf_counter()
    stop.set()
    t.join()
    quarters = [0, 0, 0, 0]
    for x in ticks:
        if t0 < x < t1:
            quarters[min(3, int(4 * (x - t0) / (t1 - t0)))] += 1
    print("interrupted", f"{{t1 - t0:.3f}}", *quarters, flush=True)
    sys.exit(0)
sys.exit(1)
"""
)


def test_sigint_stops_a_long_optimisation_that_holds_no_gil():
    proc = subprocess.Popen(
        [sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert proc.stdout.readline().strip() == "started"
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    word, duration, *quarters = out.split()
    assert word == "interrupted"
    duration, quarters = float(duration), [int(q) for q in quarters]
    assert duration >= 0.9  # the call ran until the signal
    # ~50 ticks per quarter on an idle machine; a shared one still gives several. A call holding
    # the GIL gives none (at most one per PSO iteration, if its signal check let the thread in).
    assert all(q >= 5 for q in quarters), quarters
    assert sum(quarters) >= 40, quarters


SLEEPER = """
import sys, time
print("started", flush=True)
try:
    time.sleep(60)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(0)
sys.exit(1)
"""


def _started_with_sigint_ignored_and_blocked(script: str) -> subprocess.Popen:
    """A child started as from ``pytest ... &`` in a script: SIGINT ignored, and blocked too."""
    handler = signal.signal(signal.SIGINT, signal.SIG_IGN)
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGINT])
    try:
        return subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        signal.signal(signal.SIGINT, handler)


def test_the_children_stop_on_sigint_whatever_the_pytest_process_inherited():
    """The Ctrl-C tests' children (sigint_child.SIGINT_AT_DEFAULT first) stop on SIGINT even when the
    pytest process has it ignored and blocked; the same child without those lines does not."""
    plain = _started_with_sigint_ignored_and_blocked(SLEEPER)
    fixed = _started_with_sigint_ignored_and_blocked(SIGINT_AT_DEFAULT + SLEEPER)
    try:
        for proc in (plain, fixed):
            assert proc.stdout.readline().strip() == "started"
            proc.send_signal(signal.SIGINT)
        assert fixed.communicate(timeout=30)[0].strip() == "interrupted" and fixed.returncode == 0
        time.sleep(1.0)
        assert plain.poll() is None  # the SIGINT never reached it: it sleeps on
    finally:
        for proc in (plain, fixed):
            if proc.poll() is None:
                proc.kill()
            proc.communicate()
