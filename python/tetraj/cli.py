"""The ``tetraj`` command line (also ``python -m tetraj``).

Commands
--------
``tetraj plan CONFIG``
    Run the PSO N times (seeds S, S+1, ...), print the runs like the paper's Table IV, average
    their solutions, re-evaluate the mean (structured, then dense direct verification) and
    optionally write JSON, a 1 kHz trajectory CSV and the figures.
``tetraj evaluate CONFIG T_F T_U T_A``
    Evaluate one timing.
``tetraj compare CONFIG``
    Our plan beside TOPP-RA's time-optimal timing (and with ``--bound`` the lower bound on J): see
    :mod:`tetraj.compare_command`.
``tetraj check CONFIG``
    Check the path before planning: its segments, the tangent at every junction, the orientation keys
    and whether the robot can follow it. Exit 0 if the path can be planned, 2 if not.
``tetraj fk CONFIG Q...``, ``tetraj check CONFIG --robot``
    The tool pose at q, the arm drawn with its frames: :mod:`tetraj.robot_view` (docs/robots.md).
``tetraj report DIR/result.json``
    Write DIR/report.html, the self-contained page of a plan (also ``plan --report``; docs/report.md).
``tetraj batch SPEC``, ``tetraj front CONFIG``
    Many plans (folders, sweeps; threads, processes, Dask, Ray) and the time-energy front: see
    :mod:`tetraj.batch.cli`.

Exit codes: 0 success; 2 user error (bad configuration, bad argument, path the robot cannot
follow, missing file); 3 the (mean) plan violates a constraint; 130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from . import __version__, _core, outputs, report
from .batch.cli import add_batch, add_front
from .check_command import add_check
from .compare_command import add_compare
from .config import ConfigError
from .controller.commands import add_export, add_plan_export_options, check_plan_exports, plan_exports
from .corners import corner_rows
from .export import to_jsonable, write_json
from .interrupts import interrupt_once
from .junctions import junction_steps
from .problem import Problem, load
from .report_command import add_report, check_plan_report, write_plan_report
from .results import Result
from .robot_view import add_fk

__all__ = ["main", "build_parser"]

EXIT_OK = 0
EXIT_USER_ERROR = 2
EXIT_INFEASIBLE = 3
#: The most PSO runs of one ``tetraj plan`` (each keeps its history; the runs are sequential).
MAX_RUNS = 1000


# ----------------------------------------------------------------------------------------------
# Commands
# ----------------------------------------------------------------------------------------------


def cmd_plan(args: argparse.Namespace) -> int:
    """``tetraj plan``: see the module docstring."""
    start = time.perf_counter()
    phases = outputs.Phases()
    out: TextIO = sys.stderr if args.json == "-" else sys.stdout

    def say(line: str = "") -> None:
        print(line, file=out)

    problem, settings = _plan_setup(args, phases)
    for line in report.plan_header(problem, settings, args.runs):
        say(line)
    runs = _run_all(problem, settings["seed"], args.runs, args.threads)
    phases.lap("optimisation")
    say(report.runs_title(problem.config))
    for line in report.runs_table(runs):
        say(line)
    x = np.mean([r.x for r in runs], axis=0)
    mean = problem.evaluate(*x)
    verification = problem.verify(*x, threads=runs[0].threads)
    phases.lap("verification")
    for line in report.mean_report(len(runs), mean, verification, problem, x):
        say(line)
    loud = report.plan_warnings(runs, mean, verification, settings["t_max"])
    steps = junction_steps(problem, *x)
    if problem.has_jerk_limit and (warning := report.jerk_warning(steps)):
        loud.append(warning)
    doc = outputs.plan_document(problem, runs, x, (mean, verification), steps, time.perf_counter() - start)
    loud += report.suggestion_lines(doc)
    written: list[Path] = []  # the files written before _plan_files: corner figure, exports
    if args.compare_corners:
        doc["corner_comparison"], written = _compare_corners(problem, args, x, say)
    phases.lap("report")
    if args.out and args.export:
        doc["exports"], warnings = plan_exports(problem, x, Path(args.out), args.export, say, args.strict)
        written += [Path(e["file"]) for e in doc["exports"]]
        loud += warnings
    _plan_files(args, problem, doc, (runs, x, written), phases, say)
    say()
    say(f"Wall time: {time.perf_counter() - start:.2f} s")
    say(phases.line())
    _say_loud(loud, out)
    return EXIT_OK if doc["feasible"] else EXIT_INFEASIBLE


def _plan_setup(args: argparse.Namespace, phases: outputs.Phases) -> tuple[Problem, dict]:
    """``tetraj plan``'s arguments checked before any work, the problem loaded and its [pso] settings."""
    if not 1 <= args.runs <= MAX_RUNS:
        raise ConfigError(f"--runs: expected a positive integer <= {MAX_RUNS}, got {args.runs}")
    outputs.check_json_target(args.json)
    check_plan_exports(args.export, args.out)
    check_plan_report(args.report, args.out)
    problem = load(args.config, args.set or ())
    phases.lap("set-up")
    settings = problem.pso_settings(seed=args.seed, threads=args.threads)
    if args.out:
        outputs.check_output_rate(problem, settings["t_max"])
    return problem, settings


