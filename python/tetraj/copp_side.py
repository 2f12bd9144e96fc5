"""COPP side by side: the same joint path and limits given to COPP's solvers (PyPI ``copp-py``, the extra
``tetraj[copp]``), beside tetraj's bound without the uniform section.

COPP times a fixed joint path; it has no uniform-speed section, no Cartesian path or IK and no friction.
It gets the core's own joint path at the gridpoints (q, g', g'' of ``_core.path_coefficients``), the
joint speed, acceleration and torque limits, and the core's RNEA (without friction) as its inverse
dynamics, from which it forms the torque rows τ = (M g'' + C g') ṡ² + M g' s̈ + G itself. TOPP2 is its
time-optimal solver (reachability analysis: a greedy forward pass), COPP2 its SOCP, here with the
objective w1 t + w2 ∫τᵀτ dt (``ThermalEnergy`` with unit normalisation) and with w1 t alone.

COPP takes *one* (q, g', g'') per station and imposes every station's rows with the s̈ of both intervals
that meet there. tetraj's discretisation imposes the rows at each end of an interval with that
interval's own one-sided coefficients, which differ where g'' jumps (the segment boundaries). So the two
solve the same program only on gridpoints where g' and g'' are one-valued: :func:`copp_grid` gives
such a grid, and :func:`copp_runs` refuses any other (docs/compare.md, "COPP side by side").

COPP 0.2.3's COPP2 enters the torque into its energy cone with the wrong sign of the gravity term (its
cone holds G - (τ - G) = 2G - τ: ``clarabel_objective_thermal_energy_copp2`` in
src/copp/copp2/opt2/copp2_socp.rs of github.com/TOPP-THU/copp), so it minimises ∫|τ - 2G|² dt while
reporting ∫|τ|² dt. COPP2 is therefore given RNEA - 2G for its objective (the limits are built before,
from the true RNEA), which makes its cone hold -τ; a run whose solver objective then differs from
w1 t + w2 ∫τᵀτ dt (a copp-py with the sign fixed) is refused. The timings are scored by the core
(:meth:`tetraj.Problem.evaluate_timing`, which includes friction).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
from .compare import MissingDependencyError
from .problem import Problem

__all__ = ["CoppRun", "require_copp", "copp_grid", "copp_energy", "copp_runs"]


def require_copp() -> Any:
    """Import and return ``copp_py`` (an ImportError naming what to install)."""
    try:
        import copp_py
    except ImportError as e:
        raise MissingDependencyError(
            f"COPP is not installed: pip install tetraj[copp] (import error: {e})"
        ) from e
    return copp_py


@dataclass(frozen=True)
class CoppRun:
    """One COPP solve: t_f [s], its objective value and energy term (COPP2, no friction, by COPP2's rule:
    :func:`copp_energy`; NaN for TOPP2; no energy for the time-only run), solve time [s], the core's
    evaluation of the timing (``evaluation``, with friction) and the path speed ṡ at the gridpoints."""

    solver: str
    t_f: float
    objective: float
    energy: float
    solve_time: float
    evaluation: Any
    sd: np.ndarray


def copp_grid(problem: Problem, intervals: int = 400) -> np.ndarray:
    """``intervals`` + 1 uniform gridpoints [m] on [0, s_e], every inner one at least a quarter interval
    from the segment boundaries (one within it moves to a quarter interval from the boundary on its own
    side), so that g' and g'' are one-valued at every gridpoint (:func:`copp_runs`)."""
    if int(intervals) < 2:
        raise ValueError(f"copp_grid.intervals: expected >= 2 intervals, got {intervals}")
    s_e = problem.path_length
    grid = np.linspace(0.0, s_e, int(intervals) + 1)
    quarter = 0.25 * s_e / int(intervals)
    inner = grid[1:-1]  # a view: moved in place
    for s_b in problem.path.boundaries[1:-1]:
        near = np.abs(inner - s_b) < quarter
        inner[near] = np.where(inner[near] >= s_b, s_b + quarter, s_b - quarter)
    return grid


def _stations(problem: Problem, grid: np.ndarray) -> Any:
    """The path coefficients at ``grid``; a ValueError where g' or g'' is two-valued."""
    left = _core.path_coefficients(problem.core, grid, "left")
    right = _core.path_coefficients(problem.core, grid, "right")
    for name, a, b in (("g'", left.dq, right.dq), ("g''", left.ddq, right.ddq)):
        a, b = np.asarray(a), np.asarray(b)
        jump = np.max(np.abs(a - b), axis=1)
        bad = np.flatnonzero(jump > 1e-9 * (1.0 + np.max(np.abs(b))))
        if bad.size:
            k = int(bad[0])
            raise ValueError(
                f"copp_runs.grid: expected gridpoints where g' and g'' are one-valued (COPP takes one "
                f"per station; copp_grid() gives such a grid), got s[{k}] = {grid[k]:.9g} m where "
                f"{name} jumps by {jump[k]:.3g}"
            )
    return right


