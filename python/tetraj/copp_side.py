"""COPP side by side: the same joint path and limits given to COPP's solvers (PyPI ``copp-py``, the extra
``tetraj[copp]``), beside tetraj's bound without the uniform section.

COPP times a fixed joint path; it has no uniform-speed section, no Cartesian path or IK and no friction.
It gets the core's own joint path on the bound's gridpoints (q, g', g'' of ``_core.path_coefficients``,
right-side values at segment boundaries), the joint speed, acceleration and torque limits, and the
core's RNEA (without friction) as its inverse dynamics. TOPP2 is its time-optimal solver (reachability
analysis), COPP2 its SOCP with the objective w1 t + w2 ∫τᵀτ dt (``ThermalEnergy`` with unit
normalisation). The timings are scored by the core (:meth:`tetraj.Problem.evaluate_timing`, which
includes friction).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
from .compare import MissingDependencyError
from .problem import Problem

__all__ = ["CoppRun", "require_copp", "copp_runs"]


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
    """One COPP solve: t_f [s], its own objective value and energy term (COPP2, no friction; NaN for
    TOPP2), solve time [s], and the core's evaluation of the timing (``evaluation``, with friction)."""

    solver: str
    t_f: float
    objective: float
    energy: float
    solve_time: float
    evaluation: Any


def _robot(copp: Any, problem: Problem, grid: np.ndarray) -> Any:
    pc = _core.path_coefficients(problem.core, grid, "right")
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
    return CoppRun(solver, t_f, objective[0], objective[1], elapsed, problem.evaluate_timing(grid, sd))


def copp_runs(problem: Problem, grid: np.ndarray) -> dict:
    """COPP's TOPP2 (time-optimal) and COPP2 (time-energy) on the problem's joint path at ``grid``."""
    copp = require_copp()
    robot = _robot(copp, problem, grid)
    last = len(grid) - 1
    start = time.perf_counter()
    b = copp.solver.topp2_ra.solve(copp.solver.topp2_ra.Problem(robot.constraints, (0, last), (0.0, 0.0)))
    topp2 = _run(problem, grid, "TOPP2", b, (float("nan"), float("nan")), time.perf_counter() - start)
    cost = problem.config["cost"]
    objectives = [
        copp.objective.Time(cost["w1"]),
        copp.objective.ThermalEnergy(cost["w2"], np.ones(problem.dof)),
    ]
    start = time.perf_counter()
    res = copp.solver.copp2_socp.solve_expert(
        copp.solver.copp2_socp.Problem(robot, objectives, (0, last), (0.0, 0.0))
    )
    elapsed = time.perf_counter() - start
    if res.a is None:
        raise _core.Error(f"COPP2 did not solve the problem: {res.solver_status}")
    copp2 = _run(
        problem, grid, "COPP2", res.a, (float(res.objective_value), float(res.objective_terms[1])), elapsed
    )
    return {"TOPP2": topp2, "COPP2": copp2}
