"""A long optimisation runs without the GIL and still stops on Ctrl-C (SIGINT), without hanging."""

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
t = threading.Thread(target=lambda: [ticks.append(time.sleep(0.01)) for _ in range(20)])
t.start()
print("started", flush=True)
try:
    p.optimize(seed=1, iterations=100000)
except KeyboardInterrupt:
    t.join()
    # The other Python thread ran while the PSO held no GIL.
    print("interrupted", len(ticks), flush=True)
    sys.exit(0)
sys.exit(1)
"""


def test_sigint_stops_a_long_optimisation():
    proc = subprocess.Popen(
        [sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert proc.stdout.readline().strip() == "started"
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert out.strip() == "interrupted 20"
