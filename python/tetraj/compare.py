"""Our plan beside the time-optimal one: TOPP-RA under the same limits, scored with our cost.

TOPP-RA (PyPI ``toppra``, the optional extra ``tetraj[compare]``) computes the time-optimal path
parameterisation of the same joint path q = g(s) under the same limits; this module only builds its
constraints and calls it (the algorithm is TOPP-RA's, the dynamics are the core's).

The constraints are TOPP-RA's *canonical linear* form ``a_i u + b_i x + c_i = v, F v <= g`` in
u = s̈ and x = ṡ², computed by the core (``_core.canonical_rows``, cpp/src/topp.cpp) from its structured
coefficients g', g'', a = M g', b = M g'' + C g', c = G (cubic interpolation of the IK grid exactly as
our planner's evaluation), not from a spline fit of q(s):

- joint speed: ``|g'(s)| ṡ <= qd_max`` as the bound ``x <= min_j (qd_max_j / |g'_j|)^2``;
- joint acceleration: ``|g' u + g'' x| <= qdd_max``;
- torque: ``|a u + b x + c + mu g' ṡ| <= tau_max``.

Each interval [s_i, s_{i+1}] is checked with its own u at both ends (TOPP-RA's "interpolation"
discretisation: x_{i+1} = x_i + 2 Δ_i u, with the one-sided coefficients at segment boundaries, where
g'' jumps) and in the middle (x_i + Δ_i u; joint speed too). Between these points the limits can
still be exceeded slightly: our evaluation of the result reports by how much (paper example, default
grid of 4 gridpoints per ``ik.ds``: not at all beyond the margin; 1 mm grid: 6e-5).

Viscous friction mu g' ṡ = mu g' sqrt(x) is not of TOPP-RA's second-order form. The core bounds it
conservatively by linear functions of x, valid for every x >= 0: where it pushes towards the limit,
by the tangent of the concave sqrt at a reference x_0 (sqrt(x) <= sqrt(x_0)/2 + x / (2 sqrt(x_0)));
where it pulls away, by the chord sqrt(x) >= x / sqrt(x_max) on [0, x_max] (x_max: the speed bound).
The reference starts at the speed bound and is then TOPP-RA's own previous solution
(``friction_passes`` rounds); every round's result satisfies the full friction model at the
gridpoints. ``friction="ignore"`` leaves the term out of TOPP-RA's constraints (our evaluation of the
result still includes it), which quantifies what the conservative treatment costs.

The limits are tightened by ``pso.limit_margin`` like the planner's. The resulting timing is scored by
:meth:`tetraj.Problem.evaluate_timing` (the core), with the same J = w1 t_f + w2 ∫τᵀτ dt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
from .config import ConfigError
from .install_hint import install_hint
from .problem import Problem, Result
from .results import TimingEvaluation

__all__ = [
    "MissingDependencyError",
    "TimeOptimal",
    "Comparison",
    "require_toppra",
    "time_optimal",
    "compare",
]


class MissingDependencyError(ImportError):
    """An optional dependency (TOPP-RA) is not installed; the message says what to install."""


def require_toppra() -> Any:
    """Import and return ``toppra``.

    Raises
    ------
    MissingDependencyError
        Naming the pip command that installs the extra ``compare``.
    """
    try:
        import toppra
        import toppra.algorithm  # noqa: F401
        import toppra.constraint  # noqa: F401
    except ImportError as e:
        raise MissingDependencyError(
            f"the comparison needs TOPP-RA, which is not installed: {install_hint('compare')} "
            f"(import error: {e})"
        ) from e
    return toppra


@dataclass(frozen=True, repr=False)
class TimeOptimal:
    """TOPP-RA's time-optimal timing of the problem's path, scored by the core.

    Attributes
    ----------
    evaluation : TimingEvaluation
        The timing (s, ṡ, s̈, t on the gridpoints) with our cost and limits.
    friction : str
        ``"bound"`` (conservative linear bounds of mu g' ṡ) or ``"ignore"``.
    passes : int
        TOPP-RA runs made (friction bound refinements).
    t_f_passes : list of float
        t_f after each run [s].
    sd_bound : numpy.ndarray (N+1,)
        The joint-speed bound on ṡ at the gridpoints [m/s].
    limit_margin : float
        Relative tightening of every limit given to TOPP-RA.
    gridpoints : int
        N + 1.
    """

    evaluation: TimingEvaluation
    friction: str
    passes: int
    t_f_passes: list
    sd_bound: np.ndarray
    limit_margin: float
    gridpoints: int

    @property
    def t_f(self) -> float:
        """Time-optimal duration [s]."""
        return self.evaluation.t_f

    def __repr__(self) -> str:
        return f"TimeOptimal(t_f={self.t_f:.6g}, friction={self.friction!r}, evaluation={self.evaluation!r})"

    def to_dict(self, arrays: bool = False) -> dict:
        """JSON-ready dict."""
        out = dict(
            self.evaluation.to_dict(arrays=arrays),
            friction=self.friction,
            passes=self.passes,
            t_f_passes=[float(x) for x in self.t_f_passes],
            limit_margin=self.limit_margin,
            gridpoints=self.gridpoints,
        )
        if arrays:
            out["sd_bound"] = self.sd_bound.tolist()
        return out


def _gridpoints(problem: Problem, count: int | None) -> np.ndarray:
    """Uniform gridpoints on [0, s_e] (``count`` of them, default four per IK node spacing) plus
    every segment boundary."""
    s_e = problem.path_length
    if count is None:
        # 4 per IK node spacing: at 1 mm spacing TOPP-RA's limits, enforced at the gridpoints, are
        # exceeded in between by up to 4e-4 (paper example); at 0.25 mm by less than limit_margin.
        count = min(4 * int(math.ceil(s_e / problem.config["ik"]["ds"])) + 1, _core.MAX_TOPP_GRIDPOINTS)
    _core.check_topp_gridpoints(count, "compare.gridpoints")  # before the grid is allocated
    grid = np.linspace(0.0, s_e, int(count))
    bounds = np.asarray(problem.path.boundaries, dtype=float)
    grid = np.union1d(grid, bounds[1:-1])
    grid = grid[np.concatenate(([True], np.diff(grid) > 1e-9 * s_e))]
    grid[0], grid[-1] = 0.0, s_e
    return grid


def _run_toppra(toppra: Any, problem: Problem, grid: np.ndarray, q_grid: np.ndarray, rows: Any) -> np.ndarray:
    """One TOPP-RA run on the core's canonical rows (F = [I], g = 1: each row <= 1); returns ṡ."""
    from toppra.constraint import ConstraintType, DiscretizationType, LinearConstraint

    a, b, c = (np.asarray(x, dtype=float) for x in (rows.a, rows.b, rows.c))
    x_speed = np.asarray(rows.x_speed, dtype=float)
    xbound = np.column_stack([np.zeros(len(grid)), x_speed])
    m = a.shape[1]

    class _Precomputed(LinearConstraint):
        def __init__(self) -> None:
            super().__init__()
            self.constraint_type = ConstraintType.CanonicalLinear
            self.discretization_type = DiscretizationType.Interpolation
            self.identical = True
            self.dof = problem.dof

        def compute_constraint_params(self, path: Any, gridpoints: np.ndarray, *args: Any, **kwargs: Any):
            if len(gridpoints) != len(grid) or not np.array_equal(gridpoints, grid):
                raise ValueError("TOPP-RA asked for other gridpoints than the ones the rows were built on")
            return a, b, c, np.eye(m), np.ones(m), None, xbound

    path = toppra.SplineInterpolator(grid, q_grid)
    algo = toppra.algorithm.TOPPRA([_Precomputed()], path, gridpoints=grid, solver_wrapper="seidel")
    _sdd, sd, _v, K = algo.compute_parameterization(0.0, 0.0, return_data=True)
    if sd is None or not np.all(np.isfinite(sd)):
        raise _core.Error(
            "TOPP-RA found no feasible parameterisation of the path under the limits (the path is not "
            "controllable from rest to rest; controllable set at the start: "
            f"{None if K is None else K[0].tolist()})"
        )
    return np.sqrt(np.maximum(np.asarray(sd, dtype=float) ** 2, 0.0))


#: The most TOPP-RA runs of friction="bound" (the bound settles in 2-3; each run costs a full TOPP-RA).
MAX_FRICTION_PASSES = 20


def time_optimal(
    problem: Problem,
    gridpoints: int | None = None,
    friction: str = "bound",
    friction_passes: int = 2,
    limit_margin: float | None = None,
    substeps: int = 8,
) -> TimeOptimal:
    """The time-optimal timing of the problem's path by TOPP-RA, under the problem's limits.

    Parameters
    ----------
    problem : Problem
    gridpoints : int, optional
        Number of uniform gridpoints (segment boundaries are added); default four per ``ik.ds``.
    friction : {"bound", "ignore"}
        How viscous friction enters TOPP-RA's torque constraint (see the module docstring).
    friction_passes : int
        TOPP-RA runs with ``friction="bound"``, each tightening the bound around the previous result.
    limit_margin : float, optional
        Relative tightening of every limit (default ``pso.limit_margin``, as the planner).
    substeps : int
        Simpson steps per interval of the core's evaluation.

    Returns
    -------
    TimeOptimal

    Raises
    ------
    MissingDependencyError
        Without TOPP-RA (``pip install tetraj[compare]``).
    ValueError
        For bad arguments, naming them.
    tetraj.TetrajError
        When TOPP-RA finds no feasible parameterisation.
    """
    _check_friction(friction, friction_passes)
    margin = problem.config["pso"]["limit_margin"] if limit_margin is None else float(limit_margin)
    toppra = require_toppra()
    import logging

    logging.getLogger("toppra").setLevel(logging.ERROR)  # the library is quiet

    grid = _gridpoints(problem, gridpoints)
    passes = friction_passes if friction == "bound" else 1
    ev, t_f_passes, rows = _friction_passes(toppra, problem, grid, margin, friction, passes, substeps)
    return TimeOptimal(
        evaluation=ev,
        friction=friction,
        passes=passes,
        t_f_passes=t_f_passes,
        sd_bound=np.sqrt(np.asarray(rows.x_speed, dtype=float)),
        limit_margin=margin,
        gridpoints=len(grid),
    )


def _check_friction(friction: str, friction_passes: int) -> None:
    """``friction`` and ``friction_passes`` of :func:`time_optimal`, or ValueError naming them."""
    if friction not in ("bound", "ignore"):
        raise ValueError(f'friction = {friction!r}: expected "bound" or "ignore"')
    if (
        isinstance(friction_passes, bool)
        or not isinstance(friction_passes, int)
        or not 1 <= friction_passes <= MAX_FRICTION_PASSES
    ):
        raise ValueError(
            f"friction_passes = {friction_passes!r}: expected an integer in 1 ... {MAX_FRICTION_PASSES} "
            "(each pass is one TOPP-RA run)"
        )


def _friction_passes(
    toppra: Any, problem: Problem, grid: np.ndarray, margin: float, friction: str, passes: int, substeps: int
) -> tuple[TimingEvaluation, list[float], Any]:
    """The TOPP-RA runs, each bounding friction around the previous one's speeds (the first around the
    speed bound): the last timing's evaluation, every pass's t_f and the last pass's constraint rows."""
    q_grid = np.asarray(_core.path_coefficients(problem.core, grid, "left").q, dtype=float)
    mode = _core.ToppFriction.bound if friction == "bound" else _core.ToppFriction.ignore
    x_ref = np.empty(0)  # first pass: friction bounded around the speed bound
    t_f_passes: list[float] = []
    for _ in range(passes):
        rows = _core.canonical_rows(problem.core, grid, margin, mode, x_ref)
        sd = _run_toppra(toppra, problem, grid, q_grid, rows)
        ev = problem.evaluate_timing(grid, sd, substeps)
        t_f_passes.append(ev.t_f)
        x_ref = sd**2  # the next pass bounds friction around this pass's result
    return ev, t_f_passes, rows


@dataclass(frozen=True, repr=False)
class Comparison:
    """Our plan and TOPP-RA's time-optimal timing of the same path under the same limits.

    Attributes
    ----------
    ours : Result
        The PSO plan (the configuration's settings and mode).
    toppra : TimeOptimal
        Time-optimal, friction bounded conservatively (feasible under the full model).
    toppra_no_friction : TimeOptimal or None
        Time-optimal with friction left out of TOPP-RA's constraints (scored with friction).
    """

    ours: Result
    toppra: TimeOptimal
    toppra_no_friction: TimeOptimal | None = None

    @property
    def time_ratio(self) -> float:
        """t_f(ours) / t_f(TOPP-RA, time-optimal): what the uniform-speed section and the smooth
        7-phase profile cost in time (>= 1)."""
        return self.ours.t_f / self.toppra.t_f

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        out = {
            "ours": self.ours.to_dict(history=False),
            "toppra": self.toppra.to_dict(arrays=True),
            "time_ratio": self.time_ratio,
            "energy_ratio": self.ours.verification.J_e / self.toppra.evaluation.J_e,
        }
        if self.toppra_no_friction is not None:
            out["toppra_no_friction"] = self.toppra_no_friction.to_dict()
        return out


def compare(
    problem: Problem,
    seed: int | None = None,
    threads: int | None = None,
    gridpoints: int | None = None,
    no_friction_variant: bool = True,
    progress: Any = None,
) -> Comparison:
    """Plan with the PSO (configuration settings and mode) and compute TOPP-RA's time-optimal timing.

    Parameters
    ----------
    problem : Problem
    seed, threads : int, optional
        PSO seed and threads (defaults from ``[pso]``).
    gridpoints : int, optional
        TOPP-RA gridpoints (see :func:`time_optimal`).
    no_friction_variant : bool
        Also run TOPP-RA with friction left out of its constraints.
    progress : callable, optional
        Passed to :meth:`Problem.optimize`.

    Returns
    -------
    Comparison
    """
    require_toppra()
    if not isinstance(problem, Problem):
        raise ConfigError(f"problem: expected a tetraj.Problem, got {type(problem).__name__}")
    ours = problem.optimize(seed=seed, threads=threads, progress=progress)
    topp = time_optimal(problem, gridpoints=gridpoints, friction="bound")
    free = time_optimal(problem, gridpoints=gridpoints, friction="ignore") if no_friction_variant else None
    return Comparison(ours=ours, toppra=topp, toppra_no_friction=free)
