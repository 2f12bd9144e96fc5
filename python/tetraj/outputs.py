"""The files of ``tetraj plan --out`` and ``tetraj compare --out``: result.json (or compare.json), the
1 kHz trajectory CSV and the figures, and the wall time by phase that result.json records.
"""

from __future__ import annotations

import time
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__, _core, _import_seconds, plots
from .branch import branch_dict
from .config.errors import ConfigError
from .corners import corner_dict
from .export import (
    PLOT_SAMPLES,
    check_output_file,
    plot_step,
    stream_trajectory,
    trajectory_columns,
    trajectory_table,
    write_json,
    write_trajectory_blocks,
)
from .html_report import limit_ratios
from .leads import leads_needed
from .problem import Problem
from .results import Result

__all__ = [
    "Phases",
    "check_json_target",
    "check_output_rate",
    "figures",
    "plan_document",
    "write_plan_files",
    "write_comparison_files",
    "write_corner_figure",
]


def figures(out: str | None, no_plots: bool) -> Any:
    """The figures module :mod:`tetraj.plots` when a command draws (``--out`` without ``--no-plots``),
    else None; imported on first use: matplotlib takes a while to import, and only the commands that
    draw need it."""
    if not out or no_plots:
        return None
    return plots


def check_json_target(path: str | None) -> None:
    """A ``--json`` file name that names a directory is refused before any work (naming it)."""
    if path and path != "-":
        check_output_file(path)


def check_output_rate(problem: Problem, t_max: float) -> None:
    """``output.rate`` refused before planning when a plan up to ``pso.t_max`` would give a trajectory
    file of more than ``_core.MAX_EXPORT_SAMPLES`` samples (the core's bound; nothing is written)."""
    try:
        _core.trajectory_samples(t_max, 1.0 / problem.output_rate, "output.rate", _core.MAX_EXPORT_SAMPLES)
    except _core.InputError as e:
        raise ConfigError(
            f"output.rate = {problem.output_rate:.15g} Hz: {e.detail} (t_f can reach pso.t_max)"
        ) from e


def plan_document(
    problem: Problem, runs: list[Result], x: np.ndarray, mean: tuple, steps: list, wall_time: float
) -> dict:
    """The JSON document of ``tetraj plan``: the runs, the mean plan (structured, then its dense direct
    verification), the junctions, the corner blends and the configuration."""
    structured, verification = mean
    doc = {
        "version": __version__,
        "config_file": problem.source,
        "feasible": structured.feasible and verification.feasible,
        "runs": [r.to_dict() for r in runs],
        "mean": dict(structured.to_dict(), x=x.tolist()),
        "verification": verification.to_dict(),
        "binding": verification.binding.to_dict(),
        "box_bound": problem.box_bound_dict(*x),
        "seam": problem.seam_dict(*x),
        "junctions": steps,
        "ik_branch": branch_dict(problem.ik_branch),
        "corner_blends": [corner_dict(c) for c in problem.path.corner_blends],
        "wall_time": wall_time,
        "config": problem.config,
    }
    if not doc["feasible"]:  # what would work on the same path and limits
        doc["suggestion"] = dict(problem.feasible_limits(), leads=leads_needed(problem))
    return doc


class Phases:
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


def _write_trajectory(problem: Problem, x: np.ndarray, out_dir: Path, plots: bool) -> tuple[Any, list[Path]]:
    """trajectory.csv (or .npz: ``output.format``) at ``output.rate``, and with ``plots`` the trajectory
    the figures draw: the file's own samples when they are at most PLOT_SAMPLES (sampled once), else
    the file is streamed (:func:`tetraj.export.stream_trajectory`, the same bytes) and the figures get
    PLOT_SAMPLES samples."""
    fmt = problem.config["output"]["format"]
    target = out_dir / f"trajectory.{fmt}"
    dt, t_f = 1.0 / problem.output_rate, float(x[0])
    if plots and _core.trajectory_samples(t_f, dt, "output.rate", _core.MAX_EXPORT_SAMPLES) <= PLOT_SAMPLES:
        traj = problem.sample(*x, dt=dt, mode="direct")
        seam = (problem.path.seam_begin, problem.path.seam_end)
        table = trajectory_table(traj, problem.dof, jerk=problem.has_jerk_limit, seam=seam)
        columns = trajectory_columns(problem.dof, problem.has_jerk_limit, seam=True)
        return traj, [write_trajectory_blocks(target, columns, [table], fmt=fmt)]
    written = [stream_trajectory(problem, x, target)]
    traj = problem.sample(*x, dt=plot_step(problem, t_f), mode="direct") if plots else None
    return traj, written


