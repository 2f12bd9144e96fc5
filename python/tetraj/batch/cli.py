"""The ``tetraj batch`` and ``tetraj front`` commands (registered by :mod:`tetraj.cli`).

``tetraj batch SPEC``
    Plan every problem of a spec (a spec file, a folder of TOML files, or a configuration with
    ``--grid``), on threads, processes, Dask or Ray; print one line per problem; with ``--out DIR``
    keep the results table there (``results.csv``, ``results.json``) and resume from it.
``tetraj front CONFIG --w2 W ...``
    Plan CONFIG for each weight w2 of J_e and draw t_f against J_e of the plans (``front.png``),
    with the configuration's own weights marked; the table is ``results.csv`` / ``results.json``.

Exit codes (those of :mod:`tetraj.cli`): 0 every problem planned feasible, 2 bad spec or argument,
3 some problem failed or is infeasible (each a row), 130 interrupted (what finished is kept).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any, TextIO

from .. import plots
from ..config import SCHEMA, ConfigError, load_toml, parse_override
from ..interrupts import settle
from .engines import DEFAULT_CONNECT_TIMEOUT, ENGINES
from .run import Batch, Outcome, plan_batch
from .spec import load_spec

__all__ = ["add_batch", "add_front", "cmd_batch", "cmd_front", "front_points"]

EXIT_OK, EXIT_INFEASIBLE, EXIT_INTERRUPTED = 0, 3, 130


class _Progress:
    """A rich progress bar on a TTY stderr, nothing otherwise; ``update`` is plan_batch's
    ``on_outcome``."""

    def __init__(self, stream: TextIO, label: str):
        self.bar = None
        if stream.isatty():
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

            self.bar = Progress(
                TextColumn("{task.description}"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("{task.fields[note]},"),
                TimeRemainingColumn(),
                TextColumn("remaining"),
                console=Console(file=stream),
                transient=False,
            )
            self.task = self.bar.add_task(label, total=None, note="0 infeasible, 0 error(s)")
            self.bar.start()
        self.infeasible = self.errors = 0

    def update(self, outcome: Outcome, finished: int, total: int) -> None:
        self.infeasible += outcome.status == "INFEASIBLE"
        self.errors += outcome.status == "error"
        if self.bar is not None:
            note = f"{self.infeasible} infeasible, {self.errors} error(s)"
            self.bar.update(self.task, completed=finished, total=total, note=note)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _value(x: Any) -> str:
    return "-" if x is None else f"{x:.4f}" if isinstance(x, float) else str(x)


def _report(batch: Batch, out: TextIO) -> None:
    head = f"{'#':>4} {'t_f [s]':>9} {'J':>9} {'J_e':>11} {'status':<10} problem"
    print(head, file=out)
    print("-" * len(head), file=out)
    for o in batch.outcomes:
        r = o.row
        line = (
            f"{o.index:>4} {_value(r['t_f']):>9} {_value(r['J']):>9} {_value(r['J_e']):>11} "
            f"{o.status:<10} {o.name}"
        )
        print(line, file=out)
        if o.error:
            print(f"{'':>5}{o.error_type + ': ' if o.error_type else ''}{o.error}", file=out)
    counts = {s: sum(o.status == s for o in batch.outcomes) for s in ("feasible", "INFEASIBLE", "error")}
    print(
        f"{len(batch.outcomes)} of {batch.total} problem(s): {counts['feasible']} feasible, "
        f"{counts['INFEASIBLE']} infeasible, {counts['error']} error(s); {batch.resumed} read back from "
        "the results table",
        file=out,
    )


def _grid(items: list[str]) -> dict[str, list]:
    grid = {}
    for text in items:
        key, values = parse_override(text)
        if not isinstance(values, list) or not values:
            raise ConfigError(f"--grid {text}: expected KEY=[V1, V2, ...], a non-empty TOML list")
        grid[key] = values
    return grid


def _run(args: argparse.Namespace, spec: Any, grid: dict, label: str) -> Batch:
    """plan_batch with the engine options of the command line and a progress bar."""
    if args.scheduler and args.engine != "dask":
        raise ConfigError(f"--scheduler: only with --engine dask, not {args.engine}")
    if args.address and args.engine != "ray":
        raise ConfigError(f"--address: only with --engine ray, not {args.engine}")
    progress = _Progress(sys.stderr, label)
    try:
        return plan_batch(
            spec,
            grid=grid or None,
            overrides=args.set or (),
            engine=args.engine,
            workers=args.workers,
            address=args.scheduler or args.address,
            connect_timeout=args.connect_timeout,
            threads_per_plan=args.threads_per_plan,
            out=args.out,
            resume=not args.restart,
            problem_files=getattr(args, "problem_files", False),
            on_outcome=progress.update,
        )
    finally:
        progress.close()


def _finish(batch: Batch, args: argparse.Namespace) -> int:
    if batch.interrupted:
        again = "the same command without --restart" if args.restart else "the same command"
        kept = f"; kept in {Path(args.out) / 'results.csv'}, run {again} to resume" if args.out else ""
        line = f"tetraj: interrupted: {len(batch.outcomes)} of {batch.total} problem(s) finished{kept}"
        settle(lambda: print(line, file=sys.stderr))  # a further Ctrl-C changes nothing now
        return EXIT_INTERRUPTED
    if args.out:
        print(f"Wrote {Path(args.out) / 'results.csv'} and results.json")
    bad = [o for o in batch.outcomes if o.status != "feasible"]
    return EXIT_INFEASIBLE if bad else EXIT_OK


def cmd_batch(args: argparse.Namespace) -> int:
    """``tetraj batch``: see the module docstring."""
    spec = load_spec(args.spec)
    batch = _run(args, spec, _grid(args.grid), "batch")
    _report(batch, sys.stdout)
    return _finish(batch, args)


def front_points(rows: list[dict]) -> dict[str, list]:
    """The feasible plans of a front's table rows, ordered by w2: ``w2``, ``t_f``, ``J_e`` lists."""
    rows = sorted((r for r in rows if r.get("status") == "feasible"), key=lambda r: r["cost.w2"])
    return {k: [r[name] for r in rows] for k, name in (("w2", "cost.w2"), ("t_f", "t_f"), ("J_e", "J_e"))}


