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

PAPER = Path(__file__).resolve().parents[2] / "examples" / "paper.toml"

SCRIPT = f"""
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