def write_plan_files(
    problem: Problem,
    doc: dict,
    runs: list[Result],
    x: np.ndarray,
    out_dir: Path,
    figs: Any,
    phases: Phases | None = None,
) -> list[Path]:
    """trajectory.csv, with ``figs`` (the module :mod:`tetraj.plots`, or None) the figures, then
    result.json with the time of every phase before it."""
    phases = phases or Phases()
    out_dir.mkdir(parents=True, exist_ok=True)
    traj, written = _write_trajectory(problem, x, out_dir, figs is not None)
    phases.lap("export")
    if figs is not None:
        written += _plan_figures(figs, problem, doc, runs, x, traj, out_dir)
        phases.lap("plots")
    # result.json last, with the time of every phase before it
    doc["timings"] = dict(phases.seconds, total=phases.total())
    written.insert(0, write_json(doc, out_dir / "result.json"))
    phases.lap("export")
    return written


def figure_name(problem: Problem) -> str:
    """The name in every figure's title: the robot's, and the configuration file's when there is one."""
    robot = problem.config["robot"].get("name") or "robot"
    return f"{robot} ({Path(problem.source).name})" if problem.source else str(robot)


def binding_point(traj: Any, s: float) -> np.ndarray:
    """P(s) [m] of the sampled trajectory at arc length ``s`` (linear between its samples)."""
    s_grid = np.asarray(traj.s, dtype=float)
    pos = np.asarray(traj.path_position, dtype=float)
    return np.array([np.interp(s, s_grid, pos[:, k]) for k in range(3)])


def _plan_figures(
    figs: Any, problem: Problem, doc: dict, runs: list[Result], x: np.ndarray, traj: Any, out_dir: Path
) -> list[Path]:
    """The figures of ``tetraj plan --out``, each titled with the robot / configuration and the binding
    point of the plan's verification (doc["binding"]) marked."""
    switching = list(problem.profile(*x).switching_times)
    limits: dict[str, Any] = problem.limits
    robot_cfg = problem.config["robot"]
    limits["q_min"], limits["q_max"] = robot_cfg["q_min"], robot_cfg["q_max"]
    name, binding = figure_name(problem), doc["binding"]
    point = (binding_point(traj, float(binding["s"])), figs.binding_label(binding))
    labels = [f"run {i + 1} (seed {r.seed})" for i, r in enumerate(runs)]
    pos, tool, util = traj.path_position, traj.tool_position, out_dir / "utilisation.png"
    jobs = [
        partial(figs.fig_joint_states, traj, limits, out_dir, name=name, binding=binding, figures=[i])
        for i in range(-(-problem.dof // 2))
    ]
    jobs += [
        partial(figs.fig_convergence, [r.history for r in runs], out_dir / "convergence.png", labels, name),
        partial(figs.fig_path_3d, pos, tool, out_dir / "path_3d.png", name=name, binding=point),
        partial(figs.fig_profile, traj, switching, out_dir / "profile.png", name, binding),
        partial(figs.fig_tool_speed, traj, switching, out_dir / "tool_speed.png", name, binding),
        partial(figs.fig_utilisation, traj.t, limit_ratios(traj, limits), limits, util, name, binding),
    ]
    # what each figure costs to draw, relative to convergence.png (bench/plot_phases.py on the paper's
    # plan: a joint-state figure of 8 panels 0.2 s of CPU), so that the two processes finish together
    drawn = figs.draw_all(jobs, weights=[5.0] * (len(jobs) - 5) + [1.0, 2.0, 2.5, 1.25, 3.0])
    # the files in the order they were always listed: convergence, joint states, path, profile, speed,
    # then the utilisation
    joint_files = [p for paths in drawn[: len(jobs) - 5] for p in paths]
    return [drawn[-5], *joint_files, *drawn[-4:]]


def write_comparison_files(problem: Problem, cmp: Any, doc: dict, out_dir: Path, figs: Any) -> list[Path]:
    """compare.json and, with ``figs`` (the module :mod:`tetraj.plots`, or None), the figure of both
    path speeds over s (and the lower bound's, with ``doc["bound"]``)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = [write_json(doc, out_dir / "compare.json")]
    if figs is not None:
        topp = cmp.toppra
        x = cmp.ours.x
        states = np.asarray(problem.profile(*x).evaluate(np.linspace(0.0, x[0], 4001)))
        curves = [
            (f"ours: t_f = {x[0]:.3f} s", states[:, 0], states[:, 1]),
            (f"TOPP-RA time-optimal: t_f = {topp.t_f:.3f} s", topp.evaluation.s, topp.evaluation.sd),
        ]
        if "bound" in doc:  # tetraj compare --bound
            lb = doc["bound"]
            curves.append((f"lower bound (its relaxed ṡ): J >= {lb['J']:.3f}", lb["s"], lb["sd"]))
        written.append(
            figs.fig_speed_comparison(
                curves,
                out_dir / "speed_comparison.png",
                bound=(topp.evaluation.s, topp.sd_bound),
                name=figure_name(problem),
            )
        )
    return written


def write_corner_figure(figs: Any, curves: list, rows: list[dict], limits: dict, out_dir: Path) -> Path:
    """corner_comparison.png of ``tetraj plan --compare-corners`` (q-ddot and jerk of the binding joint)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    return figs.fig_corner_comparison(
        curves, rows[0]["binding_joint"], limits, out_dir / "corner_comparison.png"
    )
