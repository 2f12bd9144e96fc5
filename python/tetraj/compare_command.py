"""``tetraj compare CONFIG``: our plan beside TOPP-RA's time-optimal timing of the same joint path
(docs/compare.md); the command's arguments and its files."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from . import __version__, outputs, report
from .bound import plan_bound, require_clarabel
from .compare import MissingDependencyError, compare, require_toppra
from .export import write_json
from .problem import load

__all__ = ["add_compare", "cmd_compare"]


def cmd_compare(args: argparse.Namespace) -> int:
    """``tetraj compare``: see :mod:`tetraj.cli`."""
    try:
        require_toppra()
        if args.bound:
            require_clarabel()
    except MissingDependencyError as e:
        print(f"tetraj: error: {e}", file=sys.stderr)
        return 2
    start = time.perf_counter()
    outputs.check_json_target(args.json)
    problem = load(args.config, args.set or ())
    for line in report.compare_header(problem):
        print(line)
    cmp = compare(problem, seed=args.seed, threads=args.threads, gridpoints=args.gridpoints)
    for line in report.compare_report(cmp):
        print(line)
    doc = {"version": __version__, "config_file": problem.source, **cmp.to_dict(), "config": problem.config}
    if args.bound:  # the lower bound on J for the plan's own section and mode (docs/compare.md)
        lb = plan_bound(problem, cmp.ours)
        doc["bound"] = lb.to_dict(arrays=True)
        for line in report.bound_lines(lb, cmp.ours.verification.J):
            print(line)
    if args.json:
        write_json(doc, args.json)
    if args.out:
        figs = outputs.figures(args.out, args.no_plots)
        written = outputs.write_comparison_files(problem, cmp, doc, Path(args.out), figs)
        print()
        print(f"Wrote {len(written)} file(s) to {args.out}: " + ", ".join(p.name for p in written))
    print(f"Wall time: {time.perf_counter() - start:.2f} s")
    return 0


def add_compare(sub: Any) -> argparse.ArgumentParser:
    cp = sub.add_parser(
        "compare", help="our plan beside TOPP-RA's time-optimal timing (needs the package toppra)"
    )
    cp.add_argument("config", metavar="CONFIG", help="TOML configuration file")
    cp.add_argument("--seed", type=int, default=None, metavar="S", help="PSO seed (default pso.seed)")
    cp.add_argument(
        "--threads", type=int, default=None, metavar="T", help="PSO threads (default pso.threads)"
    )
    cp.add_argument(
        "--gridpoints",
        type=int,
        default=None,
        metavar="N",
        help="TOPP-RA gridpoints (default: four per ik.ds, plus the segment boundaries)",
    )
    cp.add_argument("--bound", action="store_true", help="also the lower bound on J (docs/compare.md)")
    cp.add_argument("--out", default=None, metavar="DIR", help="write compare.json and speed_comparison.png")
    cp.add_argument("--json", default=None, metavar="FILE", help="write the comparison as JSON")
    cp.add_argument("--no-plots", action="store_true", help="with --out: do not draw the figure")
    cp.set_defaults(func=cmd_compare)
    return cp