def _plan_files(
    args: argparse.Namespace,
    problem: Problem,
    doc: dict,
    plan: tuple[list, np.ndarray, list[Path]],
    phases: outputs.Phases,
    say: Callable,
) -> None:
    """``--out`` (result.json, trajectory.csv, figures) and ``--json`` (a file, or stdout with '-');
    ``plan`` is (the runs, their mean x, the files already written); the line "Wrote N file(s)" names
    every file written."""
    runs, x, before = plan
    if args.out:
        figs = outputs.figures(args.out, args.no_plots)
        phases.lap("plots")  # importing matplotlib is part of drawing
        written = outputs.write_plan_files(problem, doc, runs, x, Path(args.out), figs, phases) + before
        if args.report:
            written.append(write_plan_report(problem, doc, Path(args.out), phases))
        say()
        say(f"Wrote {len(written)} file(s) to {args.out}: " + ", ".join(p.name for p in written))
    doc["timings"] = dict(phases.seconds, total=phases.total())
    if args.json and args.json != "-":
        write_json(doc, args.json)
        phases.lap("export")
    if args.json == "-":
        _print_json(doc)


def _compare_corners(
    problem: Problem, args: argparse.Namespace, x: np.ndarray, say: Callable
) -> tuple[list, list[Path]]:
    """``plan --compare-corners``: the same plan with the other corner blend (same seed and runs), the
    table of docs/smooth-corners.md, and with --out the figure corner_comparison.png. Returns (the
    table's rows, the figure written if any)."""
    mine = problem.config["path"]["corner_blend"]
    other = "arc" if mine == "g2" else "g2"
    twin = load(args.config, [*(args.set or ()), f"path.corner_blend={other}"])
    settings = twin.pso_settings(seed=args.seed, threads=args.threads)
    x_other = np.mean([r.x for r in _run_all(twin, settings["seed"], args.runs, args.threads)], axis=0)
    rows, curves = corner_rows([(problem, x), (twin, x_other)], dt=1.0 / problem.output_rate)
    say()
    say("Corner blends compared (docs/smooth-corners.md)")
    for line in report.corner_table(rows):
        say("  " + line)
    figs = outputs.figures(args.out, args.no_plots)
    if figs is None:
        return rows, []
    return rows, [outputs.write_corner_figure(figs, curves, rows, problem.limits, Path(args.out))]


