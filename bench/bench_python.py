"""What the Python layer adds to an optimisation: ``Problem.optimize`` against the bare binding
``_core.optimize`` on the same problem, interleaved in one process, and optionally against the C++
benchmark's figure (``tetraj_bench --json FILE``).

    python bench/bench_python.py [--rounds N] [--threads K] [--cpp-json FILE] [--json OUT]

Timings are printed (and written as JSON), never asserted by tests.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=11)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--config", default=str(ROOT / "examples" / "paper.toml"))
    ap.add_argument("--cpp-json", help="tetraj_bench --json output to compare with")
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--quick", action="store_true", help="1 round, small swarm (a smoke run)")
    args = ap.parse_args(argv)

    t0 = time.perf_counter()
    import tetraj
    from tetraj import _core
    from tetraj.config import build_pso_options

    t_import = time.perf_counter() - t0
    overrides = ["pso.swarm_size=8", "pso.iterations=4"] if args.quick else []
    rounds = 1 if args.quick else args.rounds
    t0 = time.perf_counter()
    problem = tetraj.load(args.config, overrides)
    t_load = time.perf_counter() - t0
    report: dict[str, float | str] = {"import_s": t_import, "load_ms": 1e3 * t_load, "rounds": rounds}
    print(f"tetraj {tetraj.__version__} from Python {sys.version.split()[0]}: {args.config}")
    print(f"import tetraj {1e3 * t_import:.1f} ms; tetraj.load (config + IK grid) {1e3 * t_load:.1f} ms")
    print(f"\noptimisation, seed 1, {rounds} interleaved rounds: median (and minimum, the figure least")
    print("disturbed by a shared machine; the wrapper's cost adds to every round)")
    print("  threads   _core.optimize         Problem.optimize       Python adds (median, minimum)")
    for k in args.threads:
        settings = problem.pso_settings(seed=1, threads=k)
        options = build_pso_options(settings, sigma=problem.config["cost"]["sigma"])
        raw, wrapped = [], []
        for _ in range(rounds):
            a = time.perf_counter()
            plan = _core.optimize(problem._core, options, None)
            raw.append(time.perf_counter() - a)
            a = time.perf_counter()
            res = problem.optimize(seed=1, threads=k)
            wrapped.append(time.perf_counter() - a)
        assert list(res.x) == list(plan.pso.x), "the wrapper must return the core's result"
        r, w = statistics.median(raw), statistics.median(wrapped)
        r0, w0 = min(raw), min(wrapped)
        print(
            f"  {k:7d}   {1e3 * r:7.1f} ({1e3 * r0:5.1f}) ms   {1e3 * w:7.1f} ({1e3 * w0:5.1f}) ms   "
            f"{100 * (w / r - 1):+6.2f} %, {100 * (w0 / r0 - 1):+6.2f} %"
        )
        report[f"core_optimize_ms_{k}"] = 1e3 * r
        report[f"python_optimize_ms_{k}"] = 1e3 * w
        report[f"python_overhead_pct_{k}"] = 100 * (w / r - 1)
        report[f"python_overhead_min_pct_{k}"] = 100 * (w0 / r0 - 1)
    if args.cpp_json:
        cpp = json.loads(Path(args.cpp_json).read_text())
        print("\nagainst the C++ benchmark (another process; its figure includes the grid build):")
        for k, key in ((1, "optimize_ms_1_thread"), (2, "optimize_ms_2_threads")):
            if key in cpp and f"python_optimize_ms_{k}" in report:
                py = report[f"python_optimize_ms_{k}"] + 1e3 * t_load
                print(
                    f"  {k} thread(s): C++ {cpp[key]:.1f} ms, Python load + optimize {py:.1f} ms "
                    f"({100 * (py / cpp[key] - 1):+.1f} %)"
                )
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
