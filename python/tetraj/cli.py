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
    Plan with the PSO and compute TOPP-RA's time-optimal timing of the same joint path under the
    same limits (needs ``pip install tetraj[compare]``); print both with our cost, optionally write
    ``compare.json`` and the figure of both ṡ(s).
``tetraj check CONFIG``
    Check the path before planning: its segments (kind, s, length), the tangent angle and gap at
    every joint, the orientation keys, and whether the robot can follow it (the first unreachable
    segment with its s and pose, or the conditioning along the path). Exit 0 if the path can be
    planned, 2 if not.
``tetraj batch SPEC``, ``tetraj front CONFIG``
    Many plans (folders, sweeps; threads, processes, Dask, Ray) and the time-energy front: see
    :mod:`tetraj.batch_cli`.

Exit codes: 0 success; 2 user error (bad configuration, bad argument, path the robot cannot
follow, missing file); 3 the (mean) plan violates a constraint; 130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from . import __version__, _core, _import_seconds
from .batch_cli import add_batch, add_front
from .bound import plan_bound
from .check import check_path, format_report
from .compare import MissingDependencyError, compare, require_toppra
from .config import ConfigError
from .corners import corner_summary, summary_lines
from .export import check_output_file, to_jsonable, write_json, write_trajectory_csv
from .junctions import jerk_warning, junction_steps
from .problem import Problem, load
from .results import QUANTITIES, UNITS, Evaluation, Result

__all__ = ["main", "build_parser"]

EXIT_OK = 0
EXIT_USER_ERROR = 2
EXIT_INFEASIBLE = 3
#: The most PSO runs of one ``tetraj plan`` (each keeps its history; the runs are sequential).
MAX_RUNS = 1000


# ----------------------------------------------------------------------------------------------
# Formatting
# ----------------------------------------------------------------------------------------------


def _fmt(x: float, width: int = 10, digits: int = 4) -> str:
    if x is None or not np.isfinite(x):
        return f"{'-':>{width}}"
    if x != 0 and (abs(x) >= 1e6 or abs(x) < 1e-3):
        return f"{x:>{width}.{digits - 1}e}"
    return f"{x:>{width}.{digits}f}"


def _ratio(r: float) -> str:
    """A ratio to its limit, with enough digits to show a violation that rounds to 1.0000."""
    if r > 1.0 and round(r, 4) <= 1.0:
        return f"{r:.8f}"
    return f"{r:.4f}"


def _where(b: Any) -> str:
    return f"t = {b.t:.4f} s, s = {b.s:.4f} m, segment {b.segment + 1}"


def _conditioning_line(ev: Evaluation) -> str:
    """A note when the path comes close to a singularity (reported, not refused), else ''."""
    c = ev.conditioning
    if not c or c.get("ill_conditioned_nodes", 0) == 0:
        return ""
    return (
        f"Note: the path passes near a singularity: smallest singular value of J {c['min_sigma']:.4g} "
        f"at s = {c['s']:.4f} m (segment {c['segment'] + 1}); {c['ill_conditioned_nodes']} IK node(s) "
        "below ik.ill_conditioned_tol"
    )


def _binding_line(ev: Evaluation) -> str:
    b = ev.binding
    return f"{b.label}: {_ratio(b.ratio)} of its limit ({_where(b)})"