def cmd_front(args: argparse.Namespace) -> int:
    """``tetraj front``: see the module docstring."""
    cfg = load_toml(args.config)
    default = cfg.get("cost", {}).get("w2", SCHEMA["cost"]["w2"].default_value({}))
    own = dict(parse_override(s) for s in args.set or ()).get("cost.w2", default)
    weights = sorted(
        {float(w) for w in (args.w2 or [own * f for f in (0.1, 0.25, 0.5, 1, 2, 4, 10)])} | {float(own)}
    )
    batch = _run(args, args.config, {"cost.w2": weights}, "front")
    _report(batch, sys.stdout)
    if args.out and not batch.interrupted:
        points = front_points(batch.rows)
        name = f"{cfg.get('robot', {}).get('name', 'robot')} ({Path(args.config).name})"
        path = plots.fig_front(points, float(own), Path(args.out) / "front.png", name)
        print(f"Wrote {path}")
    return _finish(batch, args)


def _engine_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--engine", choices=ENGINES, default="threads", help="where the plans run (default threads)"
    )
    p.add_argument("--workers", type=int, default=None, metavar="N", help="concurrent plans (default: cores)")
    p.add_argument(
        "--scheduler", default=None, metavar="ADDRESS", help="Dask scheduler (default: a LocalCluster)"
    )
    p.add_argument(
        "--address", default=None, metavar="ADDRESS", help="Ray cluster (default: a local ray.init())"
    )
    p.add_argument(
        "--connect-timeout",
        type=float,
        default=DEFAULT_CONNECT_TIMEOUT,
        metavar="S",
        help=f"seconds the --scheduler / --address has to answer (default {DEFAULT_CONNECT_TIMEOUT:g})",
    )
    p.add_argument(
        "--threads-per-plan", type=int, default=1, metavar="T", help="PSO threads per plan (default 1)"
    )
    p.add_argument(
        "--out", default=None, metavar="DIR", help="results.csv / results.json here; resumes from them"
    )
    p.add_argument("--restart", action="store_true", help="with --out: plan everything again (no resume)")


def add_batch(sub: Any) -> argparse.ArgumentParser:
    p = sub.add_parser("batch", help="plan many problems: a spec file, a folder of TOML files, a sweep")
    p.add_argument("spec", metavar="SPEC", help="spec file (docs/batch.md), folder of *.toml, or a config")
    p.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="KEY=[V1,...]",
        help="sweep a key over a TOML list (every combination of the --grid keys is a problem)",
    )
    _engine_options(p)
    p.add_argument(
        "--problem-files", action="store_true", help="with --out: result.json, trajectory.csv per plan"
    )
    p.set_defaults(func=cmd_batch)
    return p


def add_front(sub: Any) -> argparse.ArgumentParser:
    p = sub.add_parser("front", help="the time-energy front: plans over the weight w2, t_f against J_e")
    p.add_argument("config", metavar="CONFIG", help="TOML configuration file")
    p.add_argument("--w2", type=float, nargs="+", default=None, metavar="W", help="weights of J_e")
    _engine_options(p)
    p.set_defaults(func=cmd_front)
    return p
