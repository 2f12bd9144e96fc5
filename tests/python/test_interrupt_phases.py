"""Ctrl-C (SIGINT) stops every long C++ phase, not only the swarm (issue #11, family 2).

Each case runs one phase that lasts several seconds in a subprocess, sends SIGINT a set delay after
the phase started (one second; a quarter of one for the grid, which loads in ~1.2 s), and measures the
time until the process reports KeyboardInterrupt. The latency is printed (``pytest -s``;
docs/reliability.md quotes it) and never asserted beyond "it stopped, well before the phase would have
ended": timings on a shared machine are not test material.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from sigint_child import SIGINT_AT_DEFAULT

PAPER = Path(__file__).resolve().parents[2] / "examples" / "paper.toml"

#: phase -> (set-up, the call that runs for several seconds, seconds from its start to the signal)
PHASES = {
    # 190k nodes load in ~1.2 s on the development VM (0.9 GB): the signal goes at 0.25 s, inside the IK,
    # so that a faster machine still has the phase running (a finer grid would need more memory)
    "IK grid (JointPath, ik.ds = 5e-6: 190k nodes)": (
        "",
        "tetraj.load(PAPER, overrides=['ik.ds=5e-6'])",
        0.25,
    ),
    "sample, direct (the CSV export's trajectory, 1e6 samples)": (
        "p = tetraj.load(PAPER)",
        "p.sample(10.498, 8.394, 0.568, dt=1e-5)",
        1.0,
    ),
    "direct sweep (verification, 4e6 intervals)": (
        "p = tetraj.load(PAPER)",
        "p.evaluate(10.498, 8.394, 0.568, mode='direct', samples=4 * 10**6, threads=2)",
        1.0,
    ),
    "structured sweep (4e6 intervals, x 3 calls)": (
        "p = tetraj.load(PAPER)",
        "[p.evaluate(10.498, 8.394, 0.568, samples=4 * 10**6) for _ in range(3)]",
        1.0,
    ),
    "evaluate_timing (1e7 samples, x 5 calls)": (
        "p = tetraj.load(PAPER); import numpy as np; s = np.linspace(0, p.path_length, 10001)",
        "[p.evaluate_timing(s, np.full(10001, 0.1), substeps=998) for _ in range(5)]",
        1.0,
    ),
    "swarm (PSO of 2000 particles)": (
        "p = tetraj.load(PAPER)",
        "p.optimize(seed=1, swarm_size=2000, iterations=1000, threads=2)",
        1.0,
    ),
}

SCRIPT = (
    SIGINT_AT_DEFAULT
    + """
import sys, time, tetraj
PAPER = {paper!r}
{setup}
print("started", flush=True)
try:
    {call}
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(0)
print("completed", flush=True)
sys.exit(1)
"""
)


@pytest.mark.parametrize("phase", list(PHASES))
def test_sigint_stops_the_phase(phase):
    setup, call, delay = PHASES[phase]
    script = SCRIPT.format(paper=str(PAPER), setup=setup, call=call)
    proc = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout.readline().strip() == "started", proc.stderr.read()
        time.sleep(delay)
        assert proc.poll() is None, "the phase ended before the signal: make it longer"
        sent = time.perf_counter()
        proc.send_signal(signal.SIGINT)
        line = proc.stdout.readline().strip()
        latency = time.perf_counter() - sent
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert line == "interrupted", err
    assert proc.returncode == 0, err
    print(f"\nCtrl-C latency, {phase}: {1000 * latency:.0f} ms")


AFTER = (
    SIGINT_AT_DEFAULT
    + """
import os, signal, sys, threading, time, tetraj
p = tetraj.load({paper!r})
threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
try:
    p.sample(10.498, 8.394, 0.568, dt=1e-5)  # ~20 s
except KeyboardInterrupt:
    pass
else:
    sys.exit(1)
# the stop request was for that call only: the next ones run to the end, on this thread and others
ev = p.evaluate(10.498, 8.394, 0.568, mode="direct", samples=20000, threads=2)
ref = p.evaluate(10.498, 8.394, 0.568, samples=20000)  # structured: an independent computation
tr = p.sample(10.498, 8.394, 0.568, dt=1e-2)
print("ran", abs(ev.J_e - ref.J_e) <= 1e-6 * ref.J_e, len(tr.t), flush=True)
"""
)


def test_a_call_after_an_interrupted_one_runs_to_the_end():
    run = subprocess.run(
        [sys.executable, "-c", AFTER.format(paper=str(PAPER))], capture_output=True, text=True, timeout=120
    )
    assert run.returncode == 0, run.stderr
    # oracle: the paper's mean plan is feasible; t_k = k 0.01 up to t_f = 10.498 s, plus t_f
    assert run.stdout.split() == ["ran", "True", str(1049 + 1 + 1)]