def _infeasible_line(what: str, ev: Evaluation, t_max: float | None = None) -> str:
    """One line: the x, the worst violated constraint (value, limit, ratio, excess), where, and a hint
    when the best t_f sits at the box's upper bound pso.t_max."""
    bad = ev.violations()
    worst = bad[0] if bad else ev.binding
    more = f"; {len(bad) - 1} more constraint(s) violated" if len(bad) > 1 else ""
    unit = UNITS[worst.quantity]
    value = float(ev.max_abs[worst.quantity][worst.joint])
    limit = float(ev.limits[worst.quantity][worst.joint])
    excess = f", {100.0 * (worst.ratio - 1.0):.4g} % over" if worst.ratio > 1.0 else ""
    hint = ""
    if t_max is not None and ev.t_f >= t_max * (1.0 - 1e-9):
        hint = (
            f"; t_f is at its upper bound pso.t_max = {t_max:g} s: no timing up to pso.t_max meets the "
            "limits (raise pso.t_max)"
        )
    return (
        f"INFEASIBLE: {what}, x = [{ev.t_f:.6g}, {ev.t_u:.6g}, {ev.t_a:.6g}] s: worst constraint "
        f"{worst.label} reaches {value:.6g} {unit} = {_ratio(worst.ratio)} x its limit {limit:.6g} {unit}"
        f"{excess} ({_where(worst)}){more}{hint}"
    )


def _ratio_table(ev: Evaluation, title: str) -> list[str]:
    n = len(ev.ratio["tau"])
    head = f"  {'quantity':<16}" + "".join(f"{'joint ' + str(j + 1):>10}" for j in range(n))
    lines = [title, head]
    quantities = ev.quantities  # plus the jerk with a jerk limit
    for q in quantities:
        cells = ""
        for j in range(n):
            r = float(ev.ratio[q][j])
            mark = "!" if r > 1.0 else " "
            cells += f"{r:>9.4f}{mark}"
        lines.append(f"  {q + ' [' + UNITS[q] + ']':<16}{cells}")
    lines.append(f"  {'max |value|':<16}")
    for q in quantities:
        lines.append(f"    {q:<14}" + "".join(_fmt(float(v), 10, 3) for v in ev.max_abs[q]))
    return lines


def _summary(ev: Evaluation) -> list[str]:
    share = getattr(ev, "uniform_share", float("nan"))
    share_text = f"   uniform speed over {100 * share:.2f} % of the path" if np.isfinite(share) else ""
    return [
        f"  t_f = {ev.t_f:.4f} s   t_u = {ev.t_u:.4f} s   t_a = {ev.t_a:.4f} s   t_b = {ev.t_b:.4f} s",
        f"  J_t = {ev.J_t:.4f} s   J_e = {ev.J_e:.4f} N^2 m^2 s   J = {ev.J:.4f}   penalty = {ev.penalty:.6g}"
        f"   fitness = {ev.fitness:.4f}",
        f"  t_u/t_f = {ev.t_u / ev.t_f:.4f}   cruise speed = {ev.sd_max:.5f} m/s   "
        f"peak path acceleration = {ev.sdd_max:.5f} m/s^2" + share_text,
        f"  feasible = {'yes' if ev.feasible else 'NO'}   ({ev.mode} mode, {ev.samples} samples)",
    ]


def _runs_table(runs: list[Result]) -> list[str]:
    head = (
        f"{'run':>4} {'seed':>6} {'t_f [s]':>10} {'t_u [s]':>10} {'t_a [s]':>10} {'fitness':>10} "
        f"{'penalty':>10} {'feasible':>9} {'time [s]':>9}"
    )
    lines = [head, "-" * len(head)]
    for i, r in enumerate(runs):
        lines.append(
            f"{i + 1:>4} {r.seed:>6} {r.t_f:>10.4f} {r.t_u:>10.4f} {r.t_a:>10.4f} {r.fitness:>10.4f} "
            f"{r.penalty:>10.4g} {'yes' if r.feasible else 'NO':>9} {r.wall_time:>9.2f}"
        )
    return lines


class _ProgressBar:
    """A one-line progress bar on a TTY stream; the core calls it after every PSO iteration."""

    def __init__(self, label: str, stream: TextIO, width: int = 30):
        self.label, self.stream, self.width = label, stream, width

    def __call__(self, iteration: int, iterations: int, best: float) -> bool:
        frac = iteration / iterations if iterations else 1.0
        filled = int(round(frac * self.width))
        bar = "#" * filled + "." * (self.width - filled)
        self.stream.write(f"\r{self.label} [{bar}] {iteration}/{iterations}  best fitness {best:.5g}   ")
        self.stream.flush()
        return True

    def close(self) -> None:
        self.stream.write("\r" + " " * (len(self.label) + self.width + 48) + "\r")
        self.stream.flush()