def _run_all(problem: Problem, base_seed: int, count: int, threads: int | None) -> list[Result]:
    """``count`` PSO runs from seeds base_seed, base_seed + 1, ...; a progress bar on a TTY."""
    runs: list[Result] = []
    tty = sys.stderr.isatty()
    for i in range(count):
        seed = base_seed + i
        bar = report.ProgressBar(f"run {i + 1}/{count} (seed {seed})", sys.stderr) if tty else None
        try:
            runs.append(problem.optimize(seed=seed, threads=threads, progress=bar))
        finally:
            if bar is not None:
                bar.close()
    return runs


def _say_loud(lines: list[str], out: TextIO) -> None:
    """Print the lines on ``out`` and, when that does not go where stderr goes, on stderr too (they
    must be seen; once on a terminal showing both)."""
    twice = not _same_file(out, sys.stderr)
    for line in lines:
        print(line, file=out)
        if twice:
            print(line, file=sys.stderr)


def _same_file(a: TextIO, b: TextIO) -> bool:
    """Whether two streams write to the same file or terminal (a stream without a descriptor is
    only the same as itself)."""
    try:
        return a is b or os.path.samestat(os.fstat(a.fileno()), os.fstat(b.fileno()))
    except (OSError, ValueError, AttributeError):
        return a is b


def _print_json(doc: dict) -> None:
    """The document as strict JSON on stdout (``--json -``)."""
    print(json.dumps(to_jsonable(doc), indent=2, allow_nan=False))


def cmd_evaluate(args: argparse.Namespace) -> int:
    """``tetraj evaluate``: see the module docstring."""
    json_stdout = args.json == "-"
    out: TextIO = sys.stderr if json_stdout else sys.stdout
    outputs.check_json_target(args.json)
    problem = load(args.config, args.set or ())
    ev = problem.evaluate(args.t_f, args.t_u, args.t_a, mode=args.mode, box=args.box)
    doc = dict(ev.to_dict(), version=__version__, config_file=problem.source, config=problem.config)
    if json_stdout:
        _print_json(doc)
    else:
        for line in report.evaluation_report(ev, (args.t_f, args.t_u, args.t_a), problem):
            print(line, file=out)
        if args.json:
            write_json(doc, args.json)
    warning = (
        report.jerk_warning(junction_steps(problem, args.t_f, args.t_u, args.t_a))
        if problem.has_jerk_limit
        else None
    )
    if warning:
        _say_loud([warning], out)
    if not ev.feasible:
        _say_loud([report.infeasible_line(f"evaluation ({ev.mode})", ev)], out)
        return EXIT_INFEASIBLE
    return EXIT_OK


