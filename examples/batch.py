"""Batch planning example: the paper's problem over a sweep of corner radii and cruise speeds,
planned on a thread pool (the core releases the GIL during each PSO run).

Run from the repository root::

    python examples/batch.py [--workers 2] [--iterations 100]

It prints one row per plan, then measures two plans run one after the other against the same two
plans on two threads (printed, not asserted: on a shared machine the speed-up varies).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import tetraj

HERE = Path(__file__).resolve().parent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2, help="concurrent plans (default 2)")
    parser.add_argument("--iterations", type=int, default=100, help="PSO iterations (default 100)")
    args = parser.parse_args()

    base = tetraj.config.load_toml(HERE / "paper.toml")
    radii = [0.02, 0.03, 0.04]
    speeds = [0.0, 0.08]  # 0: free cruise speed; 0.08 m/s: required
    jobs = [(r, v) for r in radii for v in speeds]
    # Each item is a configuration dict: the pool loads it (IK along the path) and plans it.
    configs = [
        tetraj.config.apply_overrides(base, {"path.corner_radius": r, "mode.cruise_speed": v})
        for r, v in jobs
    ]
    start = time.perf_counter()
    # One outcome per item: .result, or .error naming the item (unwrap() raises it).
    outcomes = tetraj.plan_many(configs, workers=args.workers, threads_per_plan=1, iterations=args.iterations)
    results = [o.unwrap() for o in outcomes]
    wall = time.perf_counter() - start

    print(f"{len(jobs)} plans on {args.workers} worker thread(s), 1 PSO thread each: {wall:.2f} s")
    head = (
        f"{'r [m]':>6} {'v [m/s]':>8} {'t_f [s]':>9} {'t_u [s]':>9} {'sd_max':>8} {'uniform':>8} "
        f"{'J':>9} {'feasible':>9}"
    )
    print(head)
    print("-" * len(head))
    for (r, v), res in zip(jobs, results):
        ev = res.verification
        mode = f"{v:.3f}" if v > 0 else "free"
        print(
            f"{r:>6.3f} {mode:>8} {res.t_f:>9.4f} {res.t_u:>9.4f} {ev.sd_max:>8.5f} "
            f"{100 * res.uniform_share:>7.2f}% {ev.J:>9.4f} {'yes' if res.feasible else 'NO':>9}"
        )

    # The GIL is released during optimize(): two plans on two threads take about the time of one
    # (on two free cores), against twice that one after the other.
    problem = tetraj.load(HERE / "paper.toml")
    pair = [problem, problem]
    t0 = time.perf_counter()
    c0 = time.process_time()
    serial = [problem.optimize(seed=s, threads=1, iterations=args.iterations) for s in (1, 2)]
    t1 = time.perf_counter()
    c1 = time.process_time()
    threaded = [
        o.unwrap() for o in tetraj.plan_many(pair, workers=2, seeds=[1, 2], iterations=args.iterations)
    ]
    t2 = time.perf_counter()
    c2 = time.process_time()
    same = all(np.array_equal(a.x, b.x) and a.fitness == b.fitness for a, b in zip(serial, threaded))
    print()
    print(
        f"2 plans one after the other: {t1 - t0:.2f} s; on 2 threads: {t2 - t1:.2f} s "
        f"(speed-up {(t1 - t0) / (t2 - t1):.2f}); identical results: {'yes' if same else 'NO'}"
    )
    # CPU time above wall time means both threads computed at the same moment, i.e. the GIL was
    # released (with the GIL held the ratio stays at or below 1, whatever the machine's load).
    print(
        f"process CPU time / wall time: {(c1 - c0) / (t1 - t0):.2f} one after the other, "
        f"{(c2 - c1) / (t2 - t1):.2f} on 2 threads"
    )
    return 0 if same and all(r.feasible for r in results) else 1


if __name__ == "__main__":
    raise SystemExit(main())