# ----------------------------------------------------------------------------------------------
# Commands
# ----------------------------------------------------------------------------------------------


def _plots() -> Any:
    """The figures module, imported on first use: matplotlib takes a while to import, and only the
    commands that draw (``--out`` without ``--no-plots``) need it."""
    from . import plots

    return plots


class _Phases:
    """Wall time by phase of a CLI command: ``lap(name)`` charges the time since the previous lap."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {"import": _import_seconds}
        self._start = self._last = time.perf_counter()

    def lap(self, name: str) -> None:
        now = time.perf_counter()
        self.seconds[name] = self.seconds.get(name, 0.0) + now - self._last
        self._last = now

    def total(self) -> float:
        return self.seconds["import"] + time.perf_counter() - self._start

    def line(self) -> str:
        parts = ", ".join(f"{k} {v:.3f} s" for k, v in self.seconds.items())
        return f"Time by phase: {parts}; total {self.total():.2f} s"


def _write_outputs(
    problem: Problem,
    doc: dict,
    runs: list[Result],
    x: np.ndarray,
    out_dir: Path,
    plots: bool,
    phases: _Phases | None = None,
) -> list[Path]:
    phases = phases or _Phases()
    out_dir.mkdir(parents=True, exist_ok=True)
    traj = problem.sample(*x, dt=1.0 / problem.output_rate, mode="direct")
    written = [
        write_trajectory_csv(traj, out_dir / "trajectory.csv", problem.dof, jerk=problem.has_jerk_limit)
    ]
    phases.lap("export")
    if plots:
        figs = _plots()
        switching = list(problem.profile(*x).switching_times)
        limits: dict[str, Any] = problem.limits
        robot_cfg = problem.config["robot"]
        limits["q_min"], limits["q_max"] = robot_cfg["q_min"], robot_cfg["q_max"]
        written.append(
            figs.fig_convergence(
                [r.history for r in runs],
                out_dir / "convergence.png",
                labels=[f"run {i + 1} (seed {r.seed})" for i, r in enumerate(runs)],
            )
        )
        written += figs.fig_joint_states(traj, limits, out_dir)
        written.append(figs.fig_path_3d(traj.path_position, traj.tool_position, out_dir / "path_3d.png"))
        written.append(figs.fig_profile(traj, switching, out_dir / "profile.png"))
        written.append(figs.fig_tool_speed(traj, switching, out_dir / "tool_speed.png"))
        phases.lap("plots")
    # result.json last, with the time of every phase before it
    doc["timings"] = dict(phases.seconds, total=phases.total())
    written.insert(0, write_json(doc, out_dir / "result.json"))
    phases.lap("export")
    return written


def cmd_plan(args: argparse.Namespace) -> int:
    """``tetraj plan``: see the module docstring."""
    start = time.perf_counter()
    phases = _Phases()
    json_stdout = args.json == "-"
    out: TextIO = sys.stderr if json_stdout else sys.stdout

    def say(line: str = "") -> None:
        print(line, file=out)

    if not 1 <= args.runs <= MAX_RUNS:
        raise ConfigError(f"--runs: expected a positive integer <= {MAX_RUNS}, got {args.runs}")
    _check_output_file(args.json)
    problem = load(args.config, args.set or ())
    phases.lap("set-up")
    settings = problem.pso_settings(seed=args.seed, threads=args.threads)
    if args.out:
        _check_output_rate(problem, settings["t_max"])
    for line in _plan_header(problem, settings, args.runs):
        say(line)
    runs = _run_all(problem, settings["seed"], args.runs, args.threads)
    phases.lap("optimisation")
    say("Runs (cf. the paper's Table IV; structured evaluation on the optimiser's grid)")
    for line in _runs_table(runs):
        say(line)
    loud = _run_warnings(runs, settings["t_max"])

    x = np.mean([r.x for r in runs], axis=0)
    mean = problem.evaluate(*x)
    verification = problem.verify(*x, threads=runs[0].threads)
    phases.lap("verification")
    for line in _mean_report(len(runs), mean, verification):
        say(line)
    if not mean.feasible:
        loud.append(_infeasible_line("mean plan", mean, settings["t_max"]))
    if not verification.feasible:
        loud.append(_infeasible_line("mean plan, dense direct verification", verification, settings["t_max"]))
    plan_feasible = mean.feasible and verification.feasible
    steps = junction_steps(problem, *x)
    if problem.has_jerk_limit and (warning := jerk_warning(steps)):
        loud.append(warning)

    doc = {
        "version": __version__,
        "config_file": problem.source,
        "feasible": plan_feasible,
        "runs": [r.to_dict() for r in runs],
        "mean": dict(mean.to_dict(), x=x.tolist()),
        "verification": verification.to_dict(),
        "binding": verification.binding.to_dict(),
        "junctions": steps,
        "corner_blends": [_corner_dict(c) for c in problem.path.corner_blends],
        "wall_time": time.perf_counter() - start,
        "config": problem.config,
    }
    if args.compare_corners:
        doc["corner_comparison"] = _compare_corners(problem, args, x, say)
    phases.lap("report")
    if args.out:
        written = _write_outputs(problem, doc, runs, x, Path(args.out), not args.no_plots, phases)
        say()
        say(f"Wrote {len(written)} file(s) to {args.out}: " + ", ".join(p.name for p in written))
    doc["timings"] = dict(phases.seconds, total=phases.total())
    if args.json and not json_stdout:
        write_json(doc, args.json)
        phases.lap("export")
    if json_stdout:
        _print_json(doc)

    say()
    say(f"Wall time: {time.perf_counter() - start:.2f} s")
    say(phases.line())
    _say_loud(loud, out)
    return EXIT_OK if plan_feasible else EXIT_INFEASIBLE


def _check_output_file(path: str | None) -> None:
    """A ``--json`` file name that names a directory is refused before any work (naming it)."""
    if path and path != "-":
        check_output_file(path)


def _check_output_rate(problem: Problem, t_max: float) -> None:
    """``output.rate`` refused before planning when a plan up to ``pso.t_max`` would give a trajectory
    larger than the core samples (the core's bound; nothing is written)."""
    try:
        _core.trajectory_samples(t_max, 1.0 / problem.output_rate, "output.rate")
    except _core.InputError as e:
        raise ConfigError(
            f"output.rate = {problem.output_rate:g} Hz: {e.detail} (t_f can reach pso.t_max)"
        ) from e


def _corner_dict(c: Any) -> dict:
    keys = ("waypoint", "kind", "turn", "tangent_length", "deviation", "max_curvature", "length")
    return {k: getattr(c, k) for k in keys}


def _compare_corners(problem: Problem, args: argparse.Namespace, x: np.ndarray, say: Callable) -> list:
    """``plan --compare-corners``: the same plan with the other corner blend (same seed and runs), the
    table of docs/smooth-corners.md, and with --out the figure corner_comparison.png."""
    mine = problem.config["path"]["corner_blend"]
    other = "arc" if mine == "g2" else "g2"
    twin = load(args.config, [*(args.set or ()), f"path.corner_blend={other}"])
    settings = twin.pso_settings(seed=args.seed, threads=args.threads)
    x_other = np.mean([r.x for r in _run_all(twin, settings["seed"], args.runs, args.threads)], axis=0)
    rows, curves = [], []
    for p, xx in ((problem, x), (twin, x_other)):
        row, tr = corner_summary(p, xx, dt=1.0 / problem.output_rate)
        rows.append(row)
        curves.append((f"corner_blend = {row['corner_blend']}", tr))
    say()
    say("Corner blends compared (docs/smooth-corners.md)")
    for line in summary_lines(rows):
        say("  " + line)
    if args.out and not args.no_plots:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        joint = rows[0]["binding_joint"]
        fig = _plots().fig_corner_comparison(
            curves, joint, problem.limits, Path(args.out) / "corner_comparison.png"
        )
        say(f"Wrote {fig}")
    return rows


def _plan_header(problem: Problem, settings: dict, runs: int) -> list[str]:
    """What ``tetraj plan`` is about to do: the file, robot, path, PSO settings and mode."""
    cfg = problem.config
    return [
        f"tetraj {__version__}: {problem.source}",
        f"robot {cfg['robot']['name']!r} ({problem.dof} joints), path {cfg['path']['type']} of "
        f"{problem.path.num_segments} segments, length {problem.path_length:.4f} m",
        f"PSO: {settings['swarm_size']} particles x {settings['iterations']} iterations, "
        f"constraints {settings['constraints']}, bounds {settings['bounds']}, "
        f"{runs} run(s) from seed {settings['seed']}",
        _mode_line(problem.mode_settings()),
        "",
    ]


def _run_all(problem: Problem, base_seed: int, count: int, threads: int | None) -> list[Result]:
    """``count`` PSO runs from seeds base_seed, base_seed + 1, ...; a progress bar on a TTY."""
    runs: list[Result] = []
    tty = sys.stderr.isatty()
    for i in range(count):
        seed = base_seed + i
        bar = _ProgressBar(f"run {i + 1}/{count} (seed {seed})", sys.stderr) if tty else None
        try:
            runs.append(problem.optimize(seed=seed, threads=threads, progress=bar))
        finally:
            if bar is not None:
                bar.close()
    return runs


def _run_warnings(runs: list[Result], t_max: float) -> list[str]:
    """An INFEASIBLE line per run whose best x (or its dense verification) violates a limit."""
    loud: list[str] = []
    for i, r in enumerate(runs):
        if not r.feasible:
            loud.append(_infeasible_line(f"run {i + 1} (seed {r.seed})", r.best, t_max))
        elif not r.verification.feasible:
            what = f"run {i + 1} (seed {r.seed}), dense direct verification"
            loud.append(_infeasible_line(what, r.verification, t_max))
    return loud


def _mean_report(count: int, mean: Evaluation, verification: Evaluation) -> list[str]:
    """The mean solution's summary, its ratio tables and its binding constraint."""
    lines = ["", f"Mean solution of {count} run(s), re-evaluated", *_summary(mean), ""]
    lines += _ratio_table(mean, f"Max |value| / limit per joint ({mean.mode}, {mean.samples} samples)")
    lines.append("")
    lines += _ratio_table(
        verification,
        f"Verification: max |value| / limit ({verification.mode}, {verification.samples} samples)",
    )
    lines += [f"  feasible = {'yes' if verification.feasible else 'NO'}", ""]
    lines.append(f"Binding constraint: {_binding_line(verification)}")
    note = _conditioning_line(verification)
    if note:
        lines.append(note)
    return lines


def _say_loud(lines: list[str], out: TextIO) -> None:
    """Print the lines on ``out`` and, when that is not stderr, on stderr too (they must be seen)."""
    for line in lines:
        print(line, file=out)
        if out is not sys.stderr:
            print(line, file=sys.stderr)


def _print_json(doc: dict) -> None:
    """The document as strict JSON on stdout (``--json -``)."""
    print(json.dumps(to_jsonable(doc), indent=2, allow_nan=False))


def cmd_evaluate(args: argparse.Namespace) -> int:
    """``tetraj evaluate``: see the module docstring."""
    json_stdout = args.json == "-"
    out: TextIO = sys.stderr if json_stdout else sys.stdout
    _check_output_file(args.json)
    problem = load(args.config, args.set or ())
    ev = problem.evaluate(args.t_f, args.t_u, args.t_a, mode=args.mode, box=args.box)
    doc = dict(ev.to_dict(), version=__version__, config_file=problem.source, config=problem.config)
    if json_stdout:
        _print_json(doc)
    else:
        print(f"Evaluation of x = [{args.t_f}, {args.t_u}, {args.t_a}] s ({problem.source})", file=out)
        for line in _summary(ev):
            print(line, file=out)
        print(file=out)
        for line in _ratio_table(ev, "Max |value| / limit per joint"):
            print(line, file=out)
        print(file=out)
        print(f"Binding constraint: {_binding_line(ev)}", file=out)
        note = _conditioning_line(ev)
        if note:
            print(note, file=out)
        if ev.outside_box:
            print(f"Note: x is outside the optimiser's box ([pso]): {ev.outside_box}", file=out)
        if args.json:
            write_json(doc, args.json)
    warning = (
        jerk_warning(junction_steps(problem, args.t_f, args.t_u, args.t_a))
        if problem.has_jerk_limit
        else None
    )
    if warning:
        _say_loud([warning], out)
    if not ev.feasible:
        line = _infeasible_line(f"evaluation ({ev.mode})", ev)
        print(line, file=out)
        if out is not sys.stderr:
            print(line, file=sys.stderr)
        return EXIT_INFEASIBLE
    return EXIT_OK


def _mode_line(mode: dict) -> str:
    if mode["cruise_speed"] > 0:
        return (
            f"Mode: required cruise speed {mode['cruise_speed']:.6g} m/s "
            "(t_u = 2 s_e / v - t_f; the search runs over t_f, t_a)"
        )
    if mode["total_time"] > 0:
        return f"Mode: fixed total time t_f = {mode['total_time']:.6g} s (the search runs over t_u, t_a)"
    return "Mode: free (t_f, t_u, t_a all searched)"


def _compare_table(cmp: Any) -> list[str]:
    head = (
        f"{'':<34}{'t_f [s]':>9}{'J_e':>11}{'J':>9}{'tau/lim':>9}{'qd/lim':>9}{'qdd/lim':>9}"
        f"{'uniform':>9}{'feasible':>9}"
    )
    lines = [head, "-" * len(head)]

    def row(label: str, t_f: float, J_e: float, J: float, ratio: dict, share: float, ok: bool) -> str:
        cells = "".join(f"{float(np.max(ratio[q])):>9.4f}" for q in QUANTITIES)
        share_text = f"{100 * share:>8.2f}%" if np.isfinite(share) else f"{'-':>9}"
        return f"{label:<34}{t_f:>9.4f}{J_e:>11.2f}{J:>9.4f}{cells}{share_text}{'yes' if ok else 'NO':>9}"

    v = cmp.ours.verification
    lines.append(
        row("ours: PSO, 7-phase profile", v.t_f, v.J_e, v.J, v.ratio, cmp.ours.uniform_share, v.feasible)
    )
    t = cmp.toppra.evaluation
    lines.append(row("TOPP-RA time-optimal", t.t_f, t.J_e, t.J, t.ratio, math.nan, t.max_ratio() <= 1.0))
    if cmp.toppra_no_friction is not None:
        f = cmp.toppra_no_friction.evaluation
        lines.append(
            row("TOPP-RA, friction left out", f.t_f, f.J_e, f.J, f.ratio, math.nan, f.max_ratio() <= 1.0)
        )
    return lines


def cmd_compare(args: argparse.Namespace) -> int:
    """``tetraj compare``: see the module docstring."""
    try:
        require_toppra()
    except MissingDependencyError as e:
        print(f"tetraj: error: {e}", file=sys.stderr)
        return EXIT_USER_ERROR
    start = time.perf_counter()
    _check_output_file(args.json)
    problem = load(args.config, args.set or ())
    cfg = problem.config
    print(f"tetraj {__version__}: {problem.source}")
    print(
        f"robot {cfg['robot']['name']!r} ({problem.dof} joints), path of {problem.path.num_segments} "
        f"segments, length {problem.path_length:.4f} m; "
        f"limits x (1 - {cfg['pso']['limit_margin']:g}) on both sides"
    )
    print(_mode_line(problem.mode_settings()))
    cmp = compare(problem, seed=args.seed, threads=args.threads, gridpoints=args.gridpoints)
    for line in _compare_report(cmp):
        print(line)
    doc = {"version": __version__, "config_file": problem.source, **cmp.to_dict(), "config": cfg}
    if args.bound:  # the lower bound on J for the plan's own section and mode (docs/compare.md)
        print("\n".join(_bound_report(problem, cmp, doc)))
    if args.json:
        write_json(doc, args.json)
    if args.out:
        written = _write_comparison(problem, cmp, doc, Path(args.out), not args.no_plots)
        print()
        print(f"Wrote {len(written)} file(s) to {args.out}: " + ", ".join(p.name for p in written))
    print(f"Wall time: {time.perf_counter() - start:.2f} s")
    return EXIT_OK


def _bound_report(problem: Problem, cmp: Any, doc: dict) -> list[str]:
    """``compare --bound``: the certified lower bound on J (into ``doc["bound"]``) and our gap to it."""
    lb = plan_bound(problem, cmp.ours)
    doc["bound"] = lb.to_dict(arrays=True)
    gap = lb.gap(cmp.ours.verification.J)
    return [
        f"Lower bound, same path, limits and uniform section (certified, {lb.gridpoints} gridpoints):",
        f"  J >= {lb.J:.4f} (its J_t {lb.J_t:.4f} s, J_e {lb.J_e:.2f}): ours is {gap:.2f} % above",
    ]


def _compare_report(cmp: Any) -> list[str]:
    """Both plans with our cost, their ratios, and what the friction bound costs TOPP-RA."""
    topp = cmp.toppra
    lines = [
        "",
        "Our plan beside TOPP-RA's time-optimal timing of the same joint path, under the same limits,",
        "both scored by tetraj's core (J_e [N^2 m^2 s] = integral of tau^T tau dt, friction included;",
        "ratios are max |value| / limit; ours: dense direct verification)",
        *_compare_table(cmp),
        "",
    ]
    ours = cmp.ours.verification
    lines.append(
        f"t_f(ours) / t_f(TOPP-RA) = {cmp.time_ratio:.4f}   J_e(ours) / J_e(TOPP-RA) = "
        f"{ours.J_e / topp.evaluation.J_e:.4f}   J(ours) / J(TOPP-RA) = {ours.J / topp.evaluation.J:.4f}"
    )
    lines.append(
        f"  what the uniform-speed section ({100 * cmp.ours.uniform_share:.1f} % of the path at "
        f"{ours.sd_max:.5f} m/s) and the jerk-continuous 7-phase profile cost in time"
    )
    b = topp.evaluation.binding
    lines.append(
        f"TOPP-RA: {topp.gridpoints} gridpoints, limits at both ends and the middle of every interval; "
        f"elsewhere our evaluation finds at most {b.ratio:.5f} x a limit ({b.label}, s = {b.s:.4f} m)"
    )
    if cmp.toppra_no_friction is not None:
        f = cmp.toppra_no_friction.evaluation
        lines.append(
            f"Friction mu g' sd (not of TOPP-RA's form) is bounded conservatively ({topp.passes} passes, t_f "
            + " -> ".join(f"{x:.6f}" for x in topp.t_f_passes)
            + " s)."
        )
        lines.append(
            f"  Left out of TOPP-RA's constraints: t_f = {f.t_f:.6f} s (the bound costs "
            f"{100 * (topp.t_f / f.t_f - 1):.4f} % in time), but then tau reaches {f.max_ratio('tau'):.4f} x "
            "its limit"
        )
    return lines


def _write_comparison(problem: Problem, cmp: Any, doc: dict, out_dir: Path, plots: bool) -> list[Path]:
    """compare.json and, with ``plots``, the figure of both path speeds over s."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = [write_json(doc, out_dir / "compare.json")]
    if plots:
        figs = _plots()
        topp = cmp.toppra
        x = cmp.ours.x
        states = np.asarray(problem.profile(*x).evaluate(np.linspace(0.0, x[0], 4001)))
        curves = [
            (f"ours: t_f = {x[0]:.3f} s", states[:, 0], states[:, 1]),
            (f"TOPP-RA time-optimal: t_f = {topp.t_f:.3f} s", topp.evaluation.s, topp.evaluation.sd),
        ]
        if "bound" in doc:
            curves.append(
                (
                    f"lower bound (its relaxed ṡ): J >= {doc['bound']['J']:.3f}",
                    doc["bound"]["s"],
                    doc["bound"]["sd"],
                )
            )
        written.append(
            figs.fig_speed_comparison(
                curves, out_dir / "speed_comparison.png", bound=(topp.evaluation.s, topp.sd_bound)
            )
        )
    return written


def cmd_check(args: argparse.Namespace) -> int:
    """``tetraj check``: see the module docstring."""
    json_stdout = args.json == "-"
    out: TextIO = sys.stderr if json_stdout else sys.stdout
    report = check_path(args.config, args.set or ())
    print(f"tetraj {__version__}: {args.config}", file=out)
    lines = format_report(report)
    for line in lines:
        print(line, file=out)
    doc = dict(report, version=__version__, config_file=str(args.config))
    if args.json:
        if json_stdout:
            _print_json(doc)
        else:
            write_json(doc, args.json)
    ok = bool(report["tangent_continuous"] and report["reachable"])
    if not ok:
        verdict = next(x for x in lines if x.startswith(("NOT TANGENT-CONTINUOUS", "UNREACHABLE")))
        if out is not sys.stderr:
            print(verdict, file=sys.stderr)
        return EXIT_USER_ERROR
    return EXIT_OK


# ----------------------------------------------------------------------------------------------
# Parser and entry point
# ----------------------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The argparse parser of the ``tetraj`` command."""
    parser = argparse.ArgumentParser(
        prog="tetraj",
        description="Time-energy optimal timing of a robot tool path with a uniform-speed section.",
        epilog="Exit codes: 0 ok, 2 user error, 3 infeasible plan.",
    )
    parser.add_argument("--version", action="version", version=f"tetraj {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for add in (_add_plan, _add_evaluate, _add_compare, _add_check, add_batch, add_front):
        p = add(sub)
        p.add_argument(
            "--set",
            action="extend",
            nargs="+",
            default=[],
            metavar="KEY=VALUE",
            help="override a configuration value, e.g. pso.seed=3 'robot.tau_max=[10,65,45,25,10,5]' "
            "(VALUE is a TOML literal; put --set after the positional arguments)",
        )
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


def _add_compare(sub: Any) -> argparse.ArgumentParser:
    cp = sub.add_parser(
        "compare", help="our plan beside TOPP-RA's time-optimal timing (pip install tetraj[compare])"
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
    cp.add_argument("--out", default=None, metavar="DIR", help="write compare.json and speed_comparison.png")
    cp.add_argument("--json", default=None, metavar="FILE", help="write the comparison as JSON")
    cp.add_argument("--no-plots", action="store_true", help="with --out: do not draw the figure")
    cp.add_argument("--bound", action="store_true", help="also the lower bound on J (docs/compare.md)")
    cp.set_defaults(func=cmd_compare)
    return cp


def _add_check(sub: Any) -> argparse.ArgumentParser:
    chk = sub.add_parser("check", help="check the path: segments, tangent continuity, reachability")
    chk.add_argument("config", metavar="CONFIG", help="TOML configuration file")
    chk.add_argument("--json", default=None, metavar="FILE", help="write the report as JSON ('-': stdout)")
    chk.set_defaults(func=cmd_check)
    return chk


def main(argv: list[str] | None = None) -> int:
    """Run the ``tetraj`` command line; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # argparse reports usage errors itself (exit 2) and --help (exit 0)
        return int(e.code) if isinstance(e.code, int) else EXIT_USER_ERROR
    if not getattr(args, "command", None):
        parser.print_help(sys.stderr)
        return EXIT_USER_ERROR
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
