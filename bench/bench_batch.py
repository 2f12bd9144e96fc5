"""Batch throughput: plans per second per core for a set of different problems through ``plan_many``.

    python bench/bench_batch.py [--problems N] [--workers K ...] [--json OUT] [--quick]

The problems are the paper's example with different corner radii (0.02 ... 0.05 m), ``pso.alpha2``
(0.6 ... 0.9) and rectangle sizes (0.25 ... 0.35 m by 0.2 ... 0.3 m), in both cruise modes
(``cost.cruise``). Each is loaded (configuration + IK grid) and then planned (Table III, seed 1): both are
timed, wall and process CPU time, so that "per core" is plans per CPU second. Timings are printed (and
written as JSON), never asserted by tests.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def variants(count: int) -> list[dict[str, object]]:
    """`count` different sets of overrides of examples/paper.toml (deterministic)."""
    out = []
    for k in range(count):
        u = (k * 0.618034) % 1.0  # a low-discrepancy sweep of the three parameters
        w = (k * 0.414214) % 1.0
        x0, y0 = 0.2, -0.1 - 0.05 * w
        x1, y1 = 0.45 + 0.1 * u, 0.1 + 0.05 * w
        out.append(
            {
                "path.corner_radius": 0.02 + 0.03 * u,
                "pso.alpha2": 0.6 + 0.3 * w,
                "path.corners": [[x0, y0, -0.05], [x1, y0, -0.05], [x1, y1, -0.05], [x0, y1, -0.05]],
            }
        )
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--problems", type=int, default=100)
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--quick", action="store_true", help="4 problems, small swarm (a smoke run)")
    args = ap.parse_args(argv)
    # the source tree's package only where it holds an in-place build (else the installed one: a
    # fresh clone's python/tetraj has no _core and would hide it)
    if any(p.suffix in (".so", ".pyd") for p in (ROOT / "python" / "tetraj").glob("_core*")):
        sys.path.insert(0, str(ROOT / "python"))
    import tetraj

    count = 4 if args.quick else args.problems
    small = {"swarm_size": 8, "iterations": 4} if args.quick else {}
    report: dict[str, object] = {"problems": count}
    print(f"tetraj {tetraj.__version__}: {count} different problems (paper example variants), seed 1")
    print("  cruise        workers   load (grid) wall / CPU     plan_many wall / CPU     plans/s per core")
    for cruise in ("closed_form", "sampled"):
        c0, t0 = time.process_time(), time.perf_counter()
        problems = [
            tetraj.load(ROOT / "examples" / "paper.toml", {**v, "cost.cruise": cruise})
            for v in variants(count)
        ]
        load_wall, load_cpu = time.perf_counter() - t0, time.process_time() - c0
        for workers in args.workers:
            c0, t0 = time.process_time(), time.perf_counter()
            outcomes = tetraj.plan_many(problems, workers=workers, seeds=[1] * count, **small)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            failed = sum(bool(o.error) for o in outcomes)
            rate = count / (load_cpu + cpu)  # whole plans (grid included) per CPU second
            note = f"  ({failed} failed)" if failed else ""
            print(
                f"  {cruise:12s}  {workers:7d}   {load_wall:6.2f} / {load_cpu:6.2f} s"
                f"       {wall:6.2f} / {cpu:6.2f} s      {rate:6.1f}{note}"
            )
            key = f"{cruise}_{workers}_workers"
            report[key] = {"load_s": load_wall, "load_cpu_s": load_cpu, "wall_s": wall, "cpu_s": cpu}
            report[key + "_plans_per_cpu_s"] = rate
            report[key + "_failed"] = failed
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