def _robot(copp: Any, problem: Problem, grid: np.ndarray) -> Any:
    pc = _stations(problem, grid)
    n, lim = problem.dof, problem.limits
    dynamics = _core.RobotSolver(problem.robot)
    robot = copp.Robot(n, inverse_dynamics=lambda q, dq, ddq: np.asarray(dynamics.rnea(q, dq, ddq)))
    robot.append_s(grid)
    robot.set_q(np.asarray(pc.q), np.asarray(pc.dq), np.asarray(pc.ddq), 0)
    robot.add_velocity_limits(lim["qd"], -lim["qd"], start_idx_s=0)
    robot.add_acceleration_limits(lim["qdd"], -lim["qdd"], start_idx_s=0)
    robot.add_torque_limits(lim["tau"], -lim["tau"], start_idx_s=0)
    return robot


def _run(problem: Problem, grid: np.ndarray, solver: str, b: Any, objective: tuple, elapsed: float):
    sd = np.sqrt(np.maximum(np.asarray(b, dtype=float), 0.0))
    t_f = float(np.sum(2.0 * np.diff(grid) / np.maximum(sd[:-1] + sd[1:], 1e-300)))
    return CoppRun(solver, t_f, objective[0], objective[1], elapsed, problem.evaluate_timing(grid, sd), sd)


def copp_energy(problem: Problem, grid: np.ndarray, b: np.ndarray) -> float:
    """COPP2's energy [N² m² s] of the profile b = ṡ² at ``grid``: Σ 2Δ_k / (√b_k + √b_k+1) |τ_k|², τ_k the
    frictionless torque at gridpoint k with the s̈ of interval k (the core's structured coefficients)."""
    b = np.maximum(np.asarray(b, dtype=float), 0.0)
    pc = _core.path_coefficients(problem.core, grid, "right")
    u = np.diff(b) / (2.0 * np.diff(grid))
    tau = np.asarray(pc.a)[:-1] * u[:, None] + np.asarray(pc.b)[:-1] * b[:-1, None] + np.asarray(pc.c)[:-1]
    dt = 2.0 * np.diff(grid) / np.maximum(np.sqrt(b[:-1]) + np.sqrt(b[1:]), 1e-300)
    return float(np.sum(dt * np.sum(tau**2, axis=1)))


def _copp2(copp: Any, problem: Problem, robot: Any, grid: np.ndarray, w1: float, w2: float | None):
    """COPP2 with w1 t + w2 ∫τᵀτ dt (the robot's dynamics compensated, see above), or w1 t alone
    (w2 None)."""
    objectives = [copp.objective.Time(w1)]
    if w2 is not None:
        objectives.append(copp.objective.ThermalEnergy(w2, np.ones(problem.dof)))
    start = time.perf_counter()
    res = copp.solver.copp2_socp.solve_expert(
        copp.solver.copp2_socp.Problem(robot, objectives, (0, len(grid) - 1), (0.0, 0.0))
    )
    elapsed = time.perf_counter() - start
    if res.a is None:
        raise _core.Error(f"COPP2 did not solve the problem: {res.solver_status}")
    run = _run(problem, grid, "COPP2, time only", res.a, (float("nan"), float("nan")), elapsed)
    if w2 is None:
        return CoppRun(run.solver, run.t_f, w1 * run.t_f, run.energy, elapsed, run.evaluation, run.sd)
    energy = copp_energy(problem, grid, res.a)
    objective = w1 * run.t_f + w2 * energy
    if abs(float(res.obj_val) - objective) > 1e-6 * objective:
        raise _core.Error(
            f"COPP2's cone program minimised {float(res.obj_val):.9g}, not its stated objective "
            f"w1 t + w2 J_e = {objective:.9g} of its solution (tetraj.copp_side compensates the gravity "
            f"sign of copp-py 0.2.3's energy cone; is this another copp-py?)"
        )
    return CoppRun("COPP2", run.t_f, objective, energy, elapsed, run.evaluation, run.sd)


def _energy_dynamics(dynamics: Any) -> Any:
    """RNEA - 2G: COPP2's energy cone then holds -τ instead of 2G - τ (the module's docstring)."""

    def inverse_dynamics(q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        zero = np.zeros_like(q)
        return np.asarray(dynamics.rnea(q, dq, ddq)) - 2.0 * np.asarray(dynamics.rnea(q, zero, zero))

    return inverse_dynamics


def copp_runs(problem: Problem, grid: np.ndarray) -> dict:
    """COPP's TOPP2 (time-optimal), COPP2 with the time term alone (``"COPP2_time"``) and COPP2
    (time-energy) on the problem's joint path at ``grid`` (one-valued g', g'': :func:`copp_grid`)."""
    copp = require_copp()
    grid = np.asarray(grid, dtype=float)
    robot = _robot(copp, problem, grid)
    start = time.perf_counter()
    b = copp.solver.topp2_ra.solve(
        copp.solver.topp2_ra.Problem(robot.constraints, (0, len(grid) - 1), (0.0, 0.0))
    )
    topp2 = _run(problem, grid, "TOPP2", b, (float("nan"), float("nan")), time.perf_counter() - start)
    cost = problem.config["cost"]
    w1, w2 = float(cost["w1"]), float(cost["w2"])
    time_only = _copp2(copp, problem, robot, grid, 1.0, None)
    robot.set_inverse_dynamics(_energy_dynamics(_core.RobotSolver(problem.robot)))  # limits stay
    return {"TOPP2": topp2, "COPP2_time": time_only, "COPP2": _copp2(copp, problem, robot, grid, w1, w2)}