# ----------------------------------------------------------------------------------------------
# Parser and entry point
# ----------------------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The argparse parser of the ``tetraj`` command."""
    parser = argparse.ArgumentParser(
        prog="tetraj",
        description="Time-energy optimal timing of a robot tool path with a uniform-speed section.",
        epilog="Exit codes: 0 ok, 2 user error, 3 infeasible plan, 130 interrupted (Ctrl-C).",
    )
    parser.add_argument("--version", action="version", version=f"tetraj {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for add in (_add_plan, _add_evaluate, add_compare, add_check, add_fk, add_batch, add_front, add_export):
        p = add(sub)
        p.add_argument(
            "--set",
            action="extend",
            nargs="+",
            default=[],
            metavar="KEY=VALUE",
            help="override a configuration value, e.g. pso.seed=3 'robot.tau_max=[10,65,45,25,10,5]' "
            "(VALUE is a TOML literal; before or after CONFIG)",
        )
    add_report(sub)
    return parser


def _add_plan(sub: Any) -> argparse.ArgumentParser:
    plan = sub.add_parser("plan", help="optimise the timing (N PSO runs, averaged)")
    plan.add_argument("config", metavar="CONFIG", help="TOML configuration file")
    plan.add_argument("--runs", type=int, default=1, metavar="N", help="number of PSO runs (default 1)")
    plan.add_argument(
        "--seed", type=int, default=None, metavar="S", help="seed of the first run (default pso.seed)"
    )
    plan.add_argument(
        "--threads", type=int, default=None, metavar="T", help="worker threads (default pso.threads)"
    )
    plan.add_argument(
        "--out", default=None, metavar="DIR", help="write result.json, trajectory.csv and figures"
    )
    plan.add_argument("--json", default=None, metavar="FILE", help="write the result as JSON ('-': stdout)")
    plan.add_argument("--no-plots", action="store_true", help="with --out: do not draw the figures")
    add_plan_export_options(plan)
    plan.add_argument("--report", action="store_true", help="with --out: write report.html (docs/report.md)")
    plan.add_argument(
        "--compare-corners",
        action="store_true",
        help="also plan with the other path.corner_blend (arc / g2) and print the comparison; with --out "
        "draw corner_comparison.png (q-ddot and jerk of the binding joint)",
    )
    plan.set_defaults(func=cmd_plan)
    return plan


def _add_evaluate(sub: Any) -> argparse.ArgumentParser:
    ev = sub.add_parser("evaluate", help="evaluate one timing x = [t_f, t_u, t_a]")
    ev.add_argument("config", metavar="CONFIG", help="TOML configuration file")
    ev.add_argument("t_f", type=float, metavar="T_F", help="total time [s]")
    ev.add_argument("t_u", type=float, metavar="T_U", help="uniform-speed duration [s]")
    ev.add_argument("t_a", type=float, metavar="T_A", help="constant-acceleration duration [s]")
    ev.add_argument("--mode", choices=("structured", "direct"), default="structured", help="evaluation mode")
    ev.add_argument(
        "--box",
        choices=("report", "error"),
        default="report",
        help="an x outside the optimiser's box ([pso] t_min, t_max, alpha1, alpha2, t_a_margin, t_b_min): "
        "evaluate it with a note (report, the default) or refuse it with exit 2 (error)",
    )
    ev.add_argument("--json", default=None, metavar="FILE", help="write the evaluation as JSON ('-': stdout)")
    ev.set_defaults(func=cmd_evaluate)
    return ev


def _set_values_joined(argv: list[str]) -> list[str]:
    """Each KEY=VALUE after ``--set`` as ``--set=KEY=VALUE``: ``--set``'s list would otherwise take
    the positional arguments after it (``tetraj plan --set pso.seed=3 CONFIG``); the list ends at
    the first argument without '=' or starting with '-'."""
    out: list[str] = []
    pending = in_set = False  # a --set without a value yet; inside --set's values
    for i, a in enumerate(argv):
        if a == "--":
            return out + ["--set"] * pending + argv[i:]
        if a == "--set":
            out += ["--set"] * pending
            pending = in_set = True
        elif in_set and "=" in a and not a.startswith("-"):
            out.append("--set=" + a)
            pending = False
        else:
            out += ["--set"] * pending + [a]
            pending = in_set = False
    return out + ["--set"] * pending


def main(argv: list[str] | None = None) -> int:
    """Run the ``tetraj`` command line; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(_set_values_joined(sys.argv[1:] if argv is None else argv))
    except SystemExit as e:  # argparse reports usage errors itself (exit 2) and --help (exit 0)
        return int(e.code) if isinstance(e.code, int) else EXIT_USER_ERROR
    if not getattr(args, "command", None):
        parser.print_help(sys.stderr)
        return EXIT_USER_ERROR
    with interrupt_once(last=argv is None):  # SIGTERM as Ctrl-C; a second signal changes nothing
        return _run_command(args)


def _run_command(args: argparse.Namespace) -> int:
    """The command's exit code; an error is one line on stderr."""
    try:
        return args.func(args)
    except (ConfigError, ValueError, _core.Error) as e:
        print(f"tetraj: error: {e}", file=sys.stderr)
        return EXIT_USER_ERROR
    except OSError as e:
        what = f"{e.filename}: {e.strerror}" if e.filename else str(e)
        print(f"tetraj: error: {what}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("tetraj: interrupted", file=sys.stderr)
        return 130
