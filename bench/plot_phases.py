"""The CPU seconds of each figure of ``tetraj plan CONFIG --out DIR``, by phase: importing matplotlib,
then for each figure its build (the artists) and its savefig (drawing and PNG encoding), all drawn in
this one process (no drawing child), the minimum over ``--rounds`` rounds (the first round pays the
fonts' loading).

    python bench/plot_phases.py examples/paper.toml --out /tmp/figs --rounds 3 [--json OUT]
    python bench/plot_phases.py --quick --json OUT     # a smoke run (tests/python/test_bench.py)

Only the figures are timed (the plan is one run, as ``tetraj plan`` makes it). CPU seconds, not wall:
on a shared machine they are about what the figures cost on a free core.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import sys
import tempfile
import time
from pathlib import Path

from tetraj import cli, plots

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config", nargs="?", default=str(ROOT / "examples" / "paper.toml"))
    ap.add_argument("--out", type=Path, help="the figures' directory (default: a temporary one)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", type=Path)
    ap.add_argument("--quick", action="store_true", help="a smoke run: 1 round of a 6 x 3 swarm's plan")
    args = ap.parse_args(argv)
    plan = ["plan", args.config] + (["--set", "pso.swarm_size=6", "pso.iterations=3"] if args.quick else [])
    with tempfile.TemporaryDirectory() as tmp:
        best = _time_figures(plan + ["--out", str(args.out or tmp)], 1 if args.quick else args.rounds)
    if best is None:
        return 1
    total = sum(best.values())
    for what, seconds in best.items():
        print(f"{what:<32} {seconds:.3f} s")
    print(f"{'total (one process)':<32} {total:.3f} s")
    if args.json:
        args.json.write_text(json.dumps(dict(best, total=total), indent=1) + "\n")
    return 0


def _time_figures(argv: list[str], rounds: int) -> dict[str, float] | None:
    """The minimum CPU seconds of each figure phase over ``rounds`` runs of ``tetraj *argv`` (None if
    the command failed)."""
    clock = time.process_time
    start = clock()
    from matplotlib.backends import backend_agg  # noqa: F401  (what every figure needs)
    from matplotlib.figure import Figure  # noqa: F401
    from matplotlib.ticker import MaxNLocator  # noqa: F401
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401

    best: dict[str, float] = {"import matplotlib": clock() - start}
    mark = [clock()]
    save = plots._save

    def timed_save(fig, path):  # build: since the job (or the previous file) began; savefig: the call
        built = clock()
        written = save(fig, path)
        for what, seconds in (
            (f"{Path(path).name} build", built - mark[0]),
            (f"{Path(path).name} savefig", clock() - built),
        ):
            best[what] = min(best.get(what, float("inf")), seconds)
        mark[0] = clock()
        return written

    def in_this_process(jobs, weights=None):
        results = []
        for job in jobs:
            mark[0] = clock()
            results.append(job())
        return results

    plots._save, plots.draw_all = timed_save, in_this_process
    for _ in range(rounds):
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            code = cli.main(argv)
        if code not in (0, 3):
            return None
    return best


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
