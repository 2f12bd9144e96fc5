"""How good is the plan? A convex lower bound on J for the same path, limits and uniform section.

With b(s) = ṡ² and a(s) = s̈ along the same joint path q = g(s), the torque without friction is affine in
(a, b), the time is ∫ b^(-1/2) ds and the energy ∫ τᵀτ b^(-1/2) ds, both convex (Verscheure et al.
2009). The core (``_core.bound_problem``, cpp/src/bound.cpp) assembles that second-order cone program
from its structured coefficients (the same cubic interpolation of the IK grid as the planner's
evaluation); this module only hands it to the conic solver Clarabel (PyPI ``clarabel``, the extra
``tetraj[compare]``) and reads the result.

What the number is (docs/compare.md, "The lower bound"): with ``certified=True`` (the default) the
optimum of a relaxation that every continuous timing of the structured model satisfies (interval means,
Jensen, exact coefficient ranges on the IK cells, the tent of the path acceleration bound), so it is a
lower bound on J of every feasible timing with the same uniform section and mode, whatever the grid, up
to the solver's tolerance; it is read from the solver's *dual* objective where that is the lower one.
With ``certified=False`` it is the optimum of the classical discretisation (b piecewise linear in s,
s̈ constant per interval, the limits at both ends of every interval only), which converges to the
continuous optimum from *above* and is not a bound. Both use the full limits (no ``limit_margin``) and,
by default, the plan's own uniform section (b constant on the plan's uniform s-interval; its speed fixed
in ``cruise_speed`` mode, t_f <= total_time in ``total_time`` mode). Jerk limits are not part of either
(dropping a constraint only lowers the bound).

Viscous friction τ = τ0 + mu g' ṡ is relaxed, never tightened: in the certified relaxation the mean
torque takes it through R, the interval mean of √b, with R² <= B and R >= B / √b_max (b_max: the
joint-speed bound); in the discretisation the limit stays exact where friction pulls away from it and
√b is replaced by its chord on [0, b_max] where it pushes towards it. ``friction=False`` bounds the
frictionless problem instead, which is not a bound on a plan with friction (:attr:`LowerBound.friction`
says which).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from . import _core
from .compare import MissingDependencyError
from .problem import Problem
from .results import LowerBound

__all__ = ["CLARABEL_HINT", "LowerBound", "require_clarabel", "uniform_interval", "lower_bound", "plan_bound"]

#: What to install for this module.
CLARABEL_HINT = "pip install tetraj[compare]"


def require_clarabel() -> Any:
    """Import and return ``clarabel`` (an ImportError naming what to install)."""
    try:
        import clarabel
        import scipy.sparse  # noqa: F401
    except ImportError as e:
        raise MissingDependencyError(
            f"the lower bound needs Clarabel, which is not installed: {CLARABEL_HINT} (import error: {e})"
        ) from e
    return clarabel


def uniform_interval(problem: Problem, t_f: float, t_u: float, t_a: float) -> tuple[float, float]:
    """The uniform-speed s-interval [s(t_3), s(t_4)] [m] of the 7-phase timing x = [t_f, t_u, t_a]."""
    profile = problem.profile(t_f, t_u, t_a)
    T = profile.switching_times
    return float(profile.at(T[3]).s), float(profile.at(T[4]).s)


def _solve(clarabel: Any, bp: Any, w1: float, w2: float) -> tuple[np.ndarray, float, str, float]:
    import scipy.sparse as sp

    A = sp.csc_matrix(
        (np.asarray(bp.A_val), (np.asarray(bp.A_row), np.asarray(bp.A_col))), shape=(bp.rows, bp.cols)
    )
    q = w1 * np.asarray(bp.q_time) + w2 * np.asarray(bp.q_energy)
    P = sp.csc_matrix((bp.cols, bp.cols))
    cones = [clarabel.ZeroConeT(bp.zero), clarabel.NonnegativeConeT(bp.nonnegative)]
    cones += [clarabel.SecondOrderConeT(k) for k in bp.soc]
    start = time.perf_counter()
    for tol in (1e-9, 1e-7):  # the tight tolerance first; some programs stall there (Panda, no friction)
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = tol
        settings.max_iter = 400
        solution = clarabel.DefaultSolver(P, q, A, np.asarray(bp.h), cones, settings).solve()
        status = str(solution.status)
        if "Solved" in status:  # Solved or AlmostSolved
            break
    elapsed = time.perf_counter() - start
    if "Solved" not in status:
        raise _core.Error(f"the lower bound's cone program was not solved: Clarabel status {status}")
    lower = min(float(solution.obj_val), float(solution.obj_val_dual))
    return np.asarray(solution.x, dtype=float), lower, status, elapsed


def lower_bound(
    problem: Problem,
    uniform: tuple[float, float] | None = None,
    cruise_speed: float = 0.0,
    total_time: float = 0.0,
    friction: bool = True,
    certified: bool = True,
    intervals: int = 400,
    refine: int = 1,
    grid: Any = None,
) -> LowerBound:
    """The lower bound on J for the problem's path and limits.

    Parameters
    ----------
    problem : Problem
    uniform : (float, float), optional
        The uniform-speed s-interval [m] (e.g. :func:`uniform_interval` of a plan); None: none.
    cruise_speed, total_time : float
        The mode: a fixed cruise speed [m/s] on the section, or t_f <= total_time [s]; 0: free.
    friction : bool
        Include viscous friction (relaxed); False: the frictionless problem.
    certified : bool
        True: the certified relaxation on the IK nodes (a lower bound whatever the grid); False: the
        Verscheure discretisation (converges to the continuous optimum from above; not a bound).
    intervals : int
        Uniform intervals of the discretisation's grid (segment boundaries and the section's ends are
        added); ``certified=False`` only.
    refine : int
        Intervals per IK cell of the certified bound's grid.
    grid : array_like, optional
        The gridpoints [m] in place of ``intervals`` and ``refine`` (the core checks them: increasing
        from 0 to s_e, holding the section's ends; for the certified bound, refining the IK nodes).

    Returns
    -------
    LowerBound
    """
    clarabel = require_clarabel()
    section = (0.0, 0.0) if uniform is None else (float(uniform[0]), float(uniform[1]))
    options = _core.BoundOptions(
        uniform_begin=section[0],
        uniform_end=section[1],
        cruise_speed=float(cruise_speed),
        total_time=float(total_time),
        friction=bool(friction),
        certified=bool(certified),
        refine=refine,
        intervals=intervals,
    )
    if grid is None:
        grid = _core.bound_grid(problem.core, options)
    bp = _core.bound_problem(problem.core, grid, options)
    cost = problem.config["cost"]
    w1, w2 = float(cost["w1"]), float(cost["w2"])
    z, lower, status, elapsed = _solve(clarabel, bp, w1, w2)
    return _result(bp, z, lower + w2 * float(bp.energy0), options, section, status, elapsed)


def _result(bp: Any, z: np.ndarray, J: float, options: Any, section: tuple, status: str, elapsed: float):
    """The LowerBound of the solution z of the program bp."""
    grid = np.asarray(bp.s, dtype=float)
    sd = np.sqrt(np.maximum(z[bp.b_index : bp.b_index + len(grid)], 0.0))
    dt = 2.0 * np.diff(grid) / np.maximum(sd[:-1] + sd[1:], 1e-300)
    return LowerBound(
        J=J,
        J_t=float(np.asarray(bp.q_time) @ z),
        J_e=float(np.asarray(bp.q_energy) @ z) + float(bp.energy0),
        s=grid,
        sd=sd,
        t=np.concatenate(([0.0], np.cumsum(dt))),
        uniform=section,
        cruise_speed=options.cruise_speed,
        total_time=options.total_time,
        friction=options.friction,
        certified=options.certified,
        gridpoints=len(grid),
        solve_time=elapsed,
        status=status,
    )


def plan_bound(problem: Problem, result: Any, friction: bool = True, **options: Any) -> LowerBound:
    """The lower bound for a plan's own uniform section and mode (``result``: :meth:`Problem.optimize`);
    ``options``: those of :func:`lower_bound`."""
    section = uniform_interval(problem, result.t_f, result.t_u, result.t_a)
    cruise = float(result.cruise_speed or 0.0)
    total = float(result.total_time or 0.0)
    return lower_bound(
        problem,
        uniform=section,
        cruise_speed=0.0 if math.isnan(cruise) else cruise,
        total_time=0.0 if math.isnan(total) else total,
        friction=friction,
        **options,
    )
