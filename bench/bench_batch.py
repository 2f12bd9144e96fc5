"""Batch throughput: plans per second per core for a set of different problems through ``plan_many``.

    python bench/bench_batch.py [--problems N] [--workers K ...] [--json OUT] [--quick]
    python bench/bench_batch.py --engines [threads processes dask ray] [--problems N] [--json OUT]

The problems are the paper's example with different corner radii (0.02 ... 0.05 m), ``pso.alpha2``
(0.6 ... 0.9) and rectangle sizes (0.25 ... 0.35 m by 0.2 ... 0.3 m), in both cruise modes
(``cost.cruise``). Each is loaded (configuration + IK grid) and then planned (Table III, seed 1): both are
timed, wall and process CPU time, so that "per core" is plans per CPU second. Timings are printed (and
written as JSON), never asserted by tests.

With ``--engines`` it times the engines side by side instead (see :func:`engine_table`): one batch of
``--problems`` (default 32) copies of the paper's example with different ``cost.w2``, on 2 workers, by
``tetraj.plan_batch`` on each engine in turn, in one run, with the machine named.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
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


ENGINES = ("threads", "processes", "dask", "ray")
HEADER = "engine       workers   1 problem (start-up + 1)   N problems    problems/s   overhead per task"


def machine() -> str:
    """The CPU count and model (/proc/cpuinfo), the Python, the OS and the load when the table starts: the
    line every table is quoted with."""
    model = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            model = next((x.split(":", 1)[1].strip() for x in f if x.startswith("model name")), model)
    except OSError:
        pass
    load = f", load average {os.getloadavg()[0]:.1f}" if hasattr(os, "getloadavg") else ""
    return f"{os.cpu_count()} CPUs ({model}), Python {platform.python_version()}, {platform.system()}{load}"


def _batch_wall(tetraj, engine: str, w2: list[float], workers: int, small: dict) -> tuple[float, float, int]:
    """(wall time of plan_batch, mean time of one plan inside its task, failed problems)."""
    t0 = time.perf_counter()
    batch = tetraj.plan_batch(
        ROOT / "examples" / "paper.toml",
        grid={"cost.w2": w2},
        engine=engine,
        workers=workers,
        seeds=[1] * len(w2),
        **small,
    )
    wall = time.perf_counter() - t0
    tasks = [o.wall_time for o in batch.outcomes if o.wall_time]
    return wall, sum(tasks) / max(1, len(tasks)), sum(bool(o.error_type) for o in batch.outcomes)


def engine_table(tetraj, engines: list[str], count: int, workers: int, small: dict) -> dict[str, object]:
    """Each engine plans a batch of 1 problem and then one of ``count`` (the paper's example, cost.w2
    from 1e-4 to 4e-4; a fresh cluster each time): the difference is the ``count - 1`` problems without
    the engine's start-up, so problems/s = (count - 1) / (T_count - T_1); the overhead per task is what a
    worker spends per problem beyond the plan itself: workers x (T_count - T_1) / (count - 1) - the
    mean plan time inside the task; the start-up is T_1 - that plan."""
    w2 = [1e-4 + 3e-4 * k / max(1, count - 1) for k in range(count)]
    print(f"{machine()}; tetraj {tetraj.__version__}")
    print(f"{count} problems (examples/paper.toml, cost.w2 = 1e-4 ... 4e-4, seed 1), {workers} workers")
    print(HEADER)
    report: dict[str, object] = {"machine": machine(), "problems": count, "workers": workers}
    for engine in engines:
        try:
            one, _, _ = _batch_wall(tetraj, engine, w2[:1], workers, small)
            wall, task, failed = _batch_wall(tetraj, engine, w2, workers, small)
        except tetraj.ConfigError as e:  # not installed: the hint, in one line
            print(f"{engine:11s}  {str(e).splitlines()[0]}")
            continue
        rate = (count - 1) / max(wall - one, 1e-9)
        overhead = workers * (wall - one) / max(1, count - 1) - task
        note = f"  ({failed} failed)" if failed else ""
        print(
            f"{engine:11s}  {workers:7d}   {one:8.2f} s"
            f"                {wall:8.2f} s   {rate:9.1f}   {1e3 * overhead:10.1f} ms{note}"
        )
        report[engine] = {
            "one_s": one,
            "batch_s": wall,
            "problems_per_s": rate,
            "overhead_per_task_s": overhead,
            "plan_s": task,
            "startup_s": one - task,
            "failed": failed,
        }
    return report


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--problems", type=int, help="default: 100 (32 with --engines)")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--quick", action="store_true", help="4 problems, small swarm (a smoke run)")
    ap.add_argument(
        "--engines",
        nargs="*",
        choices=ENGINES,
        help="time these engines side by side instead (none given: all)",
    )
    args = ap.parse_args(argv)
    # the source tree's package only where it holds an in-place build (else the installed one: a
    # fresh clone's python/tetraj has no _core and would hide it)
    if any(p.suffix in (".so", ".pyd") for p in (ROOT / "python" / "tetraj").glob("_core*")):
        sys.path.insert(0, str(ROOT / "python"))
    import tetraj

    small = {"swarm_size": 8, "iterations": 4} if args.quick else {}
    if args.engines is not None:
        count = 4 if args.quick else (args.problems or 32)
        report = engine_table(tetraj, args.engines or list(ENGINES), count, 2, small)
        if args.json:
            Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
        return 0
    count = 4 if args.quick else (args.problems or 100)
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
