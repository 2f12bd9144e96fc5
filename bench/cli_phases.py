"""The CPU seconds of each phase of a ``tetraj`` command, this process's and its forked children's
(the figures' drawing child), beside the command's own wall-time line ``Time by phase``.

On a loaded machine wall times say little; a phase's CPU seconds are about its wall time on an idle
one (the larger of the two shares when a child draws at the same time).

    python bench/cli_phases.py plan examples/paper.toml --runs 3 --out /tmp/paper

With ``--figure-jobs`` first, each figure job and matplotlib's import are also timed in whichever
process runs them (wall, CPU, and the time they waited for a CPU from /proc/self/schedstat), and the
figures phase on two free cores is estimated as the import plus the longer of the two processes' jobs
(their wall time less the wait).
"""

from __future__ import annotations

import functools
import json
import os
import sys
import tempfile
import time

from tetraj import cli, outputs, plots

_JOBS = ("_import_matplotlib", "fig_joint_states", "fig_convergence", "fig_path_3d", "fig_profile")
_JOBS += ("fig_tool_speed", "fig_utilisation")


def _schedstat() -> tuple[float, float]:
    """(seconds on a CPU, seconds waiting for one) of this thread."""
    run, wait, _ = open("/proc/self/schedstat").read().split()
    return int(run) / 1e9, int(wait) / 1e9


def _log_jobs(log: str) -> None:
    """Wrap the figure functions of tetraj.plots to append a line per call to ``log`` (children too)."""

    def wrap(name, f):
        @functools.wraps(f)
        def timed(*args, **kwargs):
            w0, (r0, q0) = time.perf_counter(), _schedstat()
            result = f(*args, **kwargs)
            w1, (r1, q1) = time.perf_counter(), _schedstat()
            row = {"pid": os.getpid(), "job": name, "wall": w1 - w0, "cpu": r1 - r0, "wait": q1 - q0}
            with open(log, "a") as fh:
                fh.write(json.dumps(row) + "\n")
            return result

        return timed

    for name in _JOBS:
        setattr(plots, name, wrap(name, getattr(plots, name)))


def _free_estimate(log: str) -> str:
    rows = [json.loads(line) for line in open(log)]
    free = {}
    for r in rows:
        key = (
            "import" if r["job"] == "_import_matplotlib" else ("own" if r["pid"] == os.getpid() else "child")
        )
        free[key] = free.get(key, 0.0) + r["wall"] - r["wait"]
    cpu = sum(r["cpu"] for r in rows)
    estimate = free.get("import", 0.0) + max(free.get("own", 0.0), free.get("child", 0.0))
    parts = ", ".join(f"{k} {v:.3f} s" for k, v in free.items())
    return f"Figure jobs, wall less waiting: {parts}; on two free cores ~{estimate:.3f} s (CPU {cpu:.3f} s)"


def main(argv: list[str]) -> int:
    jobs = bool(argv) and argv[0] == "--figure-jobs"
    argv = argv[1:] if jobs else argv
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "jobs.jsonl")
        if jobs:
            _log_jobs(log)
        code = _run(argv)
        if jobs and os.path.exists(log):
            print(_free_estimate(log), file=sys.stderr)
    return code


def _run(argv: list[str]) -> int:
    """``tetraj *argv`` with the CPU seconds of each phase printed after it."""
    cpu: dict[str, tuple[float, float]] = {}
    last = [os.times()]
    lap = outputs.Phases.lap

    def timed_lap(self: outputs.Phases, name: str) -> None:
        lap(self, name)
        now, before = os.times(), last[0]
        own = now.user - before.user + now.system - before.system
        kids = now.children_user - before.children_user + now.children_system - before.children_system
        o, k = cpu.get(name, (0.0, 0.0))
        cpu[name] = (o + own, k + kids)
        last[0] = now

    outputs.Phases.lap = timed_lap
    code = cli.main(argv)
    parts = ", ".join(f"{name} {own:.3f} + {kids:.3f} s" for name, (own, kids) in cpu.items())
    print(f"CPU by phase (this process + children): {parts}", file=sys.stderr)
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
